#include <algorithm>
#include <thread>

#include "cooperrisk/eval/recorder.hpp"

namespace cooperrisk::eval {

bus::QoS replay_qos() {
  bus::QoS q = bus::QoS::latched(100);
  return q;
}

namespace {

// One publisher of the recording's topics, type-erased.
struct ReplayTopic {
  TopicCount count;
  std::shared_ptr<void> publisher;
  std::function<bool(const AnyMessage&)> publish;
  std::function<bus::PublisherStatus()> status;
  std::function<bool(std::chrono::nanoseconds)> wait_ack;
};

}  // namespace

struct Replayer::State {
  RecordingReader* reader = nullptr;
  ReplayOptions options;
  std::vector<ReplayTopic> topics;

  ReplayTopic* find(const std::string& topic, msg::MessageType type) {
    for (auto& t : topics) {
      if (t.count.topic.topic == topic && t.count.topic.type == type) return &t;
    }
    return nullptr;
  }
};

Result<std::unique_ptr<Replayer>> Replayer::create(bus::Bus& bus, RecordingReader& reader,
                                                   ReplayOptions options) {
  if (!(options.speed >= 0.0)) return RecordingError{"replay speed must be >= 0"};
  auto topics = reader.topics();
  if (!topics) return RecordingError{topics.error()};
  auto state = std::make_unique<State>();
  state->reader = &reader;
  state->options = options;
  for (const auto& [topic, n] : *topics) {
    ReplayTopic t;
    t.count.topic = topic;
    try {
      msg::for_each_message_type([&]<class T>() {
        if (msg::MessageTraits<T>::type != topic.type) return;
        auto pub = std::make_shared<bus::Publisher<T>>(bus.advertise<T>(topic.topic, options.qos));
        t.publisher = pub;
        t.publish = [p = pub.get()](const AnyMessage& m) { return p->publish(std::get<T>(m)); };
        t.status = [p = pub.get()] { return p->status(); };
        t.wait_ack = [p = pub.get()](std::chrono::nanoseconds d) {
          return p->wait_for_acknowledgments(d);
        };
      });
    } catch (const std::exception& e) {
      return RecordingError{"cannot publish topic '" + topic.topic + "': " + e.what()};
    }
    state->topics.push_back(std::move(t));
  }
  return std::unique_ptr<Replayer>(new Replayer(std::move(state)));
}

Replayer::Replayer(std::unique_ptr<State> state) : state_(std::move(state)) {}
Replayer::~Replayer() = default;

std::pair<std::size_t, std::size_t> Replayer::matched() const {
  std::size_t n = 0;
  for (const auto& t : state_->topics) n += t.status().matched > 0 ? 1 : 0;
  return {n, state_->topics.size()};
}

std::vector<std::string> Replayer::unmatched_topics() const {
  std::vector<std::string> out;
  for (const auto& t : state_->topics) {
    if (t.status().matched == 0) out.push_back(t.count.topic.topic);
  }
  return out;
}

Result<std::uint64_t> Replayer::run(const std::function<bool()>& keep_going,
                                    const std::function<void(const RecordedMessage&)>& on_message) {
  using Steady = std::chrono::steady_clock;
  State& s = *state_;
  bool first = true;
  std::int64_t first_receive_ns = 0;
  Steady::time_point start;
  bool stopped = false;
  std::uint64_t published = 0;
  auto read = s.reader->for_each([&](const RecordedMessage& m) {
    if (keep_going && !keep_going()) return !(stopped = true);
    if (first) {
      first = false;
      first_receive_ns = m.receive_time_ns;
      start = Steady::now();
    } else if (s.options.speed > 0.0) {
      // Pacing needs real time: the replay is the source of the run's timing.
      const double offset_s =
          static_cast<double>(m.receive_time_ns - first_receive_ns) * 1e-9 / s.options.speed;
      const auto due = start + std::chrono::duration_cast<Steady::duration>(
                                   std::chrono::duration<double>(offset_s));
      while (Steady::now() < due) {
        if (keep_going && !keep_going()) return !(stopped = true);
        std::this_thread::sleep_until(std::min(due, Steady::now() + std::chrono::milliseconds(50)));
      }
    }
    ReplayTopic* t = s.find(m.topic, m.type());
    if (t == nullptr) return true;  // cannot happen: the topics come from the same file
    ++published;
    if (t->publish(m.message)) {
      ++t->count.messages;
    } else {
      ++t->count.failed;
    }
    if (on_message) on_message(m);
    return true;
  });
  if (!read) return RecordingError{read.error()};
  return published;
}

bool Replayer::wait_for_acknowledgments(std::chrono::nanoseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  bool all = true;
  for (auto& t : state_->topics) {
    const auto left =
        std::max(std::chrono::nanoseconds(0), std::chrono::duration_cast<std::chrono::nanoseconds>(
                                                  deadline - std::chrono::steady_clock::now()));
    all = t.wait_ack(left) && all;
  }
  return all;
}

std::vector<TopicCount> Replayer::counts() const {
  std::vector<TopicCount> out;
  for (const auto& t : state_->topics) out.push_back(t.count);
  return out;
}

}  // namespace cooperrisk::eval
