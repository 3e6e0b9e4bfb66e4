#include "cooperrisk/bus/qos.hpp"

namespace cooperrisk::bus {

std::string to_string(const QoS& qos) {
  std::string s = qos.reliability == QoS::Reliability::kReliable ? "reliable" : "best_effort";
  s += qos.durability == QoS::Durability::kTransientLocal ? "/transient_local" : "/volatile";
  s += qos.history == QoS::History::kKeepAll ? "/keep_all"
                                              : "/keep_last(" + std::to_string(qos.depth) + ")";
  if (qos.deadline_s > 0) s += "/deadline(" + std::to_string(qos.deadline_s) + "s)";
  if (qos.lifespan_s > 0) s += "/lifespan(" + std::to_string(qos.lifespan_s) + "s)";
  return s;
}

}  // namespace cooperrisk::bus
