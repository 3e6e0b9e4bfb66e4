#include "stage_bench.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <set>
#include <stdexcept>

#include "cooperrisk/agents/agent_sensor.hpp"
#include "cooperrisk/agents/lidar_detector.hpp"
#include "cooperrisk/agents/point_cloud_adapters.hpp"
#include "cooperrisk/core/config.hpp"
#include "cooperrisk/eval/prediction_samples.hpp"
#include "cooperrisk/fusion/late_fusion.hpp"
#include "cooperrisk/planner/mpc.hpp"
#include "cooperrisk/planner/planner_node.hpp"
#include "cooperrisk/planner/risk_map_field.hpp"
#include "cooperrisk/planner/routes.hpp"
#include "cooperrisk/planner/scenario_route.hpp"
#include "cooperrisk/prediction/registry.hpp"
#include "cooperrisk/risk/risk_map_builder.hpp"
#include "cooperrisk/risk/risk_node.hpp"
#include "cooperrisk/sim/scenario.hpp"
#include "demo_world.hpp"

namespace cooperrisk::tools {
namespace {

constexpr const char* kEgoId = "cav1";
constexpr std::int64_t kNsPerS = 1'000'000'000;
constexpr double kTickS = 0.1;  // the world's tick: the warm start's previous plan
constexpr std::size_t kWarmIterations = 10;
constexpr std::size_t kColdIterations = 150;

const std::vector<std::string> kStages = {
    "lidar_scan", "detect_pcl",     "fusion",    "predict_map", "predict_cooperrisk",
    "risk_map",   "risk_map_naive", "plan_warm", "plan_cold"};

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// ---- the scene ------------------------------------------------------------------------

// One agent's sensor, scan and PCL detections at the scene time.
struct AgentView {
  agents::AgentSensor sensor;
  sim::LidarScan scan;
  std::vector<geometry::Polygon> regions;
  std::vector<msg::Detection> detections;
};

struct Scene {
  sim::ScenarioConfig scenario;
  std::unique_ptr<sim::WorldSource> world;  // at kSceneTimeS: the LiDAR scene, lanes
  sim::LidarScene lidar_scene;
  std::vector<AgentView> agents;  // cav1 first
  msg::Pose3 ego_carrier;         // cav1 on the ground
  double ego_speed_mps = 0.0;
  eval::PredictionSample sample;  // cav1's view of the ground-truth tracks
  msg::PredictionSet map_predictions;
  risk::RiskNodeConfig risk;  // the risk node's defaults (field and map)
  msg::RiskMap risk_map;
};

std::unique_ptr<sim::WorldSource> default_world(const sim::ScenarioConfig& scenario) {
  std::string error;
  auto world = sim::make_generated_world(scenario, &error);
  if (!world) throw std::runtime_error("default scenario: " + error);
  return world;
}

// The world stepped at its node's 10 Hz to kSceneTimeS (as record_world steps it).
void advance(sim::WorldSource& world) {
  const eval::SampleConfig rate;
  const auto ticks = static_cast<int>(std::lround(kSceneTimeS * rate.world_rate_hz));
  for (int k = 1; k <= ticks; ++k) world.advance_to(k / rate.world_rate_hz);
}

void build_lidar(Scene& s, bool all_agents) {
  s.lidar_scene = agents::scene_of(*s.world);
  const agents::LidarDetector detector{agents::LidarDetectorConfig{}};
  std::vector<sim::AgentState> agent_states = s.world->agents();
  std::stable_partition(agent_states.begin(), agent_states.end(),
                        [](const sim::AgentState& a) { return a.agent_id == kEgoId; });
  if (agent_states.empty() || agent_states.front().agent_id != kEgoId) {
    throw std::runtime_error(std::string("default scenario: no agent ") + kEgoId + " at t = " +
                             fixed(kSceneTimeS, 1) + " s");
  }
  for (std::size_t i = 0; i < agent_states.size(); ++i) {
    if (i > 0 && !all_agents) break;
    AgentView v;
    v.sensor = agents::sensor_for(agent_states[i], 1 + i);
    v.scan = agents::scan_of(s.lidar_scene, v.sensor);
    v.regions = agents::static_regions(s.lidar_scene, v.sensor);
    agents::DetectionResult r =
        detector.detect(agents::to_point_cloud(v.scan), v.sensor.sensor_in_ground(), v.regions);
    if (!r.ok()) throw std::runtime_error("detector on " + v.sensor.agent_id + ": " + r.error);
    v.detections = std::move(r.detections);
    s.agents.push_back(std::move(v));
  }
}

void build_predictions(Scene& s, bool risk_map) {
  // A second instance of the (deterministic) world, recorded past the scene time by the
  // future horizon and one more sample period (rounding of the tick times), so that the
  // objects there have their full history and future.
  auto recorded = default_world(s.scenario);
  eval::SampleConfig c;
  c.ego_id = kEgoId;
  const double future_s = static_cast<double>(c.future_steps) * c.future_period_s;
  const eval::SampleSet set =
      eval::extract_samples(*recorded, kSceneTimeS + future_s + c.sample_period_s, c);
  if (!set.ok()) throw std::runtime_error("prediction samples: " + set.error);
  const auto at = std::find_if(set.samples.begin(), set.samples.end(), [](const auto& sample) {
    return std::abs(sample.t_s - kSceneTimeS) < 1e-6;
  });
  if (at == set.samples.end() || at->ego_id != kEgoId) {
    throw std::runtime_error(std::string("prediction samples: no view of ") + kEgoId +
                             " at t = " + fixed(kSceneTimeS, 1) + " s");
  }
  s.sample = *at;
  if (!risk_map) return;
  auto map = prediction::make_predictor_from_file("map", "", "stage bench");
  prediction::PredictionResult r = map->predict(
      {s.sample.ego_id, s.sample.stamp_ns, s.sample.ego_pose, s.sample.objects, s.world->lane_graph()});
  if (!r.error.empty()) throw std::runtime_error("map predictor: " + r.error);
  s.map_predictions = std::move(r.set);
  s.map_predictions.ego_id = s.sample.ego_id;
  s.map_predictions.stamp_ns = s.sample.stamp_ns;
  s.map_predictions.ego_pose = s.sample.ego_pose;
  risk::RiskMapBuilder builder(s.risk.risk, s.risk.risk_map);
  s.risk_map = builder.build(s.map_predictions, {0.0, 0.0, 0.0, s.ego_speed_mps}).map;
}

// ---- timing ---------------------------------------------------------------------------

using Clock = std::chrono::steady_clock;

// Nearest-rank percentile of sorted values.
double percentile(const std::vector<double>& sorted, double p) {
  const auto rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(sorted.size())));
  return sorted[std::clamp<std::size_t>(rank, 1, sorted.size()) - 1];
}

