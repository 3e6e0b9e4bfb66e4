#include "demo_perception.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>

#include "cooperrisk/core/config.hpp"
#include "cooperrisk/eval/perception_pipeline.hpp"
#include "cooperrisk/geometry/transform.hpp"
#include "cooperrisk/prediction/map_predictor.hpp"
#include "cooperrisk/risk/risk_map_builder.hpp"
#include "cooperrisk/risk/risk_node.hpp"
#include "cooperrisk/sim/scenario.hpp"
#include "default_scenario.hpp"
#include "scene_svg.hpp"

namespace cooperrisk::tools {
namespace {

// What the risk service published, counted as it arrives.
struct RiskStage {
  std::unique_ptr<risk::RiskNode> node;
  bus::Subscription<msg::PredictionSet> predictions_sub;
  bus::Subscription<msg::RiskMap> maps_sub;
};
struct RiskTally {
  std::size_t predictions = 0;
  std::size_t maps = 0;
  std::size_t predicted_objects = 0;
  double peak_risk = 0.0;
};

}  // namespace

nlohmann::json run_demo_perception(const std::string& output_dir, double sim_seconds) {
  eval::PipelineSettings s;
  s.scenario = config::load_string<sim::ScenarioConfig>(kDefaultScenarioYaml,
                                                        "embedded crossroad_signal.yaml");
  s.duration_s = sim_seconds;
  s.link.latency_fixed_s = 0.1;
  s.link.position_noise_m = 0.2;
  s.link.heading_noise_deg = 0.2;
  eval::FusionNodeConfig v2x;  // the default topics: the risk service listens to these
  eval::FusionNodeConfig single = eval::fusion_named("single", eval::PerceptionMode::kSingle);
  s.fusions = {v2x, single};
  RiskTally tally;
  s.add_nodes = [&tally](bus::Bus& bus, const sim::WorldSource& world) {
    risk::RiskNodeConfig c;
    c.wait_for = {"fusion"};
    auto stage = std::make_shared<RiskStage>();
    stage->node = std::make_unique<risk::RiskNode>(
        bus, c, std::make_unique<prediction::MapPredictor>(prediction::MapConfig{}),
        world.lane_graph());
    stage->predictions_sub = bus.subscribe<msg::PredictionSet>(
        c.predictions_topic, bus::QoS::reliable(100),
        [&tally](const msg::PredictionSet& p, const bus::SampleInfo&) {
          ++tally.predictions;
          tally.predicted_objects += p.objects.size();
        });
    stage->maps_sub =
        bus.subscribe<msg::RiskMap>(c.risk_map_topic, bus::QoS::reliable(100),
                                    [&tally](const msg::RiskMap& m, const bus::SampleInfo&) {
                                      ++tally.maps;
                                      for (const double v : risk::decode_cells(m))
                                        tally.peak_risk = std::max(tally.peak_risk, v);
                                    });
    return eval::AddedNodes{{c.node_name}, stage};
  };
  const eval::PipelineResult r = eval::run_pipeline(s);

  const eval::EvaluationRange range;
  const eval::ViewScore v2x_score = eval::score_detections(r.ticks.at(v2x.node_name), range);
  const eval::ViewScore single_score = eval::score_detections(r.ticks.at("single"), range);

  // The picture: the last tick's scene with cav1's fused tracks (ego frame -> world).
  const eval::ViewRecord& last = r.ticks.at(v2x.node_name).back();
  std::vector<msg::Box3> tracks;
  std::size_t tracks_now = 0;
  if (const auto view = last.objects.find("cav1"); view != last.objects.end()) {
    const geometry::Transform3 ego = geometry::to_transform(view->second.ego_pose);
    for (const msg::TrackedObject& o : view->second.objects) {
      tracks.push_back(geometry::box_to_parent(o.box, ego));
    }
    tracks_now = tracks.size();
  }
  std::string error;
  const auto world = sim::make_generated_world(s.scenario, &error);
  if (!world) throw std::runtime_error("default scenario: " + error);
  std::filesystem::create_directories(output_dir);
  const auto svg_path = std::filesystem::path(output_dir) / "perception.svg";
  // Roadside units stand still; the CAVs are drawn from the ground truth of the tick.
  std::vector<sim::AgentState> rsus;
  for (const sim::AgentState& a : world->agents()) {
    if (a.kind == sim::AgentKind::kRsu) rsus.push_back(a);
  }
  std::ofstream(svg_path) << scene_svg(*world->lane_graph(), last.truth.objects, rsus, 75.0, 5.0,
                                       s.scenario.name + ", cav1's fused tracks at t = " +
                                           std::to_string(sim_seconds).substr(0, 4) + " s",
                                       tracks);
  const std::size_t ticks = r.ticks.at(v2x.node_name).size();
  const bool ok = ticks > 0 && tally.maps == 2 * ticks && tally.predictions == 2 * ticks &&
                  r.fusion_counters.at(v2x.node_name).wait_timeouts == 0;
  return {{"scenario", s.scenario.name},
          {"ticks", ticks},
          {"ap_v2x", v2x_score.ap.ap.value_or(-1.0)},
          {"ap_single", single_score.ap.ap.value_or(-1.0)},
          {"ground_truth_boxes", v2x_score.ap.ground_truth},
          {"cav1_tracks_now", tracks_now},
          {"predictions", tally.predictions},
          {"risk_maps", tally.maps},
          {"predicted_objects", tally.predicted_objects},
          {"peak_risk", tally.peak_risk},
          {"wall_seconds", r.wall_s},
          {"picture", svg_path.string()},
          {"ok", ok}};
}

}  // namespace cooperrisk::tools
