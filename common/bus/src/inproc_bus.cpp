#include "cooperrisk/bus/inproc_bus.hpp"

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <map>
#include <stdexcept>
#include <vector>

namespace cooperrisk::bus {
namespace {

// Per-type operations the bus needs on a type-erased message.
struct TypeOps {
  std::shared_ptr<const void> (*copy)(const void*);
  const std::string& (*key)(const void*);
};

template <class T>
TypeOps ops_for() {
  return {[](const void* m) -> std::shared_ptr<const void> {
            return std::make_shared<const T>(*static_cast<const T*>(m));
          },
          [](const void* m) -> const std::string& { return msg::key_of(*static_cast<const T*>(m)); }};
}

const TypeOps& type_ops(msg::MessageType type) {
  static const auto table = [] {
    std::array<TypeOps, msg::kMessageTypeCount> t{};
    msg::for_each_message_type([&t]<class T>() {
      t[static_cast<std::size_t>(msg::MessageTraits<T>::type)] = ops_for<T>();
    });
    return t;
  }();
  return table.at(static_cast<std::size_t>(type));
}

std::int64_t to_ns(double seconds) { return static_cast<std::int64_t>(seconds * 1e9); }

struct Sample {
  std::shared_ptr<const void> message;
  std::string key;
  std::uint64_t sequence = 0;       // global publish order
  std::int64_t publish_ns = 0;      // bus clock, for lifespan
  std::int64_t source_wall_ns = 0;  // SampleInfo::source_stamp_ns
};

// Appends to a history, keeping at most `depth` samples per key for KEEP_LAST.
void keep(std::deque<Sample>& history, Sample sample, const QoS& qos) {
  if (qos.history == QoS::History::kKeepLast) {
    const auto same_key = [&](const Sample& s) { return s.key == sample.key; };
    auto count = static_cast<std::size_t>(std::count_if(history.begin(), history.end(), same_key));
    while (count >= std::max<std::uint32_t>(qos.depth, 1)) {
      history.erase(std::find_if(history.begin(), history.end(), same_key));
      --count;
    }
  }
  history.push_back(std::move(sample));
}

// DDS request/offered compatibility (reliability, durability, deadline) and the
// partition match.
bool compatible(const QoS& offered, const QoS& requested) {
  if (offered.reliability < requested.reliability) return false;
  if (offered.durability < requested.durability) return false;
  const bool offered_inf = offered.deadline_s <= 0;
  const bool requested_inf = requested.deadline_s <= 0;
  if (!requested_inf && (offered_inf || offered.deadline_s > requested.deadline_s)) return false;
  return partitions_match(offered.partition, requested.partition);
}

}  // namespace

struct InProcessReader;
struct InProcessWriter;

struct InProcessBus::State {
  explicit State(const Clock& c) : clock(c) {}

  struct Topic {
    msg::MessageType type;
    std::vector<InProcessWriter*> writers;
    std::vector<std::shared_ptr<InProcessReader>> readers;
  };

  const Clock& clock;
  mutable std::mutex mutex;
  std::condition_variable published;
  std::map<std::string, Topic> topics;
  std::uint64_t next_sequence = 0;

  Topic& topic(const detail::TopicSpec& spec) {
    auto [it, inserted] = topics.try_emplace(spec.topic, Topic{spec.type, {}, {}});
    if (!inserted && it->second.type != spec.type) {
      throw std::invalid_argument("topic '" + spec.topic + "' carries " +
                                  std::string(msg::wire_name(it->second.type)) + ", not " +
                                  std::string(msg::wire_name(spec.type)));
    }
    return it->second;
  }
};

struct InProcessReader {
  detail::TopicSpec spec;
  detail::ErasedCallback callback;
  bool closed = false;                              // guarded by State::mutex
  std::deque<Sample> history;                       // guarded by State::mutex
  std::map<std::string, std::int64_t> deadline_due; // key -> next deadline, bus clock
  std::uint32_t matched = 0;
  std::uint64_t received = 0;
  std::uint64_t deadline_missed = 0;

