#include "writer.hpp"

#include <atomic>
#include <exception>
#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <stdexcept>

#include "conversion.hpp"
#include "cooperrisk/core/clock.hpp"
#include "qos_mapping.hpp"

namespace cooperrisk::bus::fastdds {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

template <msg::Message T>
class FastDdsWriter final : public detail::ErasedWriter {
 public:
  FastDdsWriter(std::shared_ptr<ParticipantContext> context, const detail::TopicSpec& spec)
      : context_(std::move(context)), publisher_(&context_->publisher(spec.qos.partition)) {
    dds::Publisher& publisher = *publisher_;
    const dds::DataWriterQos qos =
        to_writer_qos(spec.qos, WireOf<T>::isKeyDefined(), context_->config(),
                      publisher.get_default_datawriter_qos());
    writer_ = publisher.create_datawriter(context_->topic(spec), qos);
    if (writer_ == nullptr) {
      throw std::runtime_error("Fast DDS bus: cannot create a writer on '" + spec.topic + "' (" +
                               to_string(spec.qos) + ")");
    }
  }

  ~FastDdsWriter() override { publisher_->delete_datawriter(writer_); }
  FastDdsWriter(const FastDdsWriter&) = delete;
  FastDdsWriter& operator=(const FastDdsWriter&) = delete;

  bool write(const void* message) override {
    bool ok = false;
    try {
      WireOf<T> wire;
      convert(*static_cast<const T*>(message), wire);
      const std::int64_t stamp_ns = SystemClock::wall_now_ns();
      const eprosima::fastrtps::Time_t stamp(static_cast<std::int32_t>(stamp_ns / 1'000'000'000),
                                             static_cast<std::uint32_t>(stamp_ns % 1'000'000'000));
      ok = writer_->write_w_timestamp(&wire, dds::HANDLE_NIL, stamp) == ReturnCode_t::RETCODE_OK;
    } catch (const std::exception&) {
      ok = false;  // conversion or serialization threw (e.g. out of memory)
    }
    (ok ? published_ : failed_).fetch_add(1, std::memory_order_relaxed);
    return ok;
  }

  bool wait_for_acknowledgments(std::chrono::nanoseconds timeout) override {
    const auto s = std::chrono::duration_cast<std::chrono::seconds>(timeout);
    const eprosima::fastrtps::Duration_t max_wait(static_cast<std::int32_t>(s.count()),
                                                  static_cast<std::uint32_t>((timeout - s).count()));
    return writer_->wait_for_acknowledgments(max_wait) == ReturnCode_t::RETCODE_OK;
  }

  [[nodiscard]] PublisherStatus status() const override {
    dds::PublicationMatchedStatus matched;
    writer_->get_publication_matched_status(matched);
    return {static_cast<std::uint32_t>(matched.current_count),
            published_.load(std::memory_order_relaxed), failed_.load(std::memory_order_relaxed)};
  }

 private:
  std::shared_ptr<ParticipantContext> context_;
  dds::Publisher* publisher_;  // of the writer's partition; owned by context_
  dds::DataWriter* writer_ = nullptr;
  std::atomic<std::uint64_t> published_{0};
  std::atomic<std::uint64_t> failed_{0};
};

}  // namespace

std::unique_ptr<detail::ErasedWriter> make_fastdds_writer(
    std::shared_ptr<ParticipantContext> context, const detail::TopicSpec& spec) {
  std::unique_ptr<detail::ErasedWriter> writer;
  msg::for_each_message_type([&]<class T>() {
    if (msg::MessageTraits<T>::type == spec.type) {
      writer = std::make_unique<FastDdsWriter<T>>(std::move(context), spec);
    }
  });
  return writer;
}

}  // namespace cooperrisk::bus::fastdds
