#include "cooperrisk/eval/recorder.hpp"

#include <stdexcept>
#include <utility>

namespace cooperrisk::eval {

// Every partition: agents and planners publish in the partition of their id.
bus::QoS recorder_qos(bool transient_local) {
  const bus::QoS q = transient_local ? bus::QoS::latched(1000) : bus::QoS::reliable(1000);
  return q.in_partition(bus::kAnyPartition);
}

struct Recorder::State {
  RecordingWriter* writer = nullptr;
  RecorderOptions options;
  std::vector<TopicCount> counts;
  std::uint64_t messages = 0;
  std::uint64_t ticks = 0;
  bool have_tick = false;
  std::uint64_t last_tick = 0;
  bool finished = false;
  std::string error;

  template <class T>
  void on_message(std::size_t topic_index, const T& message, const bus::SampleInfo& info) {
    if (finished) return;
    if constexpr (std::same_as<T, msg::Clock>) {
      if (!have_tick || message.tick != last_tick) {
        if (options.max_ticks > 0 && ticks >= options.max_ticks) {
          finished = true;  // the first tick past the limit: record nothing from here on
          return;
        }
        ++ticks;
        have_tick = true;
        last_tick = message.tick;
      }
    }
    TopicCount& count = counts[topic_index];
    if (writer->write(count.topic.topic, message, info.receive_stamp_ns, info.source_stamp_ns)) {
      ++count.messages;
      ++messages;
    } else {
      ++count.failed;
      if (error.empty()) error = writer->error();
    }
  }
};

Recorder::Recorder(bus::Bus& bus, RecordingWriter& writer, std::vector<RecordedTopic> topics,
                   RecorderOptions options)
    : state_(std::make_unique<State>()) {
  state_->writer = &writer;
  state_->options = options;
  for (auto& t : topics) state_->counts.push_back({std::move(t), 0, 0});
  for (std::size_t i = 0; i < state_->counts.size(); ++i) {
    const RecordedTopic& topic = state_->counts[i].topic;
    msg::for_each_message_type([&]<class T>() {
      if (msg::MessageTraits<T>::type != topic.type) return;
      State* state = state_.get();
      auto sub = bus.subscribe<T>(
          topic.topic, options.qos,
          [state, i](const T& m, const bus::SampleInfo& info) { state->on_message(i, m, info); });
      subscriptions_.push_back(std::make_shared<bus::Subscription<T>>(std::move(sub)));
    });
  }
}

Recorder::~Recorder() = default;

std::vector<TopicCount> Recorder::counts() const { return state_->counts; }
std::uint64_t Recorder::messages() const { return state_->messages; }
std::uint64_t Recorder::ticks() const { return state_->ticks; }
bool Recorder::finished() const { return state_->finished; }
const std::string& Recorder::error() const { return state_->error; }

}  // namespace cooperrisk::eval
