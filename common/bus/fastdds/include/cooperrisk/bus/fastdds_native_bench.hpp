#pragma once
// A ping/pong written directly on the Fast DDS DDS API, for `cooperrisk bench bus`:
// the same participant, transports and QoS as the Fast DDS bus, but no Bus, no
// conversion to the plain structs and no validation. It measures how much of the
// bus's Fast DDS latency is Fast DDS itself. No Fast DDS header is included here.

#include <atomic>
#include <cstddef>
#include <string>
#include <vector>

#include "cooperrisk/bus/dds_config.hpp"

namespace cooperrisk::bus {

struct NativePingPongResult {
  std::vector<double> per_hop_us;  ///< one per answered round trip: RTT / 2
  std::size_t lost = 0;            ///< round trips not answered within 1 s
};

/// Sends `warmup + round_trips` v2x::RiskMap samples of about `payload_bytes` on
/// <topic_prefix>/ping/v2x/risk_map, each after the previous one came back on
/// <topic_prefix>/pong/v2x/risk_map (from fastdds_native_pong in another process).
/// Throws std::runtime_error when the participant cannot be made or the peer does
/// not match within 30 s.
[[nodiscard]] NativePingPongResult fastdds_native_ping(const DdsConfig& config,
                                                       const std::string& topic_prefix,
                                                       std::size_t payload_bytes,
                                                       std::size_t round_trips, std::size_t warmup);

/// Echoes every ping sample on the pong topic from the Fast DDS listener (like
/// ddsperf's listener mode) until `stop`; returns the exit code.
int fastdds_native_pong(const DdsConfig& config, const std::string& topic_prefix,
                        const std::atomic<bool>& stop);

}  // namespace cooperrisk::bus
