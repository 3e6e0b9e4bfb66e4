#include "cooperrisk/eval/planning_run.hpp"

#include <algorithm>
#include <memory>
#include <stdexcept>

#include "cooperrisk/core/config.hpp"
#include "cooperrisk/planner/routes.hpp"
#include "cooperrisk/planner/scenario_route.hpp"
#include "cooperrisk/prediction/registry.hpp"

namespace cooperrisk::eval {
namespace {

struct Stage {
  std::unique_ptr<risk::RiskNode> risk;
  std::vector<std::unique_ptr<planner::PlannerNode>> planners;
  std::vector<bus::Subscription<msg::Plan>> plan_subs;
  bus::Subscription<msg::GroundTruth> truth_sub;
  bus::Subscription<msg::PredictionSet> predictions_sub;
  bus::Subscription<msg::RiskMap> maps_sub;
  bus::Subscription<msg::Status> status_sub;
  std::shared_ptr<void> observer;
};

}  // namespace

std::string variant_plan_topic(const std::vector<PlannerVariant>& variants, std::size_t index) {
  return index == 0 ? std::string("v2x/plan") : variants.at(index).name + "/plan";
}

VariantResult score_plans(std::map<std::string, std::vector<msg::Plan>> plans_by_ego,
                          const std::vector<msg::GroundTruth>& truth,
                          const PlanCollisionConfig& collision) {
  VariantResult v;
  v.plans_by_ego = std::move(plans_by_ego);
  const GroundTruthTimeline timeline(truth);
  CollisionRateAccumulator cr(collision);
  double solve_sum = 0.0;
  for (const auto& [ego_id, plans] : v.plans_by_ego) {
    for (const msg::Plan& plan : plans) {
      ++v.plans;
      if (plan.status == msg::PlanStatus::kFallback) ++v.fallbacks;
      solve_sum += plan.solve_time_s;
      v.solve_ms_max = std::max(v.solve_ms_max, 1e3 * plan.solve_time_s);
      const auto frame = std::lower_bound(
          truth.begin(), truth.end(), plan.stamp_ns,
          [](const msg::GroundTruth& g, std::int64_t t) { return g.stamp_ns < t; });
      if (frame == truth.end() || frame->stamp_ns != plan.stamp_ns) continue;
      const auto ego = find_ego(*frame, ego_id);
      if (!ego) continue;
      const PlanCollision c = cr.add(plan, *ego, timeline);
      if (c.collided) {
        v.collisions.push_back(
            {ego_id, plan.stamp_ns, c.first_collision_t_s.value_or(0.0), c.object_id.value_or(0)});
      }
    }
  }
  v.cr = cr.result();
  v.solve_ms_mean = v.plans > 0 ? 1e3 * solve_sum / static_cast<double>(v.plans) : 0.0;
  return v;
}

std::map<std::string, ClosedLoopMetrics> driven_metrics(const std::vector<msg::GroundTruth>& truth,
                                                        const std::vector<std::string>& egos,
                                                        const std::map<std::string, map::Polyline>& routes) {
  std::map<std::string, ClosedLoopMetrics> driven;
  if (truth.empty()) return driven;
  for (const std::string& ego_id : egos) {
    const auto ego = find_ego(truth.front(), ego_id);
    if (!ego) continue;
    const auto route = routes.find(ego_id);
    driven[ego_id] = closed_loop_metrics(
        truth, ego->object_id, {},
        route != routes.end() ? std::optional(route->second) : std::nullopt);
  }
  return driven;
}

std::optional<map::Polyline> start_route(const map::LaneGraph& lanes, const msg::GroundTruth& first,
                                         const std::string& ego_id,
                                         const std::set<map::LaneId>& route_lanes, double distance_m) {
  const auto ego = std::find_if(first.objects.begin(), first.objects.end(),
                                [&](const msg::GroundTruthObject& o) { return o.agent_id == ego_id; });
  if (ego == first.objects.end()) return std::nullopt;
  const auto start = lanes.nearest_lane({ego->box.x_m, ego->box.y_m},
                                        planner::RouteSearch{}.max_lane_distance_m,
                                        map::HeadingHint{ego->box.yaw_rad});
  if (!start) return std::nullopt;
  // From the ego's lane along the successor that is a route lane (the first one without
  // route lanes); the route ends where none is, at a lane seen before, or past distance_m.
  std::vector<map::Point2> points;
  std::set<map::LaneId> seen;
  double length_m = 0.0;
  for (const map::Lane* lane = lanes.lane(start->lane_id); lane != nullptr;) {
    seen.insert(lane->id);
    points.insert(points.end(), lane->centre.points().begin(), lane->centre.points().end());
    length_m += lane->centre.length_m();
    if (length_m >= distance_m) break;
    const map::Lane* next = nullptr;
    for (const map::LaneId id : lane->successors) {
      if (seen.contains(id) || (!route_lanes.empty() && !route_lanes.contains(id))) continue;
      next = lanes.lane(id);
      break;
    }
    lane = next;
  }
  return map::Polyline::create(std::move(points));  // joins: consecutive duplicates dropped
}

std::vector<std::string> scenario_cavs(const sim::ScenarioConfig& scenario) {
  std::vector<std::string> cavs;
  for (const sim::GeneratedAgentConfig& a : scenario.agents) {
    if (a.kind == sim::AgentKind::kCav) cavs.push_back(a.id);
  }
  return cavs;
}

PlanningNodeConfigs planning_node_configs(const PlanningSettings& settings,
                                          const std::vector<std::string>& cavs) {
  PlanningNodeConfigs nodes;
  nodes.risk.wait_for = {"fusion"};
  nodes.risk.predictor = settings.predictor;
  nodes.risk.risk = settings.risk;
  // The maps rate severity for an ego at the speed the plans drive up to.
  nodes.risk.severity_min_ego_speed_mps = settings.planner.mpc.desired_speed_mps;
  for (std::size_t v = 0; v < settings.variants.size(); ++v) {
    const PlannerVariant& variant = settings.variants[v];
    for (const std::string& ego : cavs) {
      planner::PlannerNodeConfig pc = settings.planner;
      pc.ego_id = ego;
      pc.node_name = "planner_" + variant.name + "_" + ego;
      pc.plan_topic = variant_plan_topic(settings.variants, v);
      pc.wait_for = {nodes.risk.node_name};
      if (variant.risk_weight) pc.mpc.risk_weight = *variant.risk_weight;
      pc.risk = settings.risk;
      nodes.planners.push_back(std::move(pc));
    }
  }
  return nodes;
}

PipelineSettings planning_pipeline(const PlanningSettings& settings) {
  PipelineSettings pipeline = settings.pipeline;
  FusionNodeConfig fusion;  // the default topics the risk node reads
  fusion.mode = settings.perception;
  fusion.plausibility = settings.plausibility;
  pipeline.fusions = {fusion};
  if (!pipeline.scenario_file.empty())
    pipeline.scenario = config::load_file<sim::ScenarioConfig>(pipeline.scenario_file);
  return pipeline;
}

PlanningResult run_planning(const PlanningSettings& settings) {
  PipelineSettings pipeline = planning_pipeline(settings);
  const sim::ScenarioConfig& scenario = pipeline.scenario;

  PlanningResult result;
  const std::vector<std::string> cavs = scenario_cavs(scenario);
  std::map<std::string, std::set<map::LaneId>> routes;  // per CAV: its scenario route
  for (const std::string& cav : cavs) routes[cav] = planner::scenario_route_lanes(scenario, cav);
  const PlanningNodeConfigs nodes = planning_node_configs(settings, cavs);
  std::optional<map::LaneGraph> lanes;  // the world's, for the routes' progress
  pipeline.add_nodes = [&](bus::Bus& bus, const sim::WorldSource& world) {
    if (world.lane_graph() != nullptr) lanes = *world.lane_graph();
    auto stage = std::make_shared<Stage>();
    const risk::RiskNodeConfig& rc = nodes.risk;
    stage->risk = std::make_unique<risk::RiskNode>(
        bus, rc, prediction::make_predictor_from_file(settings.predictor, "", "predictor"),
        world.lane_graph());
    AddedNodes added{{rc.node_name}, stage};
    for (const planner::PlannerNodeConfig& pc : nodes.planners) {
      stage->planners.push_back(std::make_unique<planner::PlannerNode>(
          bus, pc, world.lane_graph(), routes[pc.ego_id]));
      added.lock_step_names.push_back(pc.node_name);
    }
    for (std::size_t v = 0; v < settings.variants.size(); ++v) {
      const PlannerVariant& variant = settings.variants[v];
      const std::string topic = variant_plan_topic(settings.variants, v);
      stage->plan_subs.push_back(bus.subscribe<msg::Plan>(
          topic, bus::QoS::reliable(100).in_partition(bus::kAnyPartition),
          [&result, name = variant.name](const msg::Plan& p, const bus::SampleInfo&) {
            result.variants[name].plans_by_ego[p.ego_id].push_back(p);
          }));
    }
    stage->predictions_sub = bus.subscribe<msg::PredictionSet>(
        rc.predictions_topic, bus::QoS::reliable(100),
        [&result](const msg::PredictionSet& p, const bus::SampleInfo&) {
          result.predictions_by_ego[p.ego_id].push_back(p);
        });
    const auto snapshot_ns =
        static_cast<std::int64_t>(std::min(settings.snapshot_time_s, 1e9) * 1e9);
    stage->maps_sub = bus.subscribe<msg::RiskMap>(
        rc.risk_map_topic, bus::QoS::reliable(100),
        [&result, snapshot_ns](const msg::RiskMap& m, const bus::SampleInfo&) {
          if (m.stamp_ns > snapshot_ns) return;
          const auto kept = result.snapshot_maps.find(m.ego_id);
          if (kept == result.snapshot_maps.end() || kept->second.stamp_ns <= m.stamp_ns)
            result.snapshot_maps[m.ego_id] = m;
        });
    stage->status_sub =
        bus.subscribe<msg::Status>("v2x/status", bus::QoS::reliable(100),
                                   [&result](const msg::Status& st, const bus::SampleInfo&) {
                                     for (const msg::StageLatency& l : st.latencies) {
                                       result.stage_latencies[l.stage].add(l.latency_s);
                                     }
                                   });
    stage->truth_sub = bus.subscribe<msg::GroundTruth>(
        "v2x/ground_truth", bus::QoS::reliable(10),
        [&result](const msg::GroundTruth& g, const bus::SampleInfo&) {
          if (result.truth.empty() || g.frame > result.truth.back().frame)
            result.truth.push_back(g);
        });
    if (settings.observe) stage->observer = settings.observe(bus);
    return added;
  };
  result.pipeline = run_pipeline(pipeline);

  // Score: CR per variant, and what every CAV drove.
  for (const PlannerVariant& variant : settings.variants) {
    VariantResult& v = result.variants[variant.name];
    v = score_plans(std::move(v.plans_by_ego), result.truth, settings.collision);
  }
  std::map<std::string, map::Polyline> driven_routes;
  for (const std::string& cav : cavs) {
    if (!lanes || result.truth.empty()) break;
    if (auto route = start_route(*lanes, result.truth.front(), cav, routes[cav]))
      driven_routes.emplace(cav, std::move(*route));
  }
  result.driven = driven_metrics(result.truth, cavs, driven_routes);
  return result;
}

}  // namespace cooperrisk::eval
