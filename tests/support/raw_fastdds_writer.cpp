#include "raw_fastdds_writer.hpp"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastrtps/utils/md5.h>

#include <algorithm>
#include <condition_variable>
#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <mutex>
#include <stdexcept>

namespace cooperrisk::test {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::InstanceHandle_t;
using eprosima::fastrtps::rtps::SerializedPayload_t;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

using Bytes = std::vector<std::uint8_t>;

// A TopicDataType whose samples are finished CDR payloads (a Bytes object).
class RawType final : public dds::TopicDataType {
 public:
  RawType(const std::string& name, bool keyed) {
    setName(name.c_str());
    m_typeSize = 4096;  // initial buffer; payloads grow (PREALLOCATED_WITH_REALLOC)
    m_isGetKeyDefined = keyed;
    auto_fill_type_object(false);  // as the buses: no TypeObject (REFERENCE.md §8)
    auto_fill_type_information(false);
  }

  bool serialize(void* data, SerializedPayload_t* payload) override {
    const auto& bytes = *static_cast<const Bytes*>(data);
    if (bytes.size() < 4 || bytes.size() > payload->max_size) return false;
    std::copy(bytes.begin(), bytes.end(), payload->data);
    payload->length = static_cast<std::uint32_t>(bytes.size());
    payload->encapsulation = bytes[1] == 0x01 ? CDR_LE : CDR_BE;
    return true;
  }

  bool deserialize(SerializedPayload_t* payload, void* data) override {
    static_cast<Bytes*>(data)->assign(payload->data, payload->data + payload->length);
    return true;
  }

  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    return [data] { return static_cast<std::uint32_t>(static_cast<Bytes*>(data)->size()); };
  }

  void* createData() override { return new Bytes(); }
  void deleteData(void* data) override { delete static_cast<Bytes*>(data); }

  // The key hash of a leading string key: MD5 of its big-endian CDR form
  // (length with NUL, characters, NUL), as the generated types compute it.
  bool getKey(void* data, InstanceHandle_t* handle, bool /*force_md5*/) override {
    if (!m_isGetKeyDefined) return false;
    const auto& bytes = *static_cast<const Bytes*>(data);
    for (std::size_t i = 0; i < 16; ++i) handle->value[i] = 0;
    if (bytes.size() < 8) return true;
    const bool little = bytes[1] == 0x01;
    const std::uint32_t length = little ? (bytes[4] | bytes[5] << 8 | bytes[6] << 16 |
                                           static_cast<std::uint32_t>(bytes[7]) << 24)
                                        : (static_cast<std::uint32_t>(bytes[4]) << 24 |
                                           bytes[5] << 16 | bytes[6] << 8 | bytes[7]);
    if (length == 0 || length > bytes.size() - 8) return true;
    Bytes key = {static_cast<std::uint8_t>(length >> 24), static_cast<std::uint8_t>(length >> 16),
                 static_cast<std::uint8_t>(length >> 8), static_cast<std::uint8_t>(length)};
    key.insert(key.end(), bytes.begin() + 8, bytes.begin() + 8 + length);
    MD5 md5;
    md5.init();
    md5.update(key.data(), static_cast<unsigned int>(key.size()));
    md5.finalize();
    for (std::size_t i = 0; i < 16; ++i) handle->value[i] = md5.digest[i];
    return true;
  }
};

}  // namespace

struct RawFastDdsWriter::Impl : public dds::DataWriterListener {
  dds::DomainParticipant* participant = nullptr;
  dds::DataWriter* writer = nullptr;
  std::mutex mutex;
  std::condition_variable matched_changed;
  std::uint32_t matched = 0;  // guarded by mutex

  void on_publication_matched(dds::DataWriter* /*writer*/,
                              const dds::PublicationMatchedStatus& status) override {
    {
      std::lock_guard lock(mutex);
      matched = static_cast<std::uint32_t>(status.current_count);
    }
    matched_changed.notify_all();
  }

  ~Impl() override {
    if (participant != nullptr) {
      if (writer != nullptr) writer->set_listener(nullptr);
      participant->delete_contained_entities();
      dds::DomainParticipantFactory::get_instance()->delete_participant(participant);
    }
  }
};

RawFastDdsWriter::RawFastDdsWriter(const Options& options) : impl_(std::make_unique<Impl>()) {
  auto* factory = dds::DomainParticipantFactory::get_instance();
  dds::DomainParticipantQos pqos = factory->get_default_participant_qos();
  pqos.name("raw_fastdds_writer");
  pqos.transport().use_builtin_transports = false;
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->sendBufferSize = 4U << 20;
  udp->receiveBufferSize = 4U << 20;
  udp->interfaceWhiteList.emplace_back("127.0.0.1");  // tests stay on loopback
  pqos.transport().user_transports.push_back(udp);
  if (!options.multicast) {
    udp->maxInitialPeersRange = 32;
    eprosima::fastrtps::rtps::Locator_t any;
    any.kind = LOCATOR_KIND_UDPv4;
    eprosima::fastrtps::rtps::IPLocator::setIPv4(any, "0.0.0.0");
    pqos.wire_protocol().builtin.metatrafficUnicastLocatorList.push_back(any);
    eprosima::fastrtps::rtps::Locator_t local = any;
    eprosima::fastrtps::rtps::IPLocator::setIPv4(local, "127.0.0.1");
    pqos.wire_protocol().builtin.initialPeersList.push_back(local);
  }
  impl_->participant =
      factory->create_participant(static_cast<dds::DomainId_t>(options.domain_id), pqos);
  if (impl_->participant == nullptr) {
    throw std::runtime_error("RawFastDdsWriter: cannot create a participant on domain " +
                             std::to_string(options.domain_id));
  }
  dds::TypeSupport type(new RawType(options.type_name, options.keyed));
  if (type.register_type(impl_->participant) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("RawFastDdsWriter: cannot register type " + options.type_name);
  }
  dds::Topic* topic = impl_->participant->create_topic(options.topic, options.type_name,
                                                       impl_->participant->get_default_topic_qos());
  dds::Publisher* publisher =
      impl_->participant->create_publisher(impl_->participant->get_default_publisher_qos());
  if (topic == nullptr || publisher == nullptr) {
    throw std::runtime_error("RawFastDdsWriter: cannot create topic '" + options.topic + "'");
  }
  dds::DataWriterQos wqos = publisher->get_default_datawriter_qos();
  wqos.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
  wqos.durability().kind = dds::VOLATILE_DURABILITY_QOS;
  wqos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  wqos.history().depth = 10;
  wqos.endpoint().history_memory_policy =
      eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  impl_->writer = publisher->create_datawriter(topic, wqos, impl_.get(),
                                               dds::StatusMask::publication_matched());
  if (impl_->writer == nullptr) {
    throw std::runtime_error("RawFastDdsWriter: cannot create a writer on '" + options.topic + "'");
  }
}

RawFastDdsWriter::~RawFastDdsWriter() = default;

bool RawFastDdsWriter::write(const std::vector<std::uint8_t>& payload) {
  Bytes copy = payload;  // Fast DDS takes a non-const sample pointer
  return impl_->writer->write(&copy);
}

std::uint32_t RawFastDdsWriter::matched() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->matched;
}

bool RawFastDdsWriter::wait_for_matched(std::uint32_t count, std::chrono::milliseconds timeout) {
  std::unique_lock lock(impl_->mutex);
  return impl_->matched_changed.wait_for(lock, timeout, [&] { return impl_->matched >= count; });
}

}  // namespace cooperrisk::test
