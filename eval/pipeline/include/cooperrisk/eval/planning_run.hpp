#pragma once
// The whole pipeline in one process with planners (paper Section III-D and Table 1's CR):
// world, agents, the V2X fusion node, the risk service and, for every CAV, one planner
// per variant (e.g. "risk_aware" and the risk-blind baseline: the same MPC with
// risk_weight = 0), all in lock-step on the in-process bus. Every variant plans every
// tick from the same state over the same risk maps, so their CR compare like for like.
//
// Open loop (default): the traffic model drives the CAVs; each plan is checked against
// the ground truth of the following ticks (eval::check_plan_collision: CR). Closed loop:
// the world moves every CAV along the plans of the variant that publishes on v2x/plan
// (the first one); the closed-loop metrics (collisions, progress, comfort) are of what the
// CAVs really drove, and the other variants are still scored open loop on those states.
//
// Plans whose horizon reaches past the end of the run are checked over the part the run
// covers (states outside the truth span are skipped, planning_metrics.hpp).

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cooperrisk/eval/perception_pipeline.hpp"
#include "cooperrisk/eval/planning_metrics.hpp"
#include "cooperrisk/planner/planner_node.hpp"

namespace cooperrisk::eval {

struct PlannerVariant {
  std::string name;  ///< e.g. "risk_aware", "risk_blind"
  /// MpcConfig::risk_weight of this variant; empty = the planner config's.
  std::optional<double> risk_weight;
};

struct PlanningSettings {
  /// Scenario, duration, detector, link; fusions are replaced by one V2X fusion node;
  /// closed_loop as in PipelineSettings.
  PipelineSettings pipeline;
  /// Registry name of the risk service's predictor (prediction/registry.hpp).
  std::string predictor = "map";
  /// The risk service's field (its maps) and the planners' analytic field.
  risk::RiskFieldConfig risk;
  /// The first variant publishes on v2x/plan (the one the world follows in closed loop);
  /// the others on <name>/plan.
  std::vector<PlannerVariant> variants{{"risk_aware", std::nullopt}, {"risk_blind", 0.0}};
  /// The planners' settings (ego_id, node_name, topics and mpc.risk_weight are set per
  /// CAV and variant).
  planner::PlannerNodeConfig planner = default_planner();
  [[nodiscard]] static planner::PlannerNodeConfig default_planner() {
    planner::PlannerNodeConfig c;
    c.ego_id = "-";  // set per CAV
    return c;
  }
  PlanCollisionConfig collision;
};

/// One colliding plan: whose, when, how far ahead, with what.
struct PlanCollisionRecord {
  std::string ego_id;
  std::int64_t plan_stamp_ns = 0;
  double after_s = 0.0;
  std::uint32_t object_id = 0;
};

struct VariantResult {
  CollisionRate cr;
  std::vector<PlanCollisionRecord> collisions;
  std::size_t plans = 0;
  std::size_t fallbacks = 0;
  double solve_ms_mean = 0.0;
  double solve_ms_max = 0.0;
  /// Per CAV: the plans as published, in tick order.
  std::map<std::string, std::vector<msg::Plan>> plans_by_ego;
};

struct PlanningResult {
  std::map<std::string, VariantResult> variants;
  /// Per CAV: what it really drove (closed loop), or its traffic-model motion (open loop).
  std::map<std::string, ClosedLoopMetrics> driven;
  /// Every tick's ground truth.
  std::vector<msg::GroundTruth> truth;
  PipelineResult pipeline;
};

/// Runs the scenario and scores every variant. Throws std::runtime_error for a scenario
/// that cannot be built, std::invalid_argument for a bad planner config or predictor.
[[nodiscard]] PlanningResult run_planning(const PlanningSettings& settings);

}  // namespace cooperrisk::eval
