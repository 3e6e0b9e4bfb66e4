#pragma once
// One bus's DDS participant and its topics. Shared (std::shared_ptr) by the bus and
// by every writer and reader created on it, so entities are deleted children first
// whatever order the application destroys bus, publishers and subscriptions in.

#include <dds/dds.h>

#include <map>
#include <mutex>
#include <string>

#include "cooperrisk/bus/dds_config.hpp"
#include "cooperrisk/msg/messages.hpp"
#include "domain.hpp"
#include "entity.hpp"

namespace cooperrisk::bus::cyclone {

class Participant {
 public:
  /// Joins (or creates) the domain of `config` and creates a participant named
  /// `config.participant_name`, or `node_name` when empty. Throws
  /// std::runtime_error naming the step that failed.
  Participant(const DdsConfig& config, const std::string& node_name);

  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;
  ~Participant() = default;

  [[nodiscard]] dds_entity_t handle() const noexcept { return participant_.get(); }
  [[nodiscard]] const DdsConfig& config() const noexcept { return config_; }

  /// The topic `name` of `type`, created on first use and shared by all writers and
  /// readers of this participant. Thread-safe. Throws std::runtime_error when the
  /// name is already used with another type, or when Cyclone refuses the topic.
  dds_entity_t topic(const std::string& name, msg::MessageType type);

  /// The parent of writers / readers in DDS partition `partition`: the participant
  /// for the default partition (""), else a publisher / subscriber of that
  /// partition created on first use. Thread-safe.
  dds_entity_t publisher(const std::string& partition);
  dds_entity_t subscriber(const std::string& partition);

 private:
  struct Topic {
    Entity entity;
    msg::MessageType type;
  };

  DdsConfig config_;
  DomainLease domain_;  // declared first: released after the participant is deleted
  Entity participant_;
  std::mutex topics_mutex_;  // guards the three maps
  std::map<std::string, Topic> topics_;  // deleted before the participant
  std::map<std::string, Entity> publishers_;   // by partition
  std::map<std::string, Entity> subscribers_;  // by partition
};

}  // namespace cooperrisk::bus::cyclone