double median(const std::vector<double>& sorted) {
  const std::size_t n = sorted.size();
  return n % 2 == 1 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
}

class Timer {
 public:
  explicit Timer(const StageBenchOptions& o) : o_(o) {}

  /// Runs `run` warmup + repetitions times, timing the last `repetitions` (`warmup`:
  /// the options' unless given).
  void time(StageTiming& t, const std::function<void()>& run,
            std::optional<std::size_t> warmup = std::nullopt) const {
    const std::size_t skip = warmup.value_or(o_.warmup);
    const std::size_t total = skip + o_.repetitions;
    if (o_.progress) o_.progress(t.name, 0, total);
    std::vector<double> ms;
    for (std::size_t i = 0; i < total; ++i) {
      const auto started = Clock::now();
      run();
      const double elapsed = std::chrono::duration<double, std::milli>(Clock::now() - started).count();
      if (i >= skip) ms.push_back(elapsed);
      if (o_.progress) o_.progress(t.name, i + 1, total);
    }
    std::sort(ms.begin(), ms.end());
    t.median_ms = median(ms);
    t.p90_ms = percentile(ms, 0.9);
    t.min_ms = ms.front();
    t.runs = ms.size();
  }

 private:
  const StageBenchOptions& o_;
};

template <class T>
void keep(const T& value) {
  // The result must be observable, or the call could be optimised away.
  asm volatile("" : : "g"(&value) : "memory");
}

// ---- the stages -----------------------------------------------------------------------

void bench_lidar(const Scene& s, const Timer& timer, StageTiming& t) {
  const AgentView& ego = s.agents.front();
  const sim::LidarSimulator lidar(ego.sensor.lidar);
  const sim::Rigid3 pose = ego.sensor.world_from_sensor();
  std::mt19937_64 rng(ego.sensor.lidar.seed);
  sim::LidarScan scan;  // reused between runs, as the agent node does
  timer.time(t, [&] {
    lidar.scan(s.lidar_scene, pose, rng, scan, ego.sensor.ignore_id);
    keep(scan);
  });
  t.workload = "cav1 64 x " + std::to_string(ego.sensor.lidar.azimuth_columns) + " scan, " +
               std::to_string(s.lidar_scene.participants.size()) + " participants, " +
               std::to_string(s.lidar_scene.occluders.size()) + " occluders, " +
               std::to_string(scan.points.size()) + " points";
}

