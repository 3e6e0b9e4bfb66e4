#include "participant_context.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <stdexcept>

#include "checked_type.hpp"
#include "participant_setup.hpp"

namespace cooperrisk::bus::fastdds {

namespace dds = eprosima::fastdds::dds;

ParticipantContext::ParticipantContext(const DdsConfig& config, const std::string& node_name)
    : config_(config) {
  auto* factory = dds::DomainParticipantFactory::get_instance();
  // From the factory default, not PARTICIPANT_QOS_DEFAULT: a modified copy of the
  // constant would drop an XML profile (REFERENCE.md §8).
  dds::DomainParticipantQos qos =
      make_participant_qos(config, node_name, factory->get_default_participant_qos());
  const auto domain = static_cast<dds::DomainId_t>(config.domain_id);
  if (qos.wire_protocol().participant_id < 0) {
    // Not fixed by an XML profile: the smallest free id (participant_setup.hpp).
    id_lease_.emplace();
    qos.wire_protocol().participant_id = id_lease_->id();
    participant_ = factory->create_participant(domain, qos);
    if (participant_ == nullptr) {
      // A participant made outside the bus may hold that id: let Fast DDS number it.
      id_lease_.reset();
      qos.wire_protocol().participant_id = -1;
    }
  }
  if (participant_ == nullptr) participant_ = factory->create_participant(domain, qos);
  if (participant_ == nullptr) {
    throw std::runtime_error("Fast DDS bus: cannot create a participant on domain " +
                             std::to_string(config.domain_id) + " for '" + qos.name().to_string() +
                             "' (transport, interface or DDS Security setup refused; Fast DDS logs the reason)");
  }
  try {
    (void)publisher();
    (void)subscriber();
  } catch (...) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    throw;
  }
}

namespace {

// The entity of `partition` in `entities`, made by `create(qos)` on first use from
// `qos` (the default publisher or subscriber QoS) with the partition list set.
template <class Entity, class Qos, class Create>
Entity& in_partition(std::map<std::string, Entity*>& entities, const std::string& partition,
                     Qos qos, Create create, const char* what) {
  auto& entity = entities[partition];
  if (entity == nullptr) {
    for (const auto& name : dds_partitions(partition)) qos.partition().push_back(name.c_str());
    entity = create(qos);
    if (entity == nullptr) {
      entities.erase(partition);
      throw std::runtime_error(std::string("Fast DDS bus: cannot create a ") + what +
                               " in partition '" + partition + "'");
    }
  }
  return *entity;
}

}  // namespace

dds::Publisher& ParticipantContext::publisher(const std::string& partition) {
  std::lock_guard lock(mutex_);
  return in_partition(
      publishers_, partition, participant_->get_default_publisher_qos(),
      [this](const dds::PublisherQos& q) { return participant_->create_publisher(q); },
      "publisher");
}

dds::Subscriber& ParticipantContext::subscriber(const std::string& partition) {
  std::lock_guard lock(mutex_);
  return in_partition(
      subscribers_, partition, participant_->get_default_subscriber_qos(),
      [this](const dds::SubscriberQos& q) { return participant_->create_subscriber(q); },
      "subscriber");
}

ParticipantContext::~ParticipantContext() {
  participant_->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

dds::Topic* ParticipantContext::topic(const detail::TopicSpec& spec) {
  std::lock_guard lock(mutex_);
  if (auto it = topics_.find(spec.topic); it != topics_.end()) {
    if (it->second.first != spec.type) {
      throw std::runtime_error("Fast DDS bus: topic '" + spec.topic + "' already carries " +
                               std::string(msg::wire_name(it->second.first)) + ", not " +
                               std::string(msg::wire_name(spec.type)));
    }
    return it->second.second;
  }
  const std::string type_name(msg::wire_name(spec.type));
  if (!registered_types_.contains(spec.type)) {
    const dds::TypeSupport type = make_type_support(spec.type);
    if (type.register_type(participant_) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("Fast DDS bus: cannot register type " + type_name);
    }
    registered_types_.insert(spec.type);
  }
  dds::Topic* topic =
      participant_->create_topic(spec.topic, type_name, participant_->get_default_topic_qos());
  if (topic == nullptr) {
    throw std::runtime_error("Fast DDS bus: cannot create topic '" + spec.topic + "' (" +
                             type_name + ")");
  }
  topics_.emplace(spec.topic, std::make_pair(spec.type, topic));
  return topic;
}

}  // namespace cooperrisk::bus::fastdds
