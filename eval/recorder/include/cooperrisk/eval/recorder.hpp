#pragma once
// The bus side of recordings: Recorder subscribes to topics and writes every received
// message to a RecordingWriter; Replayer publishes a recording's messages again on
// their topics with their original relative timing.
//
// Threading: Recorder's callbacks run in the bus's spin_once() (Delivery::kSpin), on
// the thread that spins, which must be the only thread using the writer.
// Replayer::run() publishes on the calling thread.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "cooperrisk/bus/bus.hpp"
#include "cooperrisk/eval/recording.hpp"
#include "cooperrisk/eval/recording_reader.hpp"
#include "cooperrisk/eval/recording_writer.hpp"

namespace cooperrisk::eval {

/// QoS of the recorder's subscriptions: reliable and volatile, so it matches every
/// reliable publisher (volatile or transient-local), keeping 1000 samples per key.
/// `transient_local`: transient-local instead. It then matches only transient-local
/// publishers (a replay, latched topics) and receives what they hold from before the
/// match, where a volatile subscription gets only what is written after both sides
/// have discovered each other (DDS; a Cyclone subscription matching another vendor's
/// writer starts at that writer's newest sample, so the first ones can be lost).
[[nodiscard]] bus::QoS recorder_qos(bool transient_local = false);

/// Counts of one recorded or replayed topic.
struct TopicCount {
  RecordedTopic topic;
  std::uint64_t messages = 0;  ///< written (Recorder) or published (Replayer)
  std::uint64_t failed = 0;    ///< writes or publications that failed
};

struct RecorderOptions {
  /// Record the first `max_ticks` distinct v2x::Clock ticks and stop at the next one
  /// (0 = no limit): nothing from the clock message of tick max_ticks+1 on is written.
  std::uint64_t max_ticks = 0;
  bus::QoS qos = recorder_qos();
};

class Recorder {
 public:
  /// Subscribes to every topic in `topics` on `bus`. Both must outlive the recorder.
  /// Throws std::invalid_argument for a non-portable topic name.
  Recorder(bus::Bus& bus, RecordingWriter& writer, std::vector<RecordedTopic> topics,
           RecorderOptions options = {});
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  /// Per topic, in the order given.
  [[nodiscard]] std::vector<TopicCount> counts() const;
  [[nodiscard]] std::uint64_t messages() const;
  /// Distinct clock ticks recorded.
  [[nodiscard]] std::uint64_t ticks() const;
  /// The max_ticks limit was reached (a later tick arrived); nothing more is written.
  [[nodiscard]] bool finished() const;
  /// The first write error ("" when none).
  [[nodiscard]] const std::string& error() const;

  struct State;

 private:
  std::unique_ptr<State> state_;
  std::vector<std::shared_ptr<void>> subscriptions_;
};

/// QoS of the replayer's publishers: reliable and transient-local with 100 samples
/// per key, so both volatile and transient-local subscriptions match.
[[nodiscard]] bus::QoS replay_qos();

struct ReplayOptions {
  /// Playback speed: 1 = original timing, 2 = twice as fast, 0 = as fast as possible.
  double speed = 1.0;
  bus::QoS qos = replay_qos();
};

class Replayer {
 public:
  /// Advertises a publisher on `bus` for every topic of the recording. Both must
  /// outlive the replayer.
  static Result<std::unique_ptr<Replayer>> create(bus::Bus& bus, RecordingReader& reader,
                                                  ReplayOptions options = {});
  ~Replayer();
  Replayer(const Replayer&) = delete;
  Replayer& operator=(const Replayer&) = delete;

  /// Publishers with at least one matched subscription / all publishers.
  [[nodiscard]] std::pair<std::size_t, std::size_t> matched() const;
  /// Topics whose publisher has no matched subscription.
  [[nodiscard]] std::vector<std::string> unmatched_topics() const;

  /// Publishes every message in receive order, message i at
  /// start + (receive_time_i - receive_time_0) / speed. `keep_going` is asked between
  /// messages and while waiting (false stops early); `on_message` after each message.
  /// Returns the number published or the reader's error.
  Result<std::uint64_t> run(const std::function<bool()>& keep_going = {},
                            const std::function<void(const RecordedMessage&)>& on_message = {});

  /// Waits until every matched reliable subscription acknowledged everything.
  bool wait_for_acknowledgments(std::chrono::nanoseconds timeout);
  [[nodiscard]] std::vector<TopicCount> counts() const;

  struct State;

 private:
  explicit Replayer(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace cooperrisk::eval