  void accept(const Sample& sample) {
    keep(history, sample, spec.qos);
    if (spec.qos.deadline_s > 0) {
      deadline_due[sample.key] = sample.publish_ns + to_ns(spec.qos.deadline_s);
    }
  }
  // Counts every deadline period that passed without a sample, per key.
  void check_deadlines(std::int64_t now_ns) {
    if (spec.qos.deadline_s <= 0) return;
    const std::int64_t period = std::max<std::int64_t>(to_ns(spec.qos.deadline_s), 1);
    for (auto& [key, due] : deadline_due) {
      while (now_ns >= due) {
        ++deadline_missed;
        due += period;
      }
    }
  }
};

struct InProcessWriter final : detail::ErasedWriter {
  InProcessWriter(std::shared_ptr<InProcessBus::State> s, detail::TopicSpec sp)
      : state(std::move(s)), spec(std::move(sp)) {}

  ~InProcessWriter() override {
    std::lock_guard lock(state->mutex);
    auto& topic = state->topics.at(spec.topic);
    std::erase(topic.writers, this);
    for (auto& r : topic.readers) {
      if (compatible(spec.qos, r->spec.qos)) --r->matched;
    }
  }

  bool write(const void* message) override {
    const TypeOps& ops = type_ops(spec.type);
    Sample sample{ops.copy(message), ops.key(message), 0, state->clock.now_ns(),
                  SystemClock::wall_now_ns()};
    std::vector<std::shared_ptr<InProcessReader>> immediate;  // Delivery::kReceiveThread
    {
      std::lock_guard lock(state->mutex);
      sample.sequence = state->next_sequence++;
      ++published;
      for (auto& r : state->topics.at(spec.topic).readers) {
        if (!compatible(spec.qos, r->spec.qos)) continue;
        if (r->spec.delivery == Delivery::kReceiveThread) {
          ++r->received;
          immediate.push_back(r);
        } else {
          r->accept(sample);
        }
      }
      if (spec.qos.durability == QoS::Durability::kTransientLocal) {
        keep(history, sample, spec.qos);
      }
    }
    state->published.notify_all();
    const SampleInfo info{sample.source_wall_ns, sample.source_wall_ns};
    for (const auto& r : immediate) r->callback(sample.message.get(), info);
    return true;
  }

  // Samples are in every matched reader's history when write() returns.
  bool wait_for_acknowledgments(std::chrono::nanoseconds) override { return true; }

  [[nodiscard]] PublisherStatus status() const override {
    std::lock_guard lock(state->mutex);
    PublisherStatus s;
    s.published = published;
    for (const auto& r : state->topics.at(spec.topic).readers) {
      if (compatible(spec.qos, r->spec.qos)) ++s.matched;
    }
    return s;
  }

  std::shared_ptr<InProcessBus::State> state;
  detail::TopicSpec spec;
  std::deque<Sample> history;  // TRANSIENT_LOCAL only; guarded by State::mutex
  std::uint64_t published = 0;
};

namespace {

class ReaderHandle final : public detail::ErasedReader {
 public:
  ReaderHandle(std::shared_ptr<InProcessBus::State> state, std::shared_ptr<InProcessReader> reader)
      : state_(std::move(state)), reader_(std::move(reader)) {}
  ~ReaderHandle() override {
    std::lock_guard lock(state_->mutex);
    reader_->closed = true;
    reader_->history.clear();
    std::erase(state_->topics.at(reader_->spec.topic).readers, reader_);
  }
  [[nodiscard]] SubscriptionStatus status() const override {
    std::lock_guard lock(state_->mutex);
    return {reader_->matched, reader_->received, 0, reader_->deadline_missed};
  }
  [[nodiscard]] std::size_t available() const override {
    std::lock_guard lock(state_->mutex);
    return reader_->history.size();
  }

