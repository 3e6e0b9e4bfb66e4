#pragma once
// The Bus over Cyclone DDS (Eclipse Cyclone DDS 0.10, C API). Vendor headers stay in
// this library's sources: this header includes none, so users of the bus never see
// a dds_entity_t.
//
// Mapping (details and reasons in common/bus/cyclone/README.md):
//   * one DDS participant per bus, on a Cyclone domain configured from DdsConfig
//     (interface, multicast, unicast peers, socket buffers, large-message settings);
//     buses of one process on the same domain id share that domain;
//   * one DDS topic per topic name, typed with the idlc-generated v2x::* types;
//   * QoS maps one to one onto DDS reliability, durability, history, deadline,
//     lifespan and liveliness;
//   * listeners only mark a reader ready; spin_once() takes the samples (with loans)
//     on the calling thread, so DDS keeps KEEP_LAST n per key until then. With
//     Delivery::kReceiveThread the listener takes and runs the callback itself (on
//     Cyclone's receive thread, or inside publish() between buses of one process).
//
// Wire-level rejections: Cyclone drops undecodable samples inside its deserializer
// and reports nothing to the application, so SubscriptionStatus::rejected counts
// only the common layer's semantic validation on this bus.

#include <memory>
#include <string>

#include "cooperrisk/bus/bus.hpp"
#include "cooperrisk/bus/dds_config.hpp"

namespace cooperrisk::bus {

/// Creates a bus on a new Cyclone DDS participant named `config.participant_name`,
/// or `node_name` when that is empty. Publishers and subscriptions may outlive the
/// bus (they keep the participant alive), but their kSpin callbacks run only inside
/// its spin_once(). Throws std::runtime_error naming what failed (e.g. the domain
/// configuration Cyclone rejected, with Cyclone's own reason on stderr) when the
/// domain or participant cannot be created.
[[nodiscard]] std::unique_ptr<Bus> make_cyclone_bus(const DdsConfig& config,
                                                    const std::string& node_name);

/// The `<CycloneDDS>` XML this bus gives Cyclone for `config`: set it as
/// CYCLONEDDS_URI to run Cyclone's own tools (ddsperf) on the same settings.
[[nodiscard]] std::string cyclone_config_xml(const DdsConfig& config);

}  // namespace cooperrisk::bus