void bench_detect(const Scene& s, const Timer& timer, StageTiming& t) {
  const AgentView& ego = s.agents.front();
  const agents::LidarDetector detector{agents::LidarDetectorConfig{}};
  const msg::Pose3 mount = ego.sensor.sensor_in_ground();
  std::size_t found = 0;
  timer.time(t, [&] {
    const agents::DetectionResult r = detector.detect(agents::to_point_cloud(ego.scan), mount, ego.regions);
    found = r.detections.size();
    keep(r);
  });
  t.workload = "PCL detector on cav1's " + std::to_string(ego.scan.points.size()) +
               " points, " + std::to_string(ego.regions.size()) + " static regions -> " +
               std::to_string(found) + " detections";
}

void bench_fusion(const Scene& s, const Timer& timer, StageTiming& t) {
  const std::int64_t tick_ns = std::llround(kSceneTimeS * kNsPerS);
  std::vector<fusion::SourceFrame> frames;
  std::size_t in = 0;
  for (const AgentView& a : s.agents) {
    frames.push_back({a.sensor.agent_id, a.sensor.agent_id == kEgoId, a.sensor.sensor_pose(),
                      tick_ns, a.detections});
    in += a.detections.size();
  }
  const fusion::FusionConfig config;
  fusion::FusionCounts c;
  timer.time(t, [&] {
    const fusion::FusionResult r = fusion::fuse(config, s.ego_carrier, frames, tick_ns);
    c = r.counts;
    keep(r);
  });
  t.workload = "late fusion for cav1 of " + std::to_string(frames.size()) + " agents' PCL frames (" +
               std::to_string(in) + " detections; " + std::to_string(c.agents_used) +
               " agents in range, " + std::to_string(c.in) + " in, " +
               std::to_string(c.out_of_range) + " out of range, " + std::to_string(c.suppressed) +
               " suppressed, " + std::to_string(c.kept) + " kept)";
}

void bench_predictor(const Scene& s, const Timer& timer, StageTiming& t, const std::string& name) {
  std::unique_ptr<prediction::Predictor> predictor;
  const std::vector<std::string> names = prediction::predictor_names();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    t.unavailable = "predictor \"" + name + "\" is not registered in this build";
    return;
  }
  try {
    predictor = prediction::make_predictor_from_file(name, "", "stage bench");
  } catch (const std::exception& e) {
    t.unavailable = "predictor \"" + name + "\" cannot be created: " + e.what();
    return;
  }
  const prediction::PredictionInput input{s.sample.ego_id, s.sample.stamp_ns, s.sample.ego_pose,
                                          s.sample.objects, s.world->lane_graph()};
  std::size_t modes = 0;
  timer.time(t, [&] {
    const prediction::PredictionResult r = predictor->predict(input);
    modes = 0;
    for (const auto& o : r.set.objects) modes += o.modes.size();
    keep(r);
  });
  t.workload = "\"" + name + "\" predictor on cav1's " + std::to_string(s.sample.objects.size()) +
               " tracks (2 s history) -> " + std::to_string(modes) + " modes";
}

std::string grid_text(const risk::RiskMapConfig& m) {
  return std::to_string(m.cols) + " x " + std::to_string(m.rows) + " x " +
         std::to_string(m.step_times_s.size());
}

std::size_t mode_count(const msg::PredictionSet& set) {
  std::size_t n = 0;
  for (const auto& o : set.objects) n += o.modes.size();
  return n;
}

void bench_risk_map(const Scene& s, const Timer& timer, StageTiming& t) {
  risk::RiskMapBuilder builder(s.risk.risk, s.risk.risk_map);
  const risk::EgoState ego{0.0, 0.0, 0.0, s.ego_speed_mps};
  timer.time(t, [&] {
    const risk::RiskMapResult r = builder.build(s.map_predictions, ego);
    keep(r);
  });
  t.workload = "risk map " + grid_text(s.risk.risk_map) + " of " +
               std::to_string(s.map_predictions.objects.size()) + " objects' " +
               std::to_string(mode_count(s.map_predictions)) + " map-predictor modes (" +
               std::to_string(s.risk.risk_map.threads) + " threads, truncated)";
}

