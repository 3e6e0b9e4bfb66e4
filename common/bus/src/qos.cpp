#include "cooperrisk/bus/qos.hpp"

#include <fnmatch.h>

namespace cooperrisk::bus {

std::string to_string(const QoS& qos) {
  std::string s = qos.reliability == QoS::Reliability::kReliable ? "reliable" : "best_effort";
  s += qos.durability == QoS::Durability::kTransientLocal ? "/transient_local" : "/volatile";
  s += qos.history == QoS::History::kKeepAll ? "/keep_all"
                                              : "/keep_last(" + std::to_string(qos.depth) + ")";
  if (qos.deadline_s > 0) s += "/deadline(" + std::to_string(qos.deadline_s) + "s)";
  if (qos.lifespan_s > 0) s += "/lifespan(" + std::to_string(qos.lifespan_s) + "s)";
  if (!qos.partition.empty()) s += "/partition(" + qos.partition + ")";
  return s;
}

std::vector<std::string> dds_partitions(const std::string& partition) {
  if (partition.empty()) return {};
  if (fnmatch(partition.c_str(), "", 0) == 0) return {partition, ""};
  return {partition};
}

bool partitions_match(const std::string& a, const std::string& b) {
  return a == b || fnmatch(a.c_str(), b.c_str(), 0) == 0 || fnmatch(b.c_str(), a.c_str(), 0) == 0;
}

}  // namespace cooperrisk::bus
