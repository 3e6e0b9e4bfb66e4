#pragma once
// DdsConfig -> DomainParticipantQos: participant name, transports (UDPv4 with our
// socket buffers and interface, optional shared memory) and discovery (multicast
// or unicast peers).

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <cstdint>
#include <string>

#include "cooperrisk/bus/dds_config.hpp"

namespace cooperrisk::bus::fastdds {

/// Highest domain id whose RTPS ports fit in 16 bits. Fast DDS calls exit() on a
/// larger one, so it is checked before the participant is made.
inline constexpr std::uint32_t kMaxDomainId = 232;
/// Participant ids probed on each unicast peer (Fast DDS default 4). Every bus is
/// one participant, and a test process or a host may hold more than four.
inline constexpr std::uint32_t kUnicastPeerParticipants = 32;

/// Builds the participant QoS on top of `base` (the factory default).
/// Throws std::runtime_error for a domain id out of range, an interface without an
/// IPv4 address or a peer that does not resolve.
[[nodiscard]] eprosima::fastdds::dds::DomainParticipantQos make_participant_qos(
    const DdsConfig& config, const std::string& node_name,
    eprosima::fastdds::dds::DomainParticipantQos base);

/// The participant id of one of this process's participants: the smallest id no other
/// live lease holds, released on destruction. Fast DDS 2.9.1 numbers a process's
/// participants 0, 1, 2, ... and never reuses an id, and an id fixes the discovery port,
/// so after kUnicastPeerParticipants participants over a process's life (a test
/// process, a node that re-creates its bus) unicast peers no longer find the new ones.
/// Thread-safe (one process-wide registry).
class ParticipantIdLease {
 public:
  ParticipantIdLease();
  ~ParticipantIdLease();
  ParticipantIdLease(const ParticipantIdLease&) = delete;
  ParticipantIdLease& operator=(const ParticipantIdLease&) = delete;
  [[nodiscard]] std::int32_t id() const { return id_; }

 private:
  std::int32_t id_;
};

/// IPv4 address of `name_or_address`: a dotted address is returned as is, an
/// interface name ("lo", "eth0") is looked up with getifaddrs. Throws when none.
[[nodiscard]] std::string interface_ipv4(const std::string& name_or_address);

/// IPv4 address of a peer given as address or host name. Throws when none.
[[nodiscard]] std::string peer_ipv4(const std::string& host);

}  // namespace cooperrisk::bus::fastdds
