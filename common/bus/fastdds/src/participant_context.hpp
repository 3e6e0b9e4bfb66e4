#pragma once
// The Fast DDS entities of one bus: participant, publisher, subscriber, the
// registered types and the topics, plus the ready set its readers notify. Shared
// (shared_ptr) by the bus and every writer and reader made from it, so entities
// are deleted only after the last user, whatever the destruction order.

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <shared_mutex>
#include <string>

#include "cooperrisk/bus/bus.hpp"
#include "cooperrisk/bus/dds_config.hpp"
#include "cooperrisk/bus/detail/ready_set.hpp"
#include "participant_setup.hpp"

namespace cooperrisk::bus::fastdds {

class ParticipantContext {
 public:
  /// Creates the participant (see participant_setup.hpp) and the publisher and
  /// subscriber of the default partition. Throws std::runtime_error naming what Fast DDS refused.
  ParticipantContext(const DdsConfig& config, const std::string& node_name);
  /// Deletes every contained entity, then the participant.
  ~ParticipantContext();
  ParticipantContext(const ParticipantContext&) = delete;
  ParticipantContext& operator=(const ParticipantContext&) = delete;

  /// The topic `spec.topic`, created on first use with the type of `spec.type`
  /// (registered once per participant). Thread-safe. Throws std::runtime_error
  /// when the topic already exists with another type.
  [[nodiscard]] eprosima::fastdds::dds::Topic* topic(const detail::TopicSpec& spec);

  [[nodiscard]] eprosima::fastdds::dds::DomainParticipant& participant() { return *participant_; }
  /// The publisher / subscriber of DDS partition `partition` ("" = default),
  /// created on first use (Fast DDS sets partitions per publisher and subscriber,
  /// not per writer and reader). Thread-safe; they live as long as the context.
  [[nodiscard]] eprosima::fastdds::dds::Publisher& publisher(const std::string& partition = {});
  [[nodiscard]] eprosima::fastdds::dds::Subscriber& subscriber(const std::string& partition = {});
  [[nodiscard]] detail::ReadySet& ready_set() { return ready_set_; }
  [[nodiscard]] const DdsConfig& config() const { return config_; }

  /// Receive-thread deliveries (Delivery::kReceiveThread) hold this shared while
  /// they run and deliver only while bus_alive(); the bus, when destroyed, takes it
  /// exclusively and clears the flag, so no delivery uses a destroyed bus.
  [[nodiscard]] std::shared_mutex& delivery_mutex() { return delivery_mutex_; }
  [[nodiscard]] bool bus_alive() const { return bus_alive_; }
  /// Called by the bus's destructor; waits for running receive-thread deliveries.
  void detach_bus() {
    std::unique_lock lock(delivery_mutex_);
    bus_alive_ = false;
  }

 private:
  DdsConfig config_;
  // Released after the destructor has deleted the participant.
  std::optional<ParticipantIdLease> id_lease_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  detail::ReadySet ready_set_;
  std::shared_mutex delivery_mutex_;
  bool bus_alive_ = true;  // guarded by delivery_mutex_

  std::mutex mutex_;  // guards the maps
  std::map<std::string, eprosima::fastdds::dds::Publisher*> publishers_;    // by partition
  std::map<std::string, eprosima::fastdds::dds::Subscriber*> subscribers_;  // by partition
  std::set<msg::MessageType> registered_types_;
  std::map<std::string, std::pair<msg::MessageType, eprosima::fastdds::dds::Topic*>> topics_;
};

}  // namespace cooperrisk::bus::fastdds
