#pragma once
// `cooperrisk bench bus`: per-hop latency of our buses, measured the way Cyclone's
// ddsperf measures its own: ping/pong between two processes, per hop = RTT / 2,
// with ddsperf run in the same invocation on the same settings for comparison.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cooperrisk/bus/bus.hpp"
#include "cooperrisk/bus/bus_factory.hpp"
#include "cooperrisk/bus/dds_config.hpp"
#include "cooperrisk/bus/fastdds_native_bench.hpp"
#include "percentile.hpp"

namespace cooperrisk::tools {

/// Percentiles of a latency sample, microseconds.
struct LatencyStats {
  std::size_t samples = 0;
  std::size_t lost = 0;  ///< round trips that timed out
  double p50_us = 0;
  double p99_us = 0;
  double mean_us = 0;
};

[[nodiscard]] LatencyStats summarize(const std::vector<double>& values_us, std::size_t lost);

struct PingPongSpec {
  bus::BusKind local = bus::BusKind::kCyclone;   ///< this process: sends pings
  bus::BusKind remote = bus::BusKind::kCyclone;  ///< the echo process
  std::size_t payload_bytes = 1024;              ///< serialized size of one sample (approx.)
  std::size_t round_trips = 2000;
  std::size_t warmup = 50;
  bus::Delivery delivery = bus::Delivery::kSpin;  ///< both ends
  bus::DdsConfig dds;
  std::string dds_config_path;  ///< handed to the echo process; empty = loopback settings
};

/// Runs ping/pong of RiskMap samples against an echo process (echo.hpp). Per-hop
/// statistics (RTT / 2). Throws std::runtime_error when the peers never match.
[[nodiscard]] LatencyStats run_ping_pong(const PingPongSpec& spec);

/// The same ping/pong written directly on the Fast DDS API (fastdds_native_bench.hpp),
/// against `cooperrisk echo-native-fastdds` as the pong process: Fast DDS's own
/// latency on the bus's settings. `local` and `remote` of `spec` are ignored (Fast DDS
/// both ends); `delivery` picks the native mode of both ends: kSpin = waitset (an
/// application thread, like ddsperf's waitset mode), kReceiveThread = listener.
/// Throws std::runtime_error when the peers never match or the pong process exits
/// early.
[[nodiscard]] LatencyStats run_native_fastdds_ping_pong(const PingPongSpec& spec);

/// The native mode that matches a bus delivery (see run_native_fastdds_ping_pong).
[[nodiscard]] bus::NativeMode native_mode_of(bus::Delivery delivery);

/// argv to start the native Fast DDS pong process (this executable).
std::vector<std::string> native_fastdds_echo_command(std::uint32_t domain_id,
                                                     const std::string& topic_prefix,
                                                     bus::NativeMode mode,
                                                     const std::string& dds_config_path);

/// One summary line of `ddsperf ping` ("... size 1024 mean 16.7us min ... 50% 16.1us
/// 90% ... 99% 30.1us max ... cnt 29725"), microseconds. ddsperf records half of
/// each round trip (ddsperf.c: update_roundtrip(..., (tnow - source_timestamp) / 2)),
/// so these figures are already per hop.
struct DdsperfLine {
  std::size_t size = 0;
  double p50_us = 0;
  double p99_us = 0;
  std::size_t count = 0;
};
[[nodiscard]] std::optional<DdsperfLine> parse_ddsperf_line(std::string_view line);

struct DdsperfResult {
  std::string mode;  ///< "listener" (ddsperf default) or "waitset"
  std::size_t payload_bytes = 0;
  std::optional<LatencyStats> per_hop;  ///< nullopt when ddsperf failed
  std::string error;
};

/// Runs `ddsperf pong` and `ddsperf ping size S` as two processes for `seconds`
/// on the Cyclone settings `dds` maps to; per hop = medians of ddsperf's per-second
/// percentiles, which are per hop already (the first second is dropped as warm-up).
[[nodiscard]] DdsperfResult run_ddsperf(std::size_t payload_bytes, const std::string& mode,
                                        double seconds, const bus::DdsConfig& dds);

}  // namespace cooperrisk::tools
