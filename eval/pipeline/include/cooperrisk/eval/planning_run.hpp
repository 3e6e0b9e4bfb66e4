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
//
// Also kept, for the prediction metrics of the fused view and figures: every
// PredictionSet the risk service published (per CAV, tick order) and, per CAV, one risk
// map (the last one stamped at or before `snapshot_time_s`).

#include <algorithm>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "cooperrisk/eval/perception_pipeline.hpp"
#include "cooperrisk/eval/planning_metrics.hpp"
#include "cooperrisk/map/lane_graph.hpp"
#include "cooperrisk/planner/planner_node.hpp"
#include "cooperrisk/risk/risk_node.hpp"

namespace cooperrisk::eval {

struct PlannerVariant {
  std::string name;  ///< e.g. "risk_aware", "risk_blind"
  /// MpcConfig::risk_weight of this variant; empty = the planner config's.
  std::optional<double> risk_weight;
};

struct PlanningSettings {
  /// Scenario, duration, detector, link; fusions are replaced by one fusion node named
  /// "fusion" on the default topics, of mode `perception`; closed_loop as in
  /// PipelineSettings.
  PipelineSettings pipeline;
  PerceptionMode perception = PerceptionMode::kV2x;
  /// The fusion node's misbehaviour check of shared detections.
  fusion::PlausibilityConfig plausibility;
  /// World time [s] of the risk map kept per CAV (PlanningResult::snapshot_maps): the
  /// last map stamped at or before it (a large value keeps the last map of the run).
  double snapshot_time_s = 1e9;
  /// Registry name of the risk service's predictor (prediction/registry.hpp).
  std::string predictor = "map";
  /// The risk service's field (its maps) and the planners' analytic field.
  risk::RiskFieldConfig risk;
  /// The first variant publishes on v2x/plan (the one the world follows in closed loop);
  /// the others on <name>/plan. Empty: no planners (perception and prediction only).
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
  /// Optional: attaches observers to the run's bus (e.g. a recorder) once every node
  /// exists, before the first tick; what it returns is kept until the run ends. An
  /// observer's subscriptions only read, so the run's results do not change.
  std::function<std::shared_ptr<void>(bus::Bus&)> observe;
};

/// A stage latency as the nodes reported it on v2x/status.
struct StageLatencyStats {
  std::size_t samples = 0;
  double mean_s = 0.0;
  double max_s = 0.0;
  /// Counts one report (running mean, so the order of reports matters only to rounding).
  void add(double latency_s) {
    ++samples;
    mean_s += (latency_s - mean_s) / static_cast<double>(samples);
    max_s = std::max(max_s, latency_s);
  }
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
  /// Per CAV: the risk service's predictions as published, in tick order.
  std::map<std::string, std::vector<msg::PredictionSet>> predictions_by_ego;
  /// Per CAV: its risk map at PlanningSettings::snapshot_time_s.
  std::map<std::string, msg::RiskMap> snapshot_maps;
  /// Per stage name (over every node reporting it, e.g. both CAVs' planners).
  std::map<std::string, StageLatencyStats> stage_latencies;
  PipelineResult pipeline;
};

/// The plan topic of variant `index` (planning settings above): v2x/plan for the first,
/// <name>/plan for the others.
[[nodiscard]] std::string variant_plan_topic(const std::vector<PlannerVariant>& variants,
                                             std::size_t index);

/// Scores one variant's plans (per CAV, in tick order) against the ground truth of the
/// run (every tick, ascending frames): CR with `collision`, the colliding plans, plan and
/// fallback counts, solve times. A plan whose stamp has no truth frame, or whose ego is
/// not in that frame, is counted in `plans` but not evaluated.
[[nodiscard]] VariantResult score_plans(std::map<std::string, std::vector<msg::Plan>> plans_by_ego,
                                        const std::vector<msg::GroundTruth>& truth,
                                        const PlanCollisionConfig& collision);

/// What each of `egos` drove over `truth` (closed_loop_metrics of its truth object, found
/// by agent id in the first frame; an ego absent there is left out), with the progress
/// along `routes[ego]` where given.
[[nodiscard]] std::map<std::string, ClosedLoopMetrics> driven_metrics(
    const std::vector<msg::GroundTruth>& truth, const std::vector<std::string>& egos,
    const std::map<std::string, map::Polyline>& routes = {});

/// The route an ego starts on, as one polyline (its lanes' centre lines joined): from
/// the lane nearest its pose in `first` (heading-matched, within 4 m) along the successors
/// that are in `route_lanes` (the scenario's route, planner::scenario_route_lanes; without
/// any, the first successor), until no successor qualifies, a lane repeats (a roundabout
/// is left, not circled) or `distance_m` is covered. Nullopt when the ego is not in
/// `first` or no lane is near it. Beyond the route's end, progress is measured along its
/// last segment's extension (Polyline::project).
[[nodiscard]] std::optional<map::Polyline> start_route(const map::LaneGraph& lanes,
                                                       const msg::GroundTruth& first,
                                                       const std::string& ego_id,
                                                       const std::set<map::LaneId>& route_lanes,
                                                       double distance_m = 1000.0);

/// The pipeline run_planning() runs: settings.pipeline with its scenario loaded (from
/// scenario_file, if set) and one fusion node of mode `perception` on the default topics.
[[nodiscard]] PipelineSettings planning_pipeline(const PlanningSettings& settings);

/// The CAVs of `scenario`, in the order of its agents.
[[nodiscard]] std::vector<std::string> scenario_cavs(const sim::ScenarioConfig& scenario);

/// The configs of the nodes run_planning() adds to the pipeline (and `cooperrisk deploy`
/// writes for one process each): the risk service (waiting for "fusion") and, per
/// variant and CAV, a planner named planner_<variant>_<cav> on the variant's plan topic,
/// waiting for the risk service.
struct PlanningNodeConfigs {
  risk::RiskNodeConfig risk;
  std::vector<planner::PlannerNodeConfig> planners;  ///< variant-major, CAVs in order
};
[[nodiscard]] PlanningNodeConfigs planning_node_configs(const PlanningSettings& settings,
                                                        const std::vector<std::string>& cavs);

/// Runs the scenario and scores every variant. Throws std::runtime_error for a scenario
/// that cannot be built, std::invalid_argument for a bad planner config or predictor.
[[nodiscard]] PlanningResult run_planning(const PlanningSettings& settings);

}  // namespace cooperrisk::eval
