#pragma once
// The planning stage of `cooperrisk demo`: the embedded default scenario with its agents,
// the fusion server, the risk service and, per CAV, the risk-aware MPC and its
// risk-blind baseline (eval/planning_run.hpp): their open-loop CR, and a closed-loop run
// in which the CAVs drive the risk-aware plans. The open-loop run is made once with V2X
// perception and once with the ego alone (single), so each gets a row of metrics.json
// (demo_report.hpp).
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "cooperrisk/eval/planning_run.hpp"

namespace cooperrisk::tools {

struct DemoPlanning {
  nlohmann::json summary;  ///< planning.json: the V2X runs, as the stage prints them
  eval::PlanningSettings settings;
  /// Open loop, by perception mode ("v2x", "single").
  std::map<std::string, eval::PlanningResult> open;
  eval::PlanningResult closed;           ///< V2X, the CAVs drive the risk-aware plans
  std::map<std::string, double> wall_s;  ///< per run: "v2x", "single", "closed"
};

/// Runs `sim_seconds` open loop (v2x and single) and closed loop (v2x); the risk maps at
/// `snapshot_time_s` are kept for the figures (throws std::runtime_error if the scenario
/// cannot be built or lock-step breaks).
[[nodiscard]] DemoPlanning run_demo_planning(double sim_seconds, double snapshot_time_s);

}  // namespace cooperrisk::tools
