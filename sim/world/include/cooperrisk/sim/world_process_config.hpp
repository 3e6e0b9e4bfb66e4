#pragma once
// The config file of the cooperrisk-world process: which scenario to run, for how
// long, how fast, and the world node's settings. Paths are relative to the file.
//
//   scenario: ../../scenarios/crossroad_signal.yaml
//   duration_s: 20          # null = the scenario's duration_s
//   real_time_factor: 1.0   # 0 = as fast as the lock-step peers allow
//   world: {closed_loop: true, lock_step_nodes: [cav1, cav2, rsu1, rsu2, fusion]}

#include <optional>
#include <string>

#include "cooperrisk/sim/world_node.hpp"

namespace cooperrisk::sim {

struct WorldProcessConfig {
  /// Scenario YAML (deploy/scenarios/*.yaml); required unless given by --scenario.
  std::string scenario;
  /// Sim seconds to publish; empty = the scenario's duration_s.
  std::optional<double> duration_s;
  /// Sim seconds per wall second; 0 = as fast as possible (lock-step experiments),
  /// 1 = wall-time deployment.
  double real_time_factor = 0.0;
  WorldNodeConfig world;

  template <class V>
  void visit_config(V& v) {
    v("scenario", scenario, "scenario YAML, relative to this file (or --scenario)");
    v("duration_s", duration_s, "sim seconds to publish; null = the scenario's duration_s");
    v("real_time_factor", real_time_factor,
      "sim seconds per wall second; 0 = as fast as the peers allow");
    v("world", world, "the world node (rate, lock-step peers, closed loop)");
  }
};

}  // namespace cooperrisk::sim
