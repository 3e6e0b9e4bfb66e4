#pragma once
// QoS -> Cyclone dds_qos_t, for writers and readers alike (the same policies on both
// sides, so a writer and a reader of one QoS always match).

#include <cstdint>

#include "cooperrisk/bus/dds_config.hpp"
#include "cooperrisk/bus/qos.hpp"
#include "entity.hpp"

namespace cooperrisk::bus::cyclone {

/// Samples kept per instance under KEEP_ALL. DDS's own default is unlimited, which
/// lets a stalled subscriber of 1 MB maps exhaust memory; at the limit a reliable
/// writer blocks (up to reliable_write_timeout_s) instead.
inline constexpr std::int32_t kKeepAllMaxSamplesPerInstance = 1000;

/// Seconds -> dds_duration_t; 0 (and negative) -> DDS_INFINITY ("none").
[[nodiscard]] dds_duration_t to_duration(double seconds);

/// Builds the reader/writer QoS: reliability (max_blocking_time =
/// `config.reliable_write_timeout_s`), durability, history, resource limits,
/// deadline, lifespan and liveliness. Throws std::runtime_error when Cyclone is out
/// of memory.
[[nodiscard]] QosPtr make_endpoint_qos(const QoS& qos, const DdsConfig& config);

}  // namespace cooperrisk::bus::cyclone
