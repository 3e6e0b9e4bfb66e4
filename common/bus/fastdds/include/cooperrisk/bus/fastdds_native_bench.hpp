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

/// Where each side takes its samples and writes the next one, as in ddsperf's two
/// modes: on the Fast DDS receive thread (`listener`), or on an application thread
/// woken by a WaitSet on the reader's DATA_AVAILABLE status (`waitset`).
enum class NativeMode { kListener, kWaitSet };

[[nodiscard]] const char* to_string(NativeMode mode);

struct NativePingPongResult {
  std::vector<double> per_hop_us;  ///< one per answered round trip: RTT / 2
  std::size_t lost = 0;            ///< round trips not answered within 1 s
};

/// Sends `warmup + round_trips` v2x::RiskMap samples of about `payload_bytes` on
/// <topic_prefix>/ping/v2x/risk_map, each after the previous one came back on
/// <topic_prefix>/pong/v2x/risk_map (from fastdds_native_pong in another process).
/// Like ddsperf, the thread that takes an echo (per `mode`) writes the next ping at
/// once; an echo missing for 1 s counts as lost and the next ping goes out.
/// Throws std::runtime_error when the participant cannot be made or the peer does
/// not match within 30 s.
[[nodiscard]] NativePingPongResult fastdds_native_ping(const DdsConfig& config,
                                                       const std::string& topic_prefix,
                                                       std::size_t payload_bytes,
                                                       std::size_t round_trips, std::size_t warmup,
                                                       NativeMode mode);

/// Echoes every ping sample on the pong topic, taken per `mode`, until `stop`;
/// returns the exit code.
int fastdds_native_pong(const DdsConfig& config, const std::string& topic_prefix, NativeMode mode,
                        const std::atomic<bool>& stop);

}  // namespace cooperrisk::bus
