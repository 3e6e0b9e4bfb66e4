#pragma once
// v2x/status: health, stage latencies and counters of every node.

#include <cstdint>
#include <string>
#include <vector>

namespace cooperrisk::msg {

enum class Health : std::uint32_t { kStarting, kOk, kDegraded, kFailed };

struct StageLatency {
  std::string stage;
  double latency_s = 0.0;
  bool operator==(const StageLatency&) const = default;
};

struct Counter {
  std::string name;
  std::uint64_t value = 0;
  bool operator==(const Counter&) const = default;
};

/// Keyed by `node_name`.
struct Status {
  std::string node_name;
  std::int64_t stamp_ns = 0;
  Health health = Health::kStarting;
  std::string detail;
  std::vector<StageLatency> latencies;
  std::vector<Counter> counters;
  bool operator==(const Status&) const = default;
};

}  // namespace cooperrisk::msg
