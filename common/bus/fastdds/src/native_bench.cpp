// Native Fast DDS ping/pong (fastdds_native_bench.hpp). The participant, publisher
// and subscriber come from ParticipantContext and the writer/reader QoS from
// qos_mapping, so the transports and policies are the bus's; what is left out is
// the Bus itself: conversion, validation, the checked type, the ready set.

#include "cooperrisk/bus/fastdds_native_bench.hpp"

#include <chrono>
#include <condition_variable>
#include <fastdds/dds/core/condition/StatusCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "cooperrisk.h"
#include "cooperrisk/bus/qos.hpp"
#include "cooperriskPubSubTypes.h"
#include "participant_context.hpp"
#include "qos_mapping.hpp"

namespace cooperrisk::bus {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;
using fastdds::ParticipantContext;

namespace {

using namespace std::chrono_literals;

// Same layout as the bus benchmark's payload (tools/src/bus_bench.cpp).
constexpr std::size_t kRiskMapOverheadBytes = 112;
constexpr auto kMatchTimeout = 30s;
constexpr auto kRoundTripTimeout = 1s;

// The bus's echo QoS (tools/src/echo.hpp: echo_qos()).
QoS leg_qos() { return QoS::reliable(16); }

std::string ping_topic(const std::string& prefix) { return prefix + "/ping/v2x/risk_map"; }
std::string pong_topic(const std::string& prefix) { return prefix + "/pong/v2x/risk_map"; }

/// The two legs on one participant: a writer on `out_topic`, a reader on `in_topic`
/// with `listener`. Entities are deleted with the context.
class Legs {
 public:
  Legs(const DdsConfig& config, const std::string& node_name)
      : context_(config, node_name) {
    // The plain generated type (no CheckedPubSubType), TypeObject off as in
    // make_type_support().
    dds::TypeSupport type(new v2x::RiskMapPubSubType());
    type->auto_fill_type_object(false);
    type->auto_fill_type_information(false);
    if (type.register_type(&context_.participant()) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("Fast DDS native bench: cannot register v2x::RiskMap");
    }
    type_name_ = type.get_type_name();
  }

  dds::DataWriter* make_writer(const std::string& topic_name, const DdsConfig& config) {
    dds::Publisher& publisher = context_.publisher();
    writer_ = publisher.create_datawriter(
        topic(topic_name),
        fastdds::to_writer_qos(leg_qos(), v2x::RiskMap::isKeyDefined(), config,
                               publisher.get_default_datawriter_qos()));
    if (writer_ == nullptr) throw std::runtime_error("Fast DDS native bench: cannot create writer");
    return writer_;
  }

  /// Without a listener (nullptr) no status is delivered by callback: wait on the
  /// reader's StatusCondition instead.
  dds::DataReader* make_reader(const std::string& topic_name, dds::DataReaderListener* listener) {
    dds::Subscriber& subscriber = context_.subscriber();
    reader_ = subscriber.create_datareader(
        topic(topic_name),
        fastdds::to_reader_qos(leg_qos(), v2x::RiskMap::isKeyDefined(),
                               subscriber.get_default_datareader_qos()),
        listener, listener != nullptr ? dds::StatusMask::data_available() : dds::StatusMask::none());
    if (reader_ == nullptr) throw std::runtime_error("Fast DDS native bench: cannot create reader");
    return reader_;
  }

  [[nodiscard]] bool matched() const {
    dds::PublicationMatchedStatus pub;
    dds::SubscriptionMatchedStatus sub;
    writer_->get_publication_matched_status(pub);
    reader_->get_subscription_matched_status(sub);
    return pub.current_count > 0 && sub.current_count > 0;
  }

  /// Detaches the listener (before the listener object dies).
  void stop_listening() {
    if (reader_ != nullptr) reader_->set_listener(nullptr);
  }

 private:
  dds::Topic* topic(const std::string& name) {
    dds::Topic* t = context_.participant().create_topic(
        name, type_name_, context_.participant().get_default_topic_qos());
    if (t == nullptr) throw std::runtime_error("Fast DDS native bench: cannot create topic " + name);
    return t;
  }

