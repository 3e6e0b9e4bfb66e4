#pragma once
// Injected time. Nodes and buses read time only through a Clock, so a run in sim
// time is deterministic and tests step time by hand.

#include <atomic>
#include <chrono>
#include <cstdint>

namespace cooperrisk {

/// A source of time in nanoseconds. Thread-safe.
class Clock {
 public:
  virtual ~Clock() = default;
  /// Current time in nanoseconds (epoch depends on the clock: Unix epoch for
  /// SystemClock, scenario start for SimClock).
  [[nodiscard]] virtual std::int64_t now_ns() const = 0;
  [[nodiscard]] double now_s() const { return static_cast<double>(now_ns()) * 1e-9; }
};

/// Wall time (std::chrono::system_clock), for live deployment.
class SystemClock final : public Clock {
 public:
  [[nodiscard]] std::int64_t now_ns() const override { return wall_now_ns(); }
  /// Wall time without a Clock object, for transport-level stamps only.
  [[nodiscard]] static std::int64_t wall_now_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::system_clock::now().time_since_epoch())
        .count();
  }
};

/// Simulated time that moves only when told to (by the world's v2x/clock or a test).
class SimClock final : public Clock {
 public:
  explicit SimClock(std::int64_t start_ns = 0) : now_ns_(start_ns) {}
  [[nodiscard]] std::int64_t now_ns() const override {
    return now_ns_.load(std::memory_order_acquire);
  }
  void set_ns(std::int64_t t_ns) { now_ns_.store(t_ns, std::memory_order_release); }
  void advance_ns(std::int64_t dt_ns) { now_ns_.fetch_add(dt_ns, std::memory_order_acq_rel); }
  void advance_s(double dt_s) { advance_ns(static_cast<std::int64_t>(dt_s * 1e9)); }

 private:
  std::atomic<std::int64_t> now_ns_;
};

}  // namespace cooperrisk