void bench_risk_map_naive(const Scene& s, const Timer& timer, StageTiming& t) {
  const risk::RiskField field(s.risk.risk);
  const risk::ModeTracks tracks = risk::make_mode_tracks(s.map_predictions, field.config());
  const risk::EgoState ego{0.0, 0.0, 0.0, s.ego_speed_mps};
  timer.time(t, [&] {
    const std::vector<double> cells = risk::reference_risk_grid(field, s.risk.risk_map, tracks, ego);
    keep(cells);
  }, 0);  // seconds per run and nothing to warm: no warm-up run
  t.workload = "the same map, every cell x every mode, no truncation, 1 thread (no warm-up run)";
}

struct PlanSetup {
  planner::MpcPlanner planner{planner::PlannerNodeConfig{}.mpc};
  std::optional<planner::ReferencePath> path;
  std::string route;
  std::unique_ptr<planner::RiskMapField> previous_source;  // the map at the previous plan
  std::unique_ptr<planner::RiskMapField> source;           // a tick later
  planner::MpcSolution previous;
  planner::PathState x0;
};

// As planner_bench: the previous plan (cold, from the ego, at the map's stamp), and the
// state a tick later on it, from which both benchmarks plan with the map 0.1 s old.
PlanSetup plan_setup(const Scene& s) {
  PlanSetup p;
  const planner::EgoPose ego{s.ego_carrier.x_m, s.ego_carrier.y_m, s.ego_carrier.yaw_rad,
                             s.ego_speed_mps};
  std::string why;
  const planner::PlannerNodeConfig node;
  auto routes = planner::route_candidates(*s.world->lane_graph(), ego,
                                          {node.route_distance_m, 4.0}, &why);
  if (routes.empty()) throw std::runtime_error("planner route of cav1: " + why);
  const std::size_t chosen = *planner::choose_route(
      routes, "", planner::scenario_route_lanes(s.scenario, kEgoId));
  p.path = routes[chosen].path;
  p.route = routes[chosen].name;
  p.previous_source =
      std::make_unique<planner::RiskMapField>(s.risk_map, s.risk_map.ego_pose, 0.0);
  p.source = std::make_unique<planner::RiskMapField>(s.risk_map, s.risk_map.ego_pose, kTickS);
  p.previous = p.planner.solve(planner::MpcPlanner::path_state(*p.path, ego), *p.path,
                               p.previous_source.get(), {}, kColdIterations);
  p.x0 = p.previous.states.at(1);
  return p;
}

void bench_plan(const PlanSetup& p, const Timer& timer, StageTiming& t, bool warm) {
  const std::size_t n = p.planner.config().horizon_steps;
  const planner::Control applied = p.previous.controls.front();
  std::size_t done = 0;
  timer.time(t, [&] {
    planner::MpcSolution solution =
        warm ? p.planner.solve(p.x0, *p.path, p.source.get(),
                               planner::shift_controls(p.previous.controls, kTickS, kTickS, n),
                               kWarmIterations, applied)
             : p.planner.solve(p.x0, *p.path, p.source.get(), {}, kColdIterations);
    done = solution.iterations;
    keep(solution);
  });
  t.workload = std::string("MPC N = ") + std::to_string(n) + " on the risk map, route \"" +
               p.route + "\", " +
               (warm ? "warm start (previous plan shifted), " + std::to_string(kWarmIterations)
                     : "cold start, " + std::to_string(kColdIterations)) +
               " iterations budget (" + std::to_string(done) + " done)";
}

}  // namespace

const std::vector<std::string>& stage_names() { return kStages; }

std::string unknown_stages(const std::vector<std::string>& list) {
  std::string out;
  for (const std::string& name : list) {
    if (std::find(kStages.begin(), kStages.end(), name) == kStages.end()) {
      out += (out.empty() ? "" : ", ") + name;
    }
  }
  return out;
}