 private:
  std::shared_ptr<InProcessBus::State> state_;
  std::shared_ptr<InProcessReader> reader_;
};

}  // namespace

InProcessBus::InProcessBus(const Clock& clock) : state_(std::make_shared<State>(clock)) {}
InProcessBus::InProcessBus()
    : own_clock_(std::make_unique<SystemClock>()), state_(std::make_shared<State>(*own_clock_)) {}
InProcessBus::~InProcessBus() = default;

std::unique_ptr<detail::ErasedWriter> InProcessBus::make_writer(const detail::TopicSpec& spec) {
  auto writer = std::make_unique<InProcessWriter>(state_, spec);
  std::lock_guard lock(state_->mutex);
  auto& topic = state_->topic(spec);
  topic.writers.push_back(writer.get());
  for (auto& r : topic.readers) {
    if (compatible(spec.qos, r->spec.qos)) ++r->matched;
  }
  return writer;
}

std::unique_ptr<detail::ErasedReader> InProcessBus::make_reader(const detail::TopicSpec& spec,
                                                                detail::ErasedCallback callback) {
  auto reader = std::make_shared<InProcessReader>();
  reader->spec = spec;
  reader->callback = std::move(callback);
  {
    std::lock_guard lock(state_->mutex);
    auto& topic = state_->topic(spec);
    // Late joiner: a TRANSIENT_LOCAL writer hands over its history, oldest first.
    std::vector<Sample> replay;
    for (auto* w : topic.writers) {
      if (!compatible(w->spec.qos, spec.qos)) continue;
      ++reader->matched;
      if (spec.qos.durability == QoS::Durability::kTransientLocal) {
        replay.insert(replay.end(), w->history.begin(), w->history.end());
      }
    }
    std::sort(replay.begin(), replay.end(),
              [](const Sample& a, const Sample& b) { return a.sequence < b.sequence; });
    for (const auto& s : replay) reader->accept(s);
    topic.readers.push_back(reader);
  }
  if (reader->matched > 0) state_->published.notify_all();
  return std::make_unique<ReaderHandle>(state_, std::move(reader));
}

std::size_t InProcessBus::spin_once(std::chrono::nanoseconds timeout) {
  struct Pending {
    std::shared_ptr<InProcessReader> reader;
    Sample sample;
  };
  std::vector<Pending> batch;
  {
    std::unique_lock lock(state_->mutex);
    const auto has_pending = [this] {
      for (const auto& [name, topic] : state_->topics) {
        for (const auto& r : topic.readers) {
          if (!r->history.empty()) return true;
        }
      }
      return false;
    };
    if (timeout.count() > 0 && !has_pending()) {
      state_->published.wait_for(lock, timeout, has_pending);
    }
    const std::int64_t now = state_->clock.now_ns();
    for (auto& [name, topic] : state_->topics) {
      for (auto& r : topic.readers) {
        r->check_deadlines(now);
        for (auto& s : r->history) batch.push_back({r, std::move(s)});
        r->history.clear();
      }
    }
  }
  std::sort(batch.begin(), batch.end(), [](const Pending& a, const Pending& b) {
    return a.sample.sequence < b.sample.sequence;
  });
  const std::int64_t now = state_->clock.now_ns();
  std::size_t handled = 0;
  for (auto& p : batch) {
    {
      std::lock_guard lock(state_->mutex);
      if (p.reader->closed) continue;  // unsubscribed by an earlier callback
      ++p.reader->received;
    }
    const double lifespan = p.reader->spec.qos.lifespan_s;
    if (lifespan > 0 && now - p.sample.publish_ns > to_ns(lifespan)) continue;  // expired
    SampleInfo info{p.sample.source_wall_ns, SystemClock::wall_now_ns()};
    p.reader->callback(p.sample.message.get(), info);
    ++handled;
  }
  deliver_problems();
  return handled;
}

std::size_t InProcessBus::spin_until_idle(std::size_t max_rounds) {
  std::size_t total = 0;
  for (std::size_t i = 0; i < max_rounds && pending() > 0; ++i) {
    total += spin_once(std::chrono::nanoseconds(0));
  }
  return total;
}

std::size_t InProcessBus::pending() const {
  std::lock_guard lock(state_->mutex);
  std::size_t n = 0;
  for (const auto& [name, topic] : state_->topics) {
    for (const auto& r : topic.readers) n += r->history.size();
  }
  return n;
}

}  // namespace cooperrisk::bus