  ParticipantContext context_;
  std::string type_name_;
  dds::DataWriter* writer_ = nullptr;
  dds::DataReader* reader_ = nullptr;
};

/// Takes every available sample of `reader` into `sample` and calls `on_sample` for
/// each valid one.
template <class OnSample>
void take_all(dds::DataReader& reader, v2x::RiskMap& sample, OnSample&& on_sample) {
  dds::SampleInfo info;
  while (reader.take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
    if (info.valid_data) on_sample(sample);
  }
}

/// A WaitSet on `reader`'s DATA_AVAILABLE status.
class DataAvailableWait {
 public:
  explicit DataAvailableWait(dds::DataReader& reader) : condition_(reader.get_statuscondition()) {
    condition_.set_enabled_statuses(dds::StatusMask::data_available());
    waitset_.attach_condition(condition_);
  }
  ~DataAvailableWait() { waitset_.detach_condition(condition_); }
  DataAvailableWait(const DataAvailableWait&) = delete;
  DataAvailableWait& operator=(const DataAvailableWait&) = delete;

  /// False on timeout.
  bool wait(std::chrono::milliseconds timeout) {
    dds::ConditionSeq active;
    const auto seconds = std::chrono::duration<double>(timeout).count();
    return waitset_.wait(active, eprosima::fastrtps::Duration_t(seconds)) == ReturnCode_t::RETCODE_OK;
  }

 private:
  dds::StatusCondition& condition_;
  dds::WaitSet waitset_;
};

/// Pong side, listener mode: takes each ping and writes it back on the receive thread.
class EchoListener final : public dds::DataReaderListener {
 public:
  dds::DataWriter* writer = nullptr;

  void on_data_available(dds::DataReader* reader) override {
    std::lock_guard lock(mutex_);  // UDP and SHM receive threads may both call
    take_all(*reader, sample_, [this](v2x::RiskMap& m) { writer->write(&m); });
  }

 private:
  std::mutex mutex_;
  v2x::RiskMap sample_;  // reused: its buffers keep their capacity
};

/// Ping side: the chain of round trips. Whichever thread takes an echo calls
/// on_echo(), which records the round trip and writes the next ping at once (as
/// ddsperf does); the main thread only waits for the end and gives up on a ping
/// whose echo is 1 s late.
class PingChain {
 public:
  PingChain(dds::DataWriter& writer, v2x::RiskMap sample, std::size_t warmup, std::size_t round_trips)
      : writer_(writer), sample_(std::move(sample)), warmup_(warmup), total_(warmup + round_trips) {
    result_.per_hop_us.reserve(round_trips);
  }

  void start() {
    std::lock_guard lock(mutex_);
    send_next_locked();
  }

  void on_echo(std::int64_t stamp) {
    std::lock_guard lock(mutex_);
    if (done_ || stamp != static_cast<std::int64_t>(sent_) - 1) return;  // late: given up on
    const auto rtt = std::chrono::steady_clock::now() - sent_at_;
    if (sent_ > warmup_) {
      result_.per_hop_us.push_back(std::chrono::duration<double, std::micro>(rtt).count() / 2.0);
    }
    send_next_locked();
  }

  /// Counts the outstanding ping as lost (and sends the next) when its echo is late.
  void give_up_if_late() {
    std::lock_guard lock(mutex_);
    if (done_ || std::chrono::steady_clock::now() - sent_at_ < kRoundTripTimeout) return;
    if (sent_ > warmup_) ++result_.lost;
    send_next_locked();
  }

  [[nodiscard]] bool done() const {
    std::lock_guard lock(mutex_);
    return done_;
  }

  /// Blocks until every round trip is answered or given up on (listener mode).
  NativePingPongResult wait_for_end() {
    std::unique_lock lock(mutex_);
    while (!done_) {
      if (!finished_.wait_for(lock, kRoundTripTimeout, [this] { return done_; })) {
        lock.unlock();
        give_up_if_late();
        lock.lock();
      }
    }
    return result_;
  }

  [[nodiscard]] NativePingPongResult result() const {
    std::lock_guard lock(mutex_);
    return result_;
  }

 private:
  void send_next_locked() {
    if (sent_ == total_) {
      done_ = true;
      finished_.notify_one();
      return;
    }
    sample_.stamp_ns(static_cast<std::int64_t>(sent_));
    ++sent_;
    sent_at_ = std::chrono::steady_clock::now();
    writer_.write(&sample_);
  }

