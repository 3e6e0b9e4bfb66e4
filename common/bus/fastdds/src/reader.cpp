#include "reader.hpp"

#include <atomic>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <mutex>
#include <shared_mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "checked_type.hpp"
#include "conversion.hpp"
#include "cooperrisk/core/clock.hpp"
#include "qos_mapping.hpp"

namespace cooperrisk::bus::fastdds {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

/// Samples one drain() takes at most, so a flooding writer cannot keep the spinning
/// thread in one reader; the rest is taken by the next spin.
constexpr std::size_t kMaxSamplesPerDrain = 4096;

template <msg::Message T>
class FastDdsReader final : public detail::ErasedReader,
                            public detail::Drainable,
                            public dds::DataReaderListener {
 public:
  FastDdsReader(std::shared_ptr<ParticipantContext> context, const detail::TopicSpec& spec,
                detail::ErasedCallback callback, Bus& bus)
      : context_(std::move(context)),
        subscriber_(&context_->subscriber(spec.qos.partition)),
        spec_(spec),
        callback_(std::move(callback)),
        bus_(bus) {
    dds::Subscriber& subscriber = *subscriber_;
    const dds::DataReaderQos qos =
        to_reader_qos(spec.qos, WireOf<T>::isKeyDefined(), subscriber.get_default_datareader_qos());
    const dds::StatusMask mask = dds::StatusMask::data_available()
                                 << dds::StatusMask::requested_deadline_missed();
    reader_ = subscriber.create_datareader(context_->topic(spec), qos, this, mask);
    if (reader_ == nullptr) {
      throw std::runtime_error("Fast DDS bus: cannot create a reader on '" + spec.topic + "' (" +
                               to_string(spec.qos) + ")");
    }
  }

  /// Spin mode: on the spinning thread, possibly from this reader's own callback.
  /// Receive mode: any thread but the callback's own.
  ~FastDdsReader() override {
    reader_->set_listener(nullptr);
    if (spec_.delivery == Delivery::kReceiveThread) {
      std::lock_guard lock(receive_mutex_);  // let a running delivery finish
    } else if (destroyed_flag_ != nullptr) {
      *destroyed_flag_ = true;  // destroyed by its own callback inside drain()
    }
    // Delete the DDS reader before leaving the ready set: no notify can follow.
    subscriber_->delete_datareader(reader_);
    context_->ready_set().remove(this);
  }
  FastDdsReader(const FastDdsReader&) = delete;
  FastDdsReader& operator=(const FastDdsReader&) = delete;

  // --- Fast DDS receive threads ---------------------------------------------------
  void on_data_available(dds::DataReader* reader) override {
    if (spec_.delivery == Delivery::kSpin) {
      // Do not take here: samples wait in the DDS cache (KEEP_LAST per key applies)
      // until the node's thread drains them.
      context_->ready_set().notify(this);
      return;
    }
    // Delivery::kReceiveThread. Fast DDS calls this from several threads (UDP and
    // shared-memory receivers, a local writer's thread for intra-process delivery):
    // one drain at a time, and none once the bus is gone (the typed callback and
    // report_problem use it).
    std::shared_lock alive(context_->delivery_mutex());
    if (!context_->bus_alive()) return;
    std::lock_guard lock(receive_mutex_);
    // `reader`, not reader_: this may run before create_datareader() has returned.
    while (take_and_deliver(*reader).more) {
    }
  }

  void on_requested_deadline_missed(
      dds::DataReader* /*reader*/,
      const eprosima::fastrtps::RequestedDeadlineMissedStatus& status) override {
    deadline_missed_.store(static_cast<std::uint64_t>(status.total_count),
                           std::memory_order_relaxed);
  }

  // --- spinning thread ------------------------------------------------------------
  std::size_t drain() override {
    const Drained drained = take_and_deliver(*reader_);
    if (drained.more) context_->ready_set().notify(this);  // the next spin goes on
    return drained.handled;
  }

  // --- any thread -----------------------------------------------------------------
  [[nodiscard]] SubscriptionStatus status() const override {
    dds::SubscriptionMatchedStatus matched;
    reader_->get_subscription_matched_status(matched);
    return {static_cast<std::uint32_t>(matched.current_count),
            received_.load(std::memory_order_relaxed), rejected_.load(std::memory_order_relaxed),
            deadline_missed_.load(std::memory_order_relaxed)};
  }

  [[nodiscard]] std::size_t available() const override {
    // Never-read samples; this reader only takes, so these are the untaken ones.
    return static_cast<std::size_t>(reader_->get_unread_count(false));
  }

 private:
  struct Drained {
    std::size_t handled = 0;  ///< samples delivered or rejected
    bool more = false;        ///< stopped at kMaxSamplesPerDrain with samples left
  };

  /// Takes samples until the cache is empty (or kMaxSamplesPerDrain takes) and runs
  /// the callback on each valid one. Returns early when the callback destroyed this
  /// reader (spin mode), touching no member after that.
  Drained take_and_deliver(dds::DataReader& reader) {
    Drained drained;
    bool destroyed = false;
    destroyed_flag_ = &destroyed;
    for (std::size_t n = 0; n < kMaxSamplesPerDrain; ++n) {
      dds::SampleInfo info;
      ReturnCode_t result;
      bool last_ok = true;
      std::vector<std::string> errors;
      {
        DeserializeScope scope;  // Fast DDS deserializes inside take, on this thread
        result = reader.take_next_sample(&wire_, &info);
        last_ok = scope.last_ok();
        errors = std::move(scope.errors());
      }
      for (auto& error : errors) {
        rejected_.fetch_add(1, std::memory_order_relaxed);
        ++drained.handled;
        bus_.report_problem({spec_.topic, spec_.type, std::move(error)});
      }
      if (result != ReturnCode_t::RETCODE_OK) {
        destroyed_flag_ = nullptr;
        return drained;  // NO_DATA: the cache is empty
      }
      if (!info.valid_data || !last_ok) continue;  // dispose/unregister, or malformed
      convert(wire_, plain_);
      const SampleInfo sample_info{info.source_timestamp.to_ns(), SystemClock::wall_now_ns()};
      received_.fetch_add(1, std::memory_order_relaxed);
      ++drained.handled;
      callback_(&plain_, sample_info);
      if (destroyed) return drained;  // the callback destroyed this subscription
    }
    destroyed_flag_ = nullptr;
    drained.more = true;
    return drained;
  }

  std::shared_ptr<ParticipantContext> context_;
  dds::Subscriber* subscriber_;  // of the reader's partition; owned by context_
  detail::TopicSpec spec_;
  detail::ErasedCallback callback_;
  Bus& bus_;  // alive while we deliver: inside spin_once(), or checked (receive thread)
  dds::DataReader* reader_ = nullptr;
  WireOf<T> wire_;  // reused across takes: its buffers keep their capacity
  T plain_;
  bool* destroyed_flag_ = nullptr;  // set while take_and_deliver() runs
  std::mutex receive_mutex_;        // one receive-thread delivery at a time
  std::atomic<std::uint64_t> received_{0};
  std::atomic<std::uint64_t> rejected_{0};
  std::atomic<std::uint64_t> deadline_missed_{0};
};

}  // namespace

std::unique_ptr<detail::ErasedReader> make_fastdds_reader(
    std::shared_ptr<ParticipantContext> context, const detail::TopicSpec& spec,
    detail::ErasedCallback callback, Bus& bus) {
  std::unique_ptr<detail::ErasedReader> reader;
  msg::for_each_message_type([&]<class T>() {
    if (msg::MessageTraits<T>::type == spec.type) {
      reader =
          std::make_unique<FastDdsReader<T>>(std::move(context), spec, std::move(callback), bus);
    }
  });
  return reader;
}

}  // namespace cooperrisk::bus::fastdds
