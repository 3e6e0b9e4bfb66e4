#include "participant.hpp"

#include <stdexcept>

#include "cooperrisk/bus/bus.hpp"
#include "domain_config.hpp"
#include "type_support.hpp"

namespace cooperrisk::bus::cyclone {

Participant::Participant(const DdsConfig& config, const std::string& node_name)
    : config_(config), domain_(DomainLease::acquire(config.domain_id, make_domain_xml(config))) {
  QosPtr qos(dds_create_qos());
  if (!qos) throw std::runtime_error("Cyclone DDS: dds_create_qos failed: out of memory");
  const std::string& name = config.participant_name.empty() ? node_name : config.participant_name;
  // Shown by DDS tools (e.g. `cyclonedds ps`, Wireshark's DDSI dissector).
  dds_qset_entity_name(qos.get(), name.c_str());
  participant_ = Entity(check_entity(
      dds_create_participant(domain_.id(), qos.get(), nullptr),
      "dds_create_participant(domain " + std::to_string(config.domain_id) + ", \"" + name + "\")"));
}

dds_entity_t Participant::topic(const std::string& name, msg::MessageType type) {
  std::lock_guard lock(topics_mutex_);
  if (auto it = topics_.find(name); it != topics_.end()) {
    if (it->second.type != type) {
      throw std::runtime_error("Cyclone DDS: topic \"" + name + "\" already carries " +
                               std::string(msg::wire_name(it->second.type)) + ", not " +
                               std::string(msg::wire_name(type)));
    }
    return it->second.entity.get();
  }
  // Bus::advertise/subscribe already refuse such names; this keeps the adapter's own
  // error readable (Cyclone 0.10 answers them with a bare BAD_PARAMETER, measured).
  if (!is_portable_topic_name(name)) {
    throw std::runtime_error("Cyclone DDS: topic name \"" + name +
                             "\" is invalid: Cyclone 0.10 allows only letters, digits, '_' "
                             "and '/', and no leading digit");
  }
  const TypeSupport& support = type_support(type);
  Entity topic(check_entity(
      dds_create_topic(participant_.get(), support.descriptor, name.c_str(), nullptr, nullptr),
      "dds_create_topic(\"" + name + "\", " + std::string(support.wire_name) + ")"));
  const dds_entity_t handle = topic.get();
  topics_.emplace(name, Topic{std::move(topic), type});
  return handle;
}

}  // namespace cooperrisk::bus::cyclone
