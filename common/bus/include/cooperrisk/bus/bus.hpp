#pragma once
// The message bus: typed publishers and subscriptions over one narrow interface,
// implemented in-process (inproc_bus.hpp), over Fast DDS and over Cyclone DDS.
// Nodes take a Bus& and never know which one they run on.
//
// Threading: publish() may be called from any thread. Callbacks run inside
// spin_once(), on the thread that calls it (one thread per bus), so a node needs no
// locks of its own. A subscription may instead ask for Delivery::kReceiveThread:
// its callback then runs as soon as a sample arrives, on the bus's receive thread
// (the DDS listener thread; inside publish() for the in-process bus) — one thread
// hop less, for latency-critical relays; the callback must be thread-safe. Samples wait in the subscription's history (QoS depth per key)
// until spin_once() takes them, as in DDS: a slow node sees the latest samples.
//
// Every received sample is validated (msg/validate.hpp) before its callback runs;
// samples that fail, and samples the wire layer could not decode, are dropped,
// counted in SubscriptionStatus::rejected and reported to the problem callback.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cooperrisk/bus/qos.hpp"
#include "cooperrisk/msg/messages.hpp"
#include "cooperrisk/msg/validate.hpp"

namespace cooperrisk::bus {

/// Transport facts of one received sample.
struct SampleInfo {
  std::int64_t source_stamp_ns = 0;   ///< wall time the publisher wrote it
  std::int64_t receive_stamp_ns = 0;  ///< wall time the bus took it for delivery
};

struct PublisherStatus {
  std::uint32_t matched = 0;     ///< subscriptions currently matched
  std::uint64_t published = 0;   ///< samples written
  std::uint64_t failed = 0;      ///< writes the bus refused (e.g. reliable send timeout)
};

struct SubscriptionStatus {
  std::uint32_t matched = 0;           ///< publishers currently matched
  std::uint64_t received = 0;          ///< samples delivered to the callback
  std::uint64_t rejected = 0;          ///< malformed or invalid samples dropped
  std::uint64_t deadline_missed = 0;   ///< deadline periods without a sample, all keys
};

/// A sample that was dropped, and why. Delivered to the problem callback on the
/// spinning thread.
struct Problem {
  std::string topic;
  msg::MessageType type = msg::MessageType::kAgentInfo;
  std::string reason;
};
using ProblemCallback = std::function<void(const Problem&)>;

/// Where a subscription's callback runs (see the threading note above).
enum class Delivery : std::uint8_t {
  kSpin,           ///< inside spin_once(), on the node's thread (default)
  kReceiveThread,  ///< at once, on the receive thread; callback must be thread-safe
};

/// True for topic names every vendor accepts: [A-Za-z_/][A-Za-z0-9_/]* (Cyclone 0.10
/// refuses '.', '-' and ':'; Fast DDS accepts more). Checked by every bus, so a name
/// that would break cross-vendor fails the same way in-process.
[[nodiscard]] inline bool is_portable_topic_name(std::string_view name) {
  if (name.empty()) return false;
  const auto ok = [](char c, bool first) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_' || c == '/' ||
           (!first && c >= '0' && c <= '9');
  };
  for (std::size_t i = 0; i < name.size(); ++i) {
    if (!ok(name[i], i == 0)) return false;
  }
  return true;
}

namespace detail {

/// Throws std::invalid_argument for a topic name that is not portable.
inline void require_portable_topic_name(const std::string& name) {
  if (!is_portable_topic_name(name)) {
    throw std::invalid_argument("topic name '" + name +
                                "' is not portable across DDS vendors: use [A-Za-z_/][A-Za-z0-9_/]*");
  }
}

/// What a bus implementation needs to know to create a writer or reader.
struct TopicSpec {
  std::string topic;
  msg::MessageType type = msg::MessageType::kAgentInfo;
  QoS qos;
  Delivery delivery = Delivery::kSpin;
};

/// Type-erased writer: `message` points to the plain struct of `TopicSpec::type`.
class ErasedWriter {
 public:
  virtual ~ErasedWriter() = default;
  virtual bool write(const void* message) = 0;
  [[nodiscard]] virtual PublisherStatus status() const = 0;
  /// Blocks until every matched reliable subscription acknowledged every sample
  /// written so far, or `timeout` passed; true when all were acknowledged.
  virtual bool wait_for_acknowledgments(std::chrono::nanoseconds timeout) = 0;
};

/// Receives the plain struct of `TopicSpec::type` (already converted from the
/// wire, not yet validated) on the spinning thread.
using ErasedCallback = std::function<void(const void* message, const SampleInfo& info)>;

/// Type-erased reader. `status().rejected` counts wire-level rejections only.
class ErasedReader {
 public:
  virtual ~ErasedReader() = default;
  [[nodiscard]] virtual SubscriptionStatus status() const = 0;
  /// Samples received and not yet delivered (what the next spin_once would take).
  [[nodiscard]] virtual std::size_t available() const = 0;
};

/// Validation counters shared between a typed subscription and its callback.
struct ValidationCounters {
  std::atomic<std::uint64_t> rejected{0};
};

}  // namespace detail

