#pragma once
// bus::QoS -> Fast DDS DataWriterQos / DataReaderQos. Every policy of bus::QoS is
// set explicitly on top of the given base (the participant's default QoS, so an
// XML profile still applies to what bus::QoS does not cover).

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "cooperrisk/bus/dds_config.hpp"
#include "cooperrisk/bus/qos.hpp"

namespace cooperrisk::bus::fastdds {

/// Instances (keys) one writer or reader can hold; more agents/nodes than a
/// scenario has. Fast DDS's default (10) would silently limit a topic to 10 keys.
inline constexpr int kMaxInstances = 256;
/// Samples per instance a KEEP_ALL history holds before a reliable write blocks.
inline constexpr int kKeepAllSamplesPerInstance = 100;

/// `keyed`: whether the topic type has a key (a keyless topic is one instance, and
/// its history is bounded by max_samples alone).
[[nodiscard]] eprosima::fastdds::dds::DataWriterQos to_writer_qos(
    const QoS& qos, bool keyed, const DdsConfig& config,
    eprosima::fastdds::dds::DataWriterQos base);

[[nodiscard]] eprosima::fastdds::dds::DataReaderQos to_reader_qos(
    const QoS& qos, bool keyed, eprosima::fastdds::dds::DataReaderQos base);

/// Seconds -> Fast DDS duration; <= 0 is infinite.
[[nodiscard]] eprosima::fastrtps::Duration_t to_duration(double seconds);

}  // namespace cooperrisk::bus::fastdds