StageBenchResult run_stage_bench(const StageBenchOptions& o) {
  if (o.repetitions == 0) throw std::invalid_argument("repetitions: 0, expected at least 1");
  if (const std::string bad = unknown_stages(o.only); !bad.empty()) {
    std::string known;
    for (const std::string& n : kStages) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown stage(s) " + bad + "; the stages are " + known);
  }
  const std::set<std::string> want = o.only.empty()
                                         ? std::set<std::string>(kStages.begin(), kStages.end())
                                         : std::set<std::string>(o.only.begin(), o.only.end());
  const auto any = [&want](std::initializer_list<const char*> names) {
    return std::any_of(names.begin(), names.end(), [&](const char* n) { return want.count(n) > 0; });
  };

  const auto started = Clock::now();
  if (o.progress) o.progress("scene", 0, 1);
  Scene s;
  s.scenario = config::load_string<sim::ScenarioConfig>(default_scenario_yaml(),
                                                        "embedded crossroad_signal.yaml");
  s.world = default_world(s.scenario);
  advance(*s.world);
  const auto objects = s.world->objects();
  const auto me = std::find_if(objects.begin(), objects.end(),
                               [](const msg::GroundTruthObject& g) { return g.agent_id == kEgoId; });
  if (me == objects.end()) {
    throw std::runtime_error(std::string("default scenario: ") + kEgoId +
                             " is not in the ground truth at t = " + fixed(kSceneTimeS, 1) + " s");
  }
  s.ego_carrier = {me->box.x_m, me->box.y_m, 0.0, 0.0, 0.0, me->box.yaw_rad};
  s.ego_speed_mps = std::max(0.0, me->vx_mps * std::cos(me->box.yaw_rad) +
                                      me->vy_mps * std::sin(me->box.yaw_rad));
  const bool lidar = any({"lidar_scan", "detect_pcl", "fusion"});
  const bool maps = any({"risk_map", "risk_map_naive", "plan_warm", "plan_cold"});
  if (lidar) build_lidar(s, want.count("fusion") > 0);
  if (maps || any({"predict_map", "predict_cooperrisk"})) build_predictions(s, maps);
  std::optional<PlanSetup> plan;
  if (any({"plan_warm", "plan_cold"})) plan.emplace(plan_setup(s));
  if (o.progress) o.progress("scene", 1, 1);

  StageBenchResult result;
  result.setup_s = std::chrono::duration<double>(Clock::now() - started).count();
  result.scene = {{"scenario", s.scenario.name},
                  {"time_s", kSceneTimeS},
                  {"ego", kEgoId},
                  {"participants", objects.size()},
                  {"agents", s.world->agents().size()},
                  {"ego_pose", {{"x_m", s.ego_carrier.x_m}, {"y_m", s.ego_carrier.y_m},
                                {"yaw_rad", s.ego_carrier.yaw_rad}}},
                  {"ego_speed_mps", s.ego_speed_mps}};
  if (!s.sample.objects.empty() || maps) result.scene["tracks_in_range"] = s.sample.objects.size();
  const Timer timer(o);
  for (const std::string& name : kStages) {
    if (want.count(name) == 0) continue;
    StageTiming t;
    t.name = name;
    if (name == "lidar_scan") bench_lidar(s, timer, t);
    if (name == "detect_pcl") bench_detect(s, timer, t);
    if (name == "fusion") bench_fusion(s, timer, t);
    if (name == "predict_map") bench_predictor(s, timer, t, "map");
    if (name == "predict_cooperrisk") bench_predictor(s, timer, t, "cooperrisk");
    if (name == "risk_map") bench_risk_map(s, timer, t);
    if (name == "risk_map_naive") bench_risk_map_naive(s, timer, t);
    if (name == "plan_warm") bench_plan(*plan, timer, t, true);
    if (name == "plan_cold") bench_plan(*plan, timer, t, false);
    result.stages.push_back(std::move(t));
  }
  return result;
}

nlohmann::json to_json(const StageBenchResult& r, std::size_t repetitions) {
  nlohmann::json out;
  nlohmann::json stages = nlohmann::json::object();
  const auto value = [](const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  };
  for (const StageTiming& t : r.stages) {
    out[t.name + "_ms"] = value(t.median_ms);
    nlohmann::json row = {{"median_ms", value(t.median_ms)},
                          {"p90_ms", value(t.p90_ms)},
                          {"min_ms", value(t.min_ms)},
                          {"runs", t.runs},
                          {"workload", t.workload}};
    if (!t.unavailable.empty()) row["unavailable"] = t.unavailable;
    stages[t.name] = row;
  }
  out["stages"] = stages;
  out["scene"] = r.scene;
  out["repetitions"] = repetitions;
  out["scene_setup_s"] = r.setup_s;
  return out;
}

}  // namespace cooperrisk::tools
