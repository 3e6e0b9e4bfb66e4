#include "qos_mapping.hpp"

#include <algorithm>
#include <cstdint>

namespace cooperrisk::bus::fastdds {

namespace dds = eprosima::fastdds::dds;

eprosima::fastrtps::Duration_t to_duration(double seconds) {
  if (!(seconds > 0.0)) return eprosima::fastrtps::c_TimeInfinite;
  return eprosima::fastrtps::Duration_t(seconds);
}

namespace {

// The policies writer and reader QoS share (same member names on both classes).
template <class EntityQos>
void apply_common(const QoS& qos, bool keyed, EntityQos& out) {
  out.reliability().kind = qos.reliability == QoS::Reliability::kReliable
                               ? dds::RELIABLE_RELIABILITY_QOS
                               : dds::BEST_EFFORT_RELIABILITY_QOS;
  // Explicit on both sides: a Fast DDS writer defaults to TRANSIENT_LOCAL.
  out.durability().kind = qos.durability == QoS::Durability::kTransientLocal
                              ? dds::TRANSIENT_LOCAL_DURABILITY_QOS
                              : dds::VOLATILE_DURABILITY_QOS;

  const bool keep_all = qos.history == QoS::History::kKeepAll;
  const int depth = static_cast<int>(std::clamp<std::uint32_t>(qos.depth, 1U, 100000U));
  out.history().kind = keep_all ? dds::KEEP_ALL_HISTORY_QOS : dds::KEEP_LAST_HISTORY_QOS;
  out.history().depth = depth;

  // Fast DDS rejects max_samples < max_instances * max_samples_per_instance.
  const int per_instance = keep_all ? kKeepAllSamplesPerInstance : depth;
  const int instances = keyed ? kMaxInstances : 1;
  out.resource_limits().max_samples_per_instance = per_instance;
  out.resource_limits().max_instances = instances;
  out.resource_limits().max_samples = per_instance * instances;
  out.resource_limits().allocated_samples = std::min(per_instance * 4, 64);

  out.deadline().period = to_duration(qos.deadline_s);
  out.lifespan().duration = to_duration(qos.lifespan_s);
  out.liveliness().kind = qos.liveliness == QoS::Liveliness::kManualByTopic
                              ? dds::MANUAL_BY_TOPIC_LIVELINESS_QOS
                              : dds::AUTOMATIC_LIVELINESS_QOS;
  out.liveliness().lease_duration = to_duration(qos.liveliness_lease_s);

  // fastddsgen sizes unbounded sequences for 100 elements; payloads beyond that
  // (1 MB risk maps) need buffers that grow.
  out.endpoint().history_memory_policy =
      eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  // Data sharing needs bounded (plain) types, which ours are not; say so explicitly
  // instead of relying on AUTO.
  out.data_sharing().off();
}

}  // namespace

dds::DataWriterQos to_writer_qos(const QoS& qos, bool keyed, const DdsConfig& config,
                                 dds::DataWriterQos base) {
  apply_common(qos, keyed, base);
  // A timeout, not a period: 0 means do not block (to_duration would make it infinite).
  base.reliability().max_blocking_time =
      eprosima::fastrtps::Duration_t(std::max(0.0, config.reliable_write_timeout_s));
  // While samples are unacknowledged Fast DDS heartbeats every 3 s by default, so
  // a lost tail fragment of a 1 MB sample on a topic that then goes quiet is
  // repaired only 3 s later. Cyclone's default period is 100 ms; use it.
  base.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 100'000'000);
  if (qos.liveliness_lease_s > 0.0) {
    // Must be below the lease; Fast DDS rejects the QoS otherwise.
    base.liveliness().announcement_period = to_duration(qos.liveliness_lease_s * 0.5);
  }
  // Synchronous publishing: measured to carry 30 x 1.26 MB at 10 Hz reliable over
  // UDP and shared memory without loss, with lower latency than ASYNCHRONOUS
  // (0.4 vs 3.9 ms one way in one process; README.md, "Large data").
  base.publish_mode().kind = dds::SYNCHRONOUS_PUBLISH_MODE;
  return base;
}

dds::DataReaderQos to_reader_qos(const QoS& qos, bool keyed, dds::DataReaderQos base) {
  apply_common(qos, keyed, base);
  return base;
}

}  // namespace cooperrisk::bus::fastdds