  dds::DataWriter& writer_;
  v2x::RiskMap sample_;
  const std::size_t warmup_;
  const std::size_t total_;
  mutable std::mutex mutex_;
  std::condition_variable finished_;
  std::size_t sent_ = 0;  // pings written; the outstanding one has stamp sent_ - 1
  std::chrono::steady_clock::time_point sent_at_;
  bool done_ = false;
  NativePingPongResult result_;
};

/// Ping side, listener mode: hands each echo to the chain on the receive thread.
class PongListener final : public dds::DataReaderListener {
 public:
  PingChain* chain = nullptr;

  void on_data_available(dds::DataReader* reader) override {
    std::lock_guard lock(mutex_);
    take_all(*reader, sample_, [this](const v2x::RiskMap& m) { chain->on_echo(m.stamp_ns()); });
  }

 private:
  std::mutex mutex_;
  v2x::RiskMap sample_;
};

v2x::RiskMap payload_of(std::size_t payload_bytes) {
  v2x::RiskMap sample;
  sample.ego_id("bench");
  sample.cell_size_m(0.5);
  sample.step_times_s({0.0});
  const std::size_t cells = payload_bytes > kRiskMapOverheadBytes
                                ? (payload_bytes - kRiskMapOverheadBytes) / sizeof(float)
                                : 1;
  sample.cols(static_cast<std::uint32_t>(cells));
  sample.rows(1);
  sample.cells_f32(std::vector<float>(cells, 0.25F));
  return sample;
}

}  // namespace

const char* to_string(NativeMode mode) {
  return mode == NativeMode::kListener ? "listener" : "waitset";
}

NativePingPongResult fastdds_native_ping(const DdsConfig& config, const std::string& topic_prefix,
                                         std::size_t payload_bytes, std::size_t round_trips,
                                         std::size_t warmup, NativeMode mode) {
  PongListener listener;
  Legs legs(config, "bench_ping_native");
  dds::DataWriter* writer = legs.make_writer(ping_topic(topic_prefix), config);
  dds::DataReader* reader = legs.make_reader(pong_topic(topic_prefix),
                                             mode == NativeMode::kListener ? &listener : nullptr);
  struct Detach {
    Legs& legs;
    ~Detach() { legs.stop_listening(); }
  } detach{legs};

  const auto deadline = std::chrono::steady_clock::now() + kMatchTimeout;
  while (!legs.matched()) {
    if (std::chrono::steady_clock::now() > deadline) {
      throw std::runtime_error("Fast DDS native bench: the pong process never matched");
    }
    std::this_thread::sleep_for(10ms);
  }

  PingChain chain(*writer, payload_of(payload_bytes), warmup, round_trips);
  if (mode == NativeMode::kListener) {
    listener.chain = &chain;
    chain.start();
    return chain.wait_for_end();
  }
  DataAvailableWait data_available(*reader);
  v2x::RiskMap echo;
  chain.start();
  while (!chain.done()) {
    if (!data_available.wait(std::chrono::duration_cast<std::chrono::milliseconds>(kRoundTripTimeout))) {
      chain.give_up_if_late();
      continue;
    }
    take_all(*reader, echo, [&chain](const v2x::RiskMap& m) { chain.on_echo(m.stamp_ns()); });
  }
  return chain.result();
}

int fastdds_native_pong(const DdsConfig& config, const std::string& topic_prefix, NativeMode mode,
                        const std::atomic<bool>& stop) {
  EchoListener listener;
  Legs legs(config, "echo_native");
  listener.writer = legs.make_writer(pong_topic(topic_prefix), config);
  dds::DataReader* reader = legs.make_reader(ping_topic(topic_prefix),
                                             mode == NativeMode::kListener ? &listener : nullptr);
  if (mode == NativeMode::kListener) {
    while (!stop.load()) std::this_thread::sleep_for(50ms);
  } else {
    DataAvailableWait data_available(*reader);
    v2x::RiskMap ping;
    while (!stop.load()) {
      if (data_available.wait(50ms)) {
        take_all(*reader, ping, [&listener](v2x::RiskMap& m) { listener.writer->write(&m); });
      }
    }
  }
  legs.stop_listening();
  return 0;
}

}  // namespace cooperrisk::bus
