#include "demo_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "cooperrisk/eval/figure3_panel.hpp"
#include "cooperrisk/eval/fused_prediction_scores.hpp"
#include "cooperrisk/eval/png.hpp"
#include "cooperrisk/eval/run_metrics.hpp"
#include "cooperrisk/geometry/transform.hpp"
#include "cooperrisk/sim/scenario.hpp"

namespace cooperrisk::tools {
namespace {

// World -> the frame of `pose`.
msg::Box3 to_ego(const msg::Box3& world, const msg::Pose3& pose) {
  return geometry::box_to_child(world, geometry::to_transform(pose));
}

eval::PixelPoint point_to_ego(double x, double y, const msg::Pose3& pose) {
  msg::Box3 b;
  b.x_m = x;
  b.y_m = y;
  const msg::Box3 e = to_ego(b, pose);
  return {e.x_m, e.y_m};
}

template <class T>
const T* at_stamp(const std::vector<T>& items, std::int64_t stamp_ns) {
  const auto it =
      std::find_if(items.begin(), items.end(), [&](const T& x) { return x.stamp_ns == stamp_ns; });
  return it == items.end() ? nullptr : &*it;
}

eval::Figure3Scene figure_scene(const eval::PlanningResult& run, const std::string& ego,
                                const msg::RiskMap& map, const map::LaneGraph* lanes,
                                const std::string& scenario, const std::string& predictor) {
  eval::Figure3Scene f;
  eval::RiskFigureScene& r = f.risk;
  r.scenario = scenario;
  r.ego_id = ego;
  r.time_s = static_cast<double>(map.stamp_ns) * 1e-9;
  r.predictor = predictor;
  r.map = map;
  r.ego_pose = map.ego_pose;
  r.lanes = lanes;
  r.object_source = eval::ObjectSource::kFused;
  // The step nearest 1.5 s ahead.
  for (std::size_t k = 0; k < map.step_times_s.size(); ++k) {
    if (std::abs(map.step_times_s[k] - 1.5) < std::abs(map.step_times_s[f.step] - 1.5)) f.step = k;
  }
  for (const eval::ViewRecord& v : run.pipeline.ticks.at("fusion")) {
    const auto view = v.objects.find(ego);
    if (view == v.objects.end() || view->second.stamp_ns != map.stamp_ns) continue;
    r.objects = view->second.objects;
    for (const msg::GroundTruthObject& o : v.truth.objects) {
      if (o.agent_id == ego) r.ego = eval::EgoBox{o.box.length_m, o.box.width_m};
    }
    f.ground_truth = eval::ground_truth_in_view(v.truth, ego, map.ego_pose, {});
  }
  if (const auto sets = run.predictions_by_ego.find(ego); sets != run.predictions_by_ego.end()) {
    if (const auto* p = at_stamp(sets->second, map.stamp_ns)) r.predictions = *p;
  }
  // Every agent's detections of the tick: the ego's own frame, the others' shared ones.
  std::vector<msg::DetectionFrame> frames;
  if (const auto own = run.pipeline.own_frames.find(map.stamp_ns);
      own != run.pipeline.own_frames.end()) {
    for (const auto& d : own->second)
      if (d.agent_id == ego) frames.push_back(d);
  }
  if (const auto shared = run.pipeline.shared_frames.find(map.stamp_ns);
      shared != run.pipeline.shared_frames.end()) {
    for (const auto& d : shared->second)
      if (d.agent_id != ego) frames.push_back(d);
  }
  std::sort(frames.begin(), frames.end(),
            [](const auto& a, const auto& b) { return a.agent_id < b.agent_id; });
  for (const msg::DetectionFrame& d : frames) {
    eval::AgentBoxes boxes{d.agent_id, {}};
    const geometry::Transform3 sensor = geometry::to_transform(d.sensor_pose);
    for (const msg::Detection& det : d.detections) {
      boxes.boxes.push_back(to_ego(geometry::box_to_parent(det.box, sensor), map.ego_pose));
    }
    f.detections.push_back(std::move(boxes));
  }
  for (const std::string variant : {"risk_aware", "risk_blind"}) {
    eval::PlannedPath path{variant == "risk_aware" ? "risk-aware" : "risk-blind", {}};
    const auto found = run.variants.find(variant);
    if (found == run.variants.end()) continue;
    const auto& by_ego = found->second.plans_by_ego;
    if (const auto plans = by_ego.find(ego); plans != by_ego.end()) {
      if (const msg::Plan* p = at_stamp(plans->second, map.stamp_ns)) {
        for (const msg::PlanState& st : p->states)
          path.points_m.push_back(point_to_ego(st.x_m, st.y_m, map.ego_pose));
      }
    }
    f.plans.push_back(std::move(path));
  }
  return f;
}

}  // namespace

nlohmann::json demo_metrics(const DemoPlanning& d) {
  const eval::PlanningSettings& s = d.settings;
  nlohmann::json j;
  for (const std::string mode : {"v2x", "single"}) {
    const auto run = d.open.find(mode);
    if (run == d.open.end()) continue;
    eval::RunLabels labels{s.pipeline.scenario.name, mode, s.predictor, {}, d.wall_s.at(mode)};
    for (const eval::PlannerVariant& v : s.variants) labels.variants.push_back(v.name);
    j["runs"].push_back(
        eval::run_metrics_row(labels, run->second, mode == "v2x" ? &d.closed : nullptr));
  }
  j["config"] = eval::metrics_config({{"scenario", s.pipeline.scenario.name},
                                      {"duration_s", s.pipeline.duration_s},
                                      {"predictor", s.predictor},
                                      {"link",
                                       {{"latency_fixed_s", s.pipeline.link.latency_fixed_s},
                                        {"position_noise_m", s.pipeline.link.position_noise_m},
                                        {"heading_noise_deg", s.pipeline.link.heading_noise_deg}}},
                                      {"planner",
                                       {{"variants", {"risk_aware", "risk_blind (risk_weight 0)"}},
                                        {"risk_weight", s.planner.mpc.risk_weight}}},
                                      {"snapshot_time_s", s.snapshot_time_s}});
  // The keys demo readers used before the run config moved under "run".
  for (const char* key : {"scenario", "duration_s", "predictor", "snapshot_time_s"})
    j["config"][key] = j["config"]["run"][key];
  return j;
}

std::vector<DemoFigure> write_figure3_panels(const std::string& output_dir,
                                             const eval::PlanningSettings& settings,
                                             const eval::PlanningResult& run) {
  std::string error;
  const auto world = sim::make_generated_world(settings.pipeline.scenario, &error);
  if (!world) throw std::runtime_error(settings.pipeline.scenario.name + ": " + error);
  eval::FigureStyle style;
  style.pixels_per_cell = 2;
  std::vector<DemoFigure> figures;
  for (const auto& [ego, map] : run.snapshot_maps) {
    const eval::Figure3Scene scene = figure_scene(
        run, ego, map, world->lane_graph(), settings.pipeline.scenario.name, settings.predictor);
    const std::string file = "figure3_" + ego + ".png";
    if (const auto e = eval::write_png(std::filesystem::path(output_dir) / file,
                                       eval::render_figure3(scene, style)))
      throw std::runtime_error(*e);
    figures.push_back({file, ego});
  }
  return figures;
}

std::string metric_conventions_markdown() {
  return "## Metrics and their conventions\n\n"
         "* **frames**: ticks of the run (per CAV one fused view, one prediction and one "
         "risk map per tick).\n"
         "* **AP@0.5** (`ap50`): average precision of the fused detections of both CAVs' "
         "views at BEV IoU >= 0.5 against the ground truth in each ego's evaluation range "
         "(x within +-70.4 m, y within +-40 m, the ego excluded), class-agnostic, greedy "
         "matching by score per frame, detections of all frames sorted by score **globally** "
         "(`ap_sort: global`; OpenCOOD's per-frame order under-reports), VOC all-point "
         "interpolation.\n"
         "* **minADE / minFDE** [m]: the risk service's predictions of the fused tracks "
         "against the ground-truth futures (0.5 ... 3.0 s at 2 Hz) of the objects in range; "
         "predicted and true agents matched one-to-one on current positions (Hungarian, "
         "gate 2 m); the best of the top K = 6 modes by weight (ADE and FDE each on its own "
         "best mode), averaged over matched agents. Ticks whose 3 s horizon runs past the end "
         "of the run are not scored. `min_ade_k1` / `min_fde_k1`: the top mode alone.\n"
         "* **EPA**: (hits - 0.5 x unmatched predictions) / ground-truth agents with a full "
         "future, summed over frames first; a hit is a matched agent with minFDE <= 2 m.\n"
         "* **TOR**: trajectory overlap rate, the mean over all pairs of predicted agents of "
         "the probability (mode weights) that their predicted footprints intersect at some "
         "future step.\n"
         "* **CR**: open-loop collision rate of the risk-aware MPC's plans: the fraction of "
         "plans whose planned footprint intersects a ground-truth object at the same future "
         "time; `cr_risk_blind` the same MPC with risk weight 0 over the same states and "
         "maps.\n"
         "* **collisions**, `progress_m`, `mean_speed_mps`, `route_progress_mps`: closed loop "
         "(V2X row only), the CAVs driving the risk-aware plans: collision events with "
         "ground-truth objects, metres driven, mean speed, and progress along the route each "
         "CAV starts on per second (mean over the CAVs).\n"
         "* `latency_ms`: per stage as the nodes report it on v2x/status (mean and max wall "
         "time per tick on this machine).\n";
}

void write_demo_report(const std::string& output_dir, const nlohmann::json& metrics,
                       const std::vector<DemoFigure>& figures) {
  const nlohmann::json& c = metrics.at("config");
  std::ofstream o(std::filesystem::path(output_dir) / "report.md");
  o << "# cooperrisk demo: " << c.value("scenario", std::string()) << "\n\n"
    << "The whole pipeline in one process on the in-process bus, in lock-step: the world, "
       "4 V2X agents (2 CAVs, 2 roadside units), the fusion server, the risk service "
       "(predictor `"
    << c.value("predictor", std::string())
    << "`) and per CAV a risk-aware MPC and its risk-blind baseline; " << c.value("duration_s", 0.0)
    << " s of simulated time at 10 Hz, once with V2X fusion and once with the ego "
       "alone (`single`). Rows: one per perception mode; all numbers are in "
       "`metrics.json`.\n\n"
    << eval::summary_table(metrics, true) << "\n"
    << "## Figures\n\n"
       "Each figure shows one CAV at t = "
    << c.value("snapshot_time_s", 0.0)
    << " s of the V2X run, in its ego frame (x forward to the right, y left up): (a) the "
       "ground truth (grey) and every agent's shared detections in the agent's colour; (b) "
       "the risk map 1.5 s ahead with the fused objects and the predicted modes; (c) the "
       "risk-aware (cyan) and risk-blind (magenta) plans of that tick over the same map.\n\n";
  for (const DemoFigure& f : figures) {
    o << "![" << f.ego_id << ": detections, risk map, plans](" << f.file << ")\n\n";
  }
  o << metric_conventions_markdown();
}

}  // namespace cooperrisk::tools
