#pragma once
// The message bus over eProsima Fast DDS 2.9 (RTPS/DDS). One bus owns one
// DomainParticipant with one publisher and one subscriber; every topic of the
// catalog (msg/messages.hpp) maps to a DDS topic of the same name whose type is
// the fastddsgen type of the same scoped name ("v2x::RiskMap"), so Fast DDS and
// Cyclone DDS processes interoperate on one domain.
//
// Mapping (details and measured limits in common/bus/fastdds/README.md):
//   * QoS: every field of bus::QoS is set explicitly on both sides (reliability,
//     durability, history, deadline, lifespan, liveliness), starting from the
//     participant's default writer/reader QoS.
//   * Transports from DdsConfig: UDPv4 with the configured socket buffers and
//     interface, shared memory on one host (optional), multicast or unicast
//     discovery through `peers`.
//   * Threading: Fast DDS receive threads only mark a reader ready; spin_once()
//     takes the samples from the DDS reader cache, converts and delivers them on
//     the calling thread. A Delivery::kReceiveThread subscription is taken and
//     delivered at once on the Fast DDS receive thread (or inside publish() of a
//     writer of the same process). Writers may be used from any thread; a reliable
//     write may block up to DdsConfig::reliable_write_timeout_s when the history
//     is full.
//   * A payload that does not deserialize is dropped, counted in
//     SubscriptionStatus::rejected and reported to the problem callback.
//
// No Fast DDS header is included here: the vendor stays inside this library.

#include <memory>
#include <string>

#include "cooperrisk/bus/bus.hpp"
#include "cooperrisk/bus/dds_config.hpp"

namespace cooperrisk::bus {

/// Creates a bus on a new Fast DDS participant in `config.domain_id`, named
/// `config.participant_name`, or `node_name` when that is empty.
/// Throws std::runtime_error naming what failed (an unknown network interface, a
/// peer that does not resolve, a participant Fast DDS refused to create).
/// Entities (participant, topics, writers, readers) live until the bus and every
/// Publisher/Subscription made from it are destroyed, in any order.
[[nodiscard]] std::unique_ptr<Bus> make_fastdds_bus(const DdsConfig& config,
                                                    const std::string& node_name);

}  // namespace cooperrisk::bus