/// Publishes messages of type T on one topic. Movable; unpublishes on destruction.
template <msg::Message T>
class Publisher {
 public:
  Publisher() = default;
  /// Writes one sample. Returns false when the bus refused it (counted in status()).
  bool publish(const T& message) { return writer_->write(&message); }
  [[nodiscard]] PublisherStatus status() const { return writer_->status(); }
  /// Waits until every matched reliable subscription acknowledged everything
  /// published so far; false on timeout. A reader that acknowledged is in sync with
  /// this writer: use it as a handshake before a large first sample to a Cyclone
  /// reader (see docs/decisions/0003-dds-settings.md).
  bool wait_for_acknowledgments(std::chrono::nanoseconds timeout) {
    return writer_->wait_for_acknowledgments(timeout);
  }
  [[nodiscard]] explicit operator bool() const { return writer_ != nullptr; }

 private:
  friend class Bus;
  explicit Publisher(std::unique_ptr<detail::ErasedWriter> writer) : writer_(std::move(writer)) {}
  std::unique_ptr<detail::ErasedWriter> writer_;
};

/// Receives messages of type T from one topic. Movable; unsubscribes on destruction.
template <msg::Message T>
class Subscription {
 public:
  Subscription() = default;
  [[nodiscard]] SubscriptionStatus status() const {
    SubscriptionStatus s = reader_->status();
    s.rejected += counters_->rejected;
    return s;
  }
  [[nodiscard]] std::size_t available() const { return reader_->available(); }
  [[nodiscard]] explicit operator bool() const { return reader_ != nullptr; }

 private:
  friend class Bus;
  Subscription(std::unique_ptr<detail::ErasedReader> reader,
               std::shared_ptr<detail::ValidationCounters> counters)
      : reader_(std::move(reader)), counters_(std::move(counters)) {}
  std::unique_ptr<detail::ErasedReader> reader_;
  std::shared_ptr<detail::ValidationCounters> counters_;
};

class Bus {
 public:
  virtual ~Bus() = default;
  Bus(const Bus&) = delete;
  Bus& operator=(const Bus&) = delete;

  /// Creates a publisher of T on `topic`.
  template <msg::Message T>
  [[nodiscard]] Publisher<T> advertise(std::string topic, const QoS& qos = {}) {
    detail::require_portable_topic_name(topic);
    return Publisher<T>(make_writer({std::move(topic), msg::MessageTraits<T>::type, qos, {}}));
  }

  /// Subscribes to `topic`; `callback(const T&, const SampleInfo&)` runs in
  /// spin_once(), or on the receive thread with Delivery::kReceiveThread.
  template <msg::Message T, class F>
  [[nodiscard]] Subscription<T> subscribe(std::string topic, const QoS& qos, F callback,
                                          Delivery delivery = Delivery::kSpin) {
    detail::require_portable_topic_name(topic);
    auto counters = std::make_shared<detail::ValidationCounters>();
    detail::TopicSpec spec{std::move(topic), msg::MessageTraits<T>::type, qos, delivery};
    auto erased = [this, counters, cb = std::move(callback), topic_name = spec.topic](
                      const void* raw, const SampleInfo& info) {
      const T& message = *static_cast<const T*>(raw);
      if (auto error = msg::validate(message)) {
        ++counters->rejected;
        report_problem({topic_name, msg::MessageTraits<T>::type, std::move(*error)});
        return;
      }
      cb(message, info);
    };
    return Subscription<T>(make_reader(spec, std::move(erased)), std::move(counters));
  }

  /// Delivers the samples received so far to their callbacks, on this thread. When
  /// none is pending, first waits up to `timeout` for one. Returns the number of
  /// samples handled (delivered or rejected). Callbacks' own publications are
  /// delivered by a later call.
  virtual std::size_t spin_once(std::chrono::nanoseconds timeout) = 0;

  /// "inproc", "fastdds" or "cyclone".
  [[nodiscard]] virtual std::string_view kind() const = 0;

  /// Receives every dropped sample's reason, on the spinning thread.
  void set_problem_callback(ProblemCallback callback) {
    std::lock_guard lock(problem_mutex_);
    problem_callback_ = std::move(callback);
  }

  /// Queues a problem for the problem callback; safe from any thread (wire-level
  /// rejections happen on vendor receive threads). Used by bus implementations.
  void report_problem(Problem problem) {
    std::lock_guard lock(problem_mutex_);
    pending_problems_.push_back(std::move(problem));
  }

 protected:
  Bus() = default;
  virtual std::unique_ptr<detail::ErasedWriter> make_writer(const detail::TopicSpec& spec) = 0;
  virtual std::unique_ptr<detail::ErasedReader> make_reader(const detail::TopicSpec& spec,
                                                            detail::ErasedCallback callback) = 0;

  /// Runs the problem callback for queued problems; implementations call it from
  /// spin_once(). Returns how many were delivered.
  std::size_t deliver_problems() {
    std::vector<Problem> problems;
    ProblemCallback callback;
    {
      std::lock_guard lock(problem_mutex_);
      problems.swap(pending_problems_);
      callback = problem_callback_;
    }
    if (callback) {
      for (const auto& p : problems) callback(p);
    }
    return problems.size();
  }

 private:
  std::mutex problem_mutex_;
  ProblemCallback problem_callback_;
  std::vector<Problem> pending_problems_;
};

}  // namespace cooperrisk::bus
