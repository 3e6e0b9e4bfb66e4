#pragma once
// The planning stage of `cooperrisk demo`: the embedded default scenario with its agents,
// the V2X fusion server, the risk service and, per CAV, the risk-aware MPC and its
// risk-blind baseline (eval/planning_run.hpp): their open-loop CR, and a closed-loop run
// in which the CAVs drive the risk-aware plans.
#include <nlohmann/json.hpp>

namespace cooperrisk::tools {

/// Runs `sim_seconds` open loop and again closed loop; returns the summary (throws
/// std::runtime_error if the scenario cannot be built or lock-step breaks).
[[nodiscard]] nlohmann::json run_demo_planning(double sim_seconds);

}  // namespace cooperrisk::tools
