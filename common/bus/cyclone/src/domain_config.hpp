#pragma once
// The Cyclone DDS domain configuration (its XML) built from DdsConfig.

#include <cstdint>
#include <string>

#include "cooperrisk/bus/dds_config.hpp"

namespace cooperrisk::bus::cyclone {

/// Settings the XML fixes for every CooperRisk process (not in DdsConfig). The
/// reasons are in common/bus/cyclone/README.md.
struct DomainTuning {
  /// UDP datagram limit; Cyclone's default (14720 B) splits a 1 MB risk map into
  /// ~800 fragments. 65500 B is the largest a UDP/IPv4 datagram can carry.
  std::uint32_t max_message_bytes = 65500;
  /// DDSI fragment size (Cyclone default 1344 B). Must stay below max_message_bytes.
  std::uint32_t fragment_bytes = 16000;
  /// Unacknowledged bytes a reliable writer may hold before it throttles; must
  /// exceed a few 1 MB samples (REFERENCE.md §8: >= 8 MB).
  std::uint32_t whc_high_bytes = 16U * 1024U * 1024U;
  /// Highest participant index with `ParticipantIndex auto` (Cyclone default 9).
  /// Cyclone takes one index per domain instance, i.e. per process of this domain
  /// on one host (all buses of a process share it), so the default would stop the
  /// 11th process. 119 is the most the default port mapping (250 ports per domain
  /// id) leaves room for.
  std::uint32_t max_auto_participant_index = 119;
};

/// Returns the `<CycloneDDS>` XML for dds_create_domain(): network interface,
/// multicast, unicast peers with `ParticipantIndex auto`, socket buffers and the
/// large-message settings of `tuning`. Values are XML-escaped.
/// DdsConfig::shared_memory does not apply: Debian's Cyclone is built without
/// iceoryx, so there is no shared-memory transport to switch.
[[nodiscard]] std::string make_domain_xml(const DdsConfig& config, const DomainTuning& tuning = {});

}  // namespace cooperrisk::bus::cyclone
