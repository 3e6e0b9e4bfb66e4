#include "qos_mapping.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace cooperrisk::bus::cyclone {

dds_duration_t to_duration(double seconds) {
  if (!(seconds > 0.0)) return DDS_INFINITY;
  const double ns = std::round(seconds * 1e9);
  // Durations beyond ~292 years are infinite for every practical purpose.
  if (ns >= static_cast<double>(std::numeric_limits<dds_duration_t>::max())) return DDS_INFINITY;
  return std::max<dds_duration_t>(1, static_cast<dds_duration_t>(ns));
}

QosPtr make_endpoint_qos(const QoS& qos, const DdsConfig& config) {
  QosPtr q(dds_create_qos());
  if (!q) throw std::runtime_error("Cyclone DDS: dds_create_qos failed: out of memory");

  if (qos.reliability == QoS::Reliability::kReliable) {
    // A zero blocking time would make every write fail as soon as the writer's
    // history is full; DDS's default is 100 ms.
    const dds_duration_t block = config.reliable_write_timeout_s > 0.0
                                     ? to_duration(config.reliable_write_timeout_s)
                                     : DDS_MSECS(100);
    dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, block);
  } else {
    dds_qset_reliability(q.get(), DDS_RELIABILITY_BEST_EFFORT, 0);
  }

  dds_qset_durability(q.get(), qos.durability == QoS::Durability::kTransientLocal
                                   ? DDS_DURABILITY_TRANSIENT_LOCAL
                                   : DDS_DURABILITY_VOLATILE);

  const bool keep_all = qos.history == QoS::History::kKeepAll;
  const auto depth = static_cast<std::int32_t>(
      std::clamp<std::uint32_t>(qos.depth, 1U, std::numeric_limits<std::int32_t>::max()));
  if (keep_all) {
    dds_qset_history(q.get(), DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED);
    dds_qset_resource_limits(q.get(), DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED,
                             kKeepAllMaxSamplesPerInstance);
  } else {
    dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, depth);
    dds_qset_resource_limits(q.get(), DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED,
                             DDS_LENGTH_UNLIMITED);
  }

  if (qos.durability == QoS::Durability::kTransientLocal) {
    // What a late joiner gets: Cyclone keeps the durability service's history for it
    // (KEEP_LAST 1 by default), not the writer's; both are the QoS's history here.
    dds_qset_durability_service(q.get(), 0, keep_all ? DDS_HISTORY_KEEP_ALL : DDS_HISTORY_KEEP_LAST,
                                keep_all ? DDS_LENGTH_UNLIMITED : depth, DDS_LENGTH_UNLIMITED,
                                DDS_LENGTH_UNLIMITED,
                                keep_all ? kKeepAllMaxSamplesPerInstance : DDS_LENGTH_UNLIMITED);
  }

  dds_qset_deadline(q.get(), to_duration(qos.deadline_s));
  dds_qset_lifespan(q.get(), to_duration(qos.lifespan_s));
  dds_qset_liveliness(q.get(),
                      qos.liveliness == QoS::Liveliness::kManualByTopic
                          ? DDS_LIVELINESS_MANUAL_BY_TOPIC
                          : DDS_LIVELINESS_AUTOMATIC,
                      to_duration(qos.liveliness_lease_s));
  return q;
}

}  // namespace cooperrisk::bus::cyclone
