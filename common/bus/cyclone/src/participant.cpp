#include "participant.hpp"

#include <stdexcept>
#include <vector>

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

namespace {

// Partitions are publisher / subscriber QoS in Cyclone: a writer's own partition
// setting is not applied, so each partition gets its own parent entity.
dds_entity_t partition_parent(dds_entity_t participant, const std::string& partition,
                              std::map<std::string, Entity>& parents, bool publisher) {
  if (partition.empty()) return participant;
  auto& parent = parents[partition];
  if (!parent) {
    QosPtr qos(dds_create_qos());
    if (!qos) throw std::runtime_error("Cyclone DDS: dds_create_qos failed: out of memory");
    const std::vector<std::string> names = dds_partitions(partition);
    std::vector<const char*> pointers;
    for (const auto& name : names) pointers.push_back(name.c_str());
    dds_qset_partition(qos.get(), static_cast<std::uint32_t>(pointers.size()), pointers.data());
    const std::string what = std::string(publisher ? "dds_create_publisher" : "dds_create_subscriber") +
                             "(partition \"" + partition + "\")";
    parent = Entity(check_entity(publisher ? dds_create_publisher(participant, qos.get(), nullptr)
                                           : dds_create_subscriber(participant, qos.get(), nullptr),
                                 what));
  }
  return parent.get();
}

}  // namespace

dds_entity_t Participant::publisher(const std::string& partition) {
  std::lock_guard lock(topics_mutex_);
  return partition_parent(participant_.get(), partition, publishers_, true);
}

dds_entity_t Participant::subscriber(const std::string& partition) {
  std::lock_guard lock(topics_mutex_);
  return partition_parent(participant_.get(), partition, subscribers_, false);
}

}  // namespace cooperrisk::bus::cyclone
