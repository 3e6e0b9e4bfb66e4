// Native Fast DDS ping/pong (fastdds_native_bench.hpp). The participant, publisher
// and subscriber come from ParticipantContext and the writer/reader QoS from
// qos_mapping, so the transports and policies are the bus's; what is left out is
// the Bus itself: conversion, validation, the checked type, the ready set.

#include "cooperrisk/bus/fastdds_native_bench.hpp"

#include <chrono>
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

  dds::DataReader* make_reader(const std::string& topic_name, dds::DataReaderListener* listener) {
    dds::Subscriber& subscriber = context_.subscriber();
    reader_ = subscriber.create_datareader(
        topic(topic_name),
        fastdds::to_reader_qos(leg_qos(), v2x::RiskMap::isKeyDefined(),
                               subscriber.get_default_datareader_qos()),
        listener, dds::StatusMask::data_available());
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

/// Pong side: takes each ping and writes it back at once, on the receive thread.
class EchoListener final : public dds::DataReaderListener {
 public:
  dds::DataWriter* writer = nullptr;

  void on_data_available(dds::DataReader* reader) override {
    std::lock_guard lock(mutex_);  // UDP and SHM receive threads may both call
    dds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) writer->write(&sample_);
    }
  }

 private:
  std::mutex mutex_;
  v2x::RiskMap sample_;  // reused: its buffers keep their capacity
};

/// Ping side: publishes the stamp of each echo it takes.
class PongListener final : public dds::DataReaderListener {
 public:
  std::atomic<std::int64_t> last_stamp{-1};

  void on_data_available(dds::DataReader* reader) override {
    std::lock_guard lock(mutex_);
    dds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) last_stamp.store(sample_.stamp_ns(), std::memory_order_release);
    }
  }

 private:
  std::mutex mutex_;
  v2x::RiskMap sample_;
};

}  // namespace

NativePingPongResult fastdds_native_ping(const DdsConfig& config, const std::string& topic_prefix,
                                         std::size_t payload_bytes, std::size_t round_trips,
                                         std::size_t warmup) {
  PongListener listener;
  Legs legs(config, "bench_ping_native");
  dds::DataWriter* writer = legs.make_writer(ping_topic(topic_prefix), config);
  legs.make_reader(pong_topic(topic_prefix), &listener);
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

  NativePingPongResult result;
  result.per_hop_us.reserve(round_trips);
  for (std::size_t i = 0; i < warmup + round_trips; ++i) {
    const auto stamp = static_cast<std::int64_t>(i);
    sample.stamp_ns(stamp);
    const auto start = std::chrono::steady_clock::now();
    const bool written = writer->write(&sample);
    bool answered = false;
    while (written && std::chrono::steady_clock::now() - start < kRoundTripTimeout) {
      if (listener.last_stamp.load(std::memory_order_acquire) == stamp) {
        answered = true;
        break;
      }
    }
    const auto rtt = std::chrono::steady_clock::now() - start;
    if (i < warmup) continue;
    if (!answered) {
      ++result.lost;
      continue;
    }
    result.per_hop_us.push_back(std::chrono::duration<double, std::micro>(rtt).count() / 2.0);
  }
  return result;
}

int fastdds_native_pong(const DdsConfig& config, const std::string& topic_prefix,
                        const std::atomic<bool>& stop) {
  EchoListener listener;
  Legs legs(config, "echo_native");
  listener.writer = legs.make_writer(pong_topic(topic_prefix), config);
  legs.make_reader(ping_topic(topic_prefix), &listener);
  while (!stop.load()) std::this_thread::sleep_for(50ms);
  legs.stop_listening();
  return 0;
}

}  // namespace cooperrisk::bus
