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
#include "cooperrisk/geometry/transform.hpp"
#include "cooperrisk/sim/scenario.hpp"

namespace cooperrisk::tools {
namespace {

nlohmann::json number_or_null(const std::optional<double>& v) {
  return v && std::isfinite(*v) ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

std::optional<double> mean_of(const std::vector<double>& v) {
  if (v.empty()) return std::nullopt;
  double sum = 0.0;
  for (const double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

nlohmann::json run_row(const std::string& perception, const eval::PlanningResult& open,
                       const eval::PlanningResult* closed, const eval::PlanningSettings& s,
                       double wall_s) {
  const eval::ViewScore ap = eval::score_detections(open.pipeline.ticks.at("fusion"), {});
  const eval::PredictionMetrics pm = eval::score_fused_predictions(open);
  const eval::VariantResult& aware = open.variants.at("risk_aware");
  const eval::VariantResult& blind = open.variants.at("risk_blind");
  nlohmann::json latency = nlohmann::json::object();
  for (const auto& [stage, l] : open.stage_latencies) {
    latency[stage] = {
        {"mean_ms", 1e3 * l.mean_s}, {"max_ms", 1e3 * l.max_s}, {"samples", l.samples}};
  }
  nlohmann::json row = {{"scenario", s.pipeline.scenario.name},
                        {"perception", perception},
                        {"predictor", s.predictor},
                        {"frames", open.truth.size()},
                        {"ap50", number_or_null(ap.ap.ap)},
                        {"ap_sort", "global"},
                        {"ap_views", ap.views},
                        {"ap_ground_truth_boxes", ap.ap.ground_truth},
                        {"prediction_frames", pm.frames},
                        {"predicted_agents", pm.predicted_agents},
                        {"ground_truth_agents", pm.ground_truth_agents},
                        {"matched_agents", pm.matched_agents},
                        {"min_ade", number_or_null(pm.min_ade_m)},
                        {"min_fde", number_or_null(pm.min_fde_m)},
                        {"min_ade_k1", number_or_null(pm.min_ade_k1_m)},
                        {"min_fde_k1", number_or_null(pm.min_fde_k1_m)},
                        {"miss_rate", number_or_null(pm.miss_rate)},
                        {"epa", number_or_null(pm.epa)},
                        {"tor", number_or_null(pm.tor)},
                        {"cr", number_or_null(aware.cr.rate)},
                        {"cr_risk_blind", number_or_null(blind.cr.rate)},
                        {"plans", aware.plans},
                        {"plan_fallbacks", aware.fallbacks},
                        {"plan_solve_ms_mean", aware.solve_ms_mean},
                        {"latency_ms", latency},
                        {"wall_s", wall_s}};
  row["closed_loop_collisions"] = nullptr;
  row["progress_m"] = nullptr;
  row["mean_speed_mps"] = nullptr;
  if (closed != nullptr) {
    std::size_t collisions = 0;
    std::vector<double> progress, speed;
    for (const auto& [ego, m] : closed->driven) {
      collisions += m.events.size();
      progress.push_back(m.path_length_m);
      if (m.mean_speed_mps) speed.push_back(*m.mean_speed_mps);
    }
    row["closed_loop_collisions"] = collisions;
    row["progress_m"] = number_or_null(mean_of(progress));
    row["mean_speed_mps"] = number_or_null(mean_of(speed));
  }
  return row;
}

std::string cell(const nlohmann::json& v, int precision) {
  if (v.is_null()) return "-";
  if (v.is_number_float()) {
    char b[32];
    std::snprintf(b, sizeof b, "%.*f", precision, v.get<double>());
    return b;
  }
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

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
    const auto& by_ego = run.variants.at(variant).plans_by_ego;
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
  nlohmann::json j;
  for (const std::string mode : {"v2x", "single"}) {
    const auto run = d.open.find(mode);
    if (run == d.open.end()) continue;
    j["runs"].push_back(run_row(mode, run->second, mode == "v2x" ? &d.closed : nullptr, d.settings,
                                d.wall_s.at(mode)));
  }
  const eval::PredictionMetricsConfig pm;
  const eval::ApConfig ap;
  const eval::EvaluationRange range;
  const eval::PlanningSettings& s = d.settings;
  j["config"] = {{"scenario", s.pipeline.scenario.name},
                 {"duration_s", s.pipeline.duration_s},
                 {"predictor", s.predictor},
                 {"link",
                  {{"latency_fixed_s", s.pipeline.link.latency_fixed_s},
                   {"position_noise_m", s.pipeline.link.position_noise_m},
                   {"heading_noise_deg", s.pipeline.link.heading_noise_deg}}},
                 {"ap", {{"iou_threshold", ap.iou_threshold}, {"score_order", "global"}}},
                 {"evaluation_range_m",
                  {{"min_x", range.min_x_m},
                   {"max_x", range.max_x_m},
                   {"min_y", range.min_y_m},
                   {"max_y", range.max_y_m}}},
                 {"prediction",
                  {{"k_modes", pm.k_modes},
                   {"match_distance_m", pm.match_distance_m},
                   {"miss_threshold_m", pm.miss_threshold_m},
                   {"epa_false_positive_weight", pm.epa_false_positive_weight},
                   {"future_steps", eval::FutureSpec{}.future_steps},
                   {"future_period_s", eval::FutureSpec{}.future_period_s}}},
                 {"planner",
                  {{"variants", {"risk_aware", "risk_blind (risk_weight 0)"}},
                   {"risk_weight", s.planner.mpc.risk_weight}}},
                 {"snapshot_time_s", s.snapshot_time_s}};
  return j;
}

std::string summary_table(const nlohmann::json& metrics, bool markdown) {
  struct Column {
    const char* title;
    const char* key;
    int precision;
    int width;
  };
  static constexpr Column kColumns[] = {{"scenario", "scenario", 0, 18},
                                        {"perception", "perception", 0, 11},
                                        {"predictor", "predictor", 0, 10},
                                        {"frames", "frames", 0, 7},
                                        {"AP@0.5", "ap50", 3, 8},
                                        {"minADE", "min_ade", 2, 8},
                                        {"minFDE", "min_fde", 2, 8},
                                        {"EPA", "epa", 3, 7},
                                        {"TOR", "tor", 3, 7},
                                        {"CR", "cr", 3, 7},
                                        {"CR blind", "cr_risk_blind", 3, 9},
                                        {"collisions", "closed_loop_collisions", 0, 11}};
  std::ostringstream o;
  const auto line = [&](const auto& text_of) {
    if (markdown) o << "|";
    for (const Column& c : kColumns) {
      const std::string t = text_of(c);
      if (markdown) {
        o << " " << t << " |";
      } else {
        o << t << std::string(std::max<int>(1, c.width - static_cast<int>(t.size())), ' ');
      }
    }
    o << "\n";
  };
  line([](const Column& c) { return std::string(c.title); });
  if (markdown) line([](const Column& c) { return std::string(c.precision > 0 ? "---:" : "---"); });
  for (const nlohmann::json& row : metrics.value("runs", nlohmann::json::array())) {
    line([&](const Column& c) { return cell(row.value(c.key, nlohmann::json()), c.precision); });
  }
  return o.str();
}

std::vector<DemoFigure> write_demo_figures(const std::string& output_dir, const DemoPlanning& d) {
  std::string error;
  const auto world = sim::make_generated_world(d.settings.pipeline.scenario, &error);
  if (!world) throw std::runtime_error("default scenario: " + error);
  const eval::PlanningResult& run = d.open.at("v2x");
  eval::FigureStyle style;
  style.pixels_per_cell = 2;
  std::vector<DemoFigure> figures;
  for (const auto& [ego, map] : run.snapshot_maps) {
    const eval::Figure3Scene scene =
        figure_scene(run, ego, map, world->lane_graph(), d.settings.pipeline.scenario.name,
                     d.settings.predictor);
    const std::string file = "figure3_" + ego + ".png";
    if (const auto e = eval::write_png(std::filesystem::path(output_dir) / file,
                                       eval::render_figure3(scene, style)))
      throw std::runtime_error(*e);
    figures.push_back({file, ego});
  }
  return figures;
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
    << summary_table(metrics, true) << "\n"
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
  o << "## Metrics and their conventions\n\n"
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
       "* **collisions**, `progress_m`, `mean_speed_mps`: closed loop (V2X row only), the "
       "CAVs driving the risk-aware plans: collision events with ground-truth objects, "
       "metres driven and mean speed (mean over the CAVs).\n"
       "* `latency_ms`: per stage as the nodes report it on v2x/status (mean and max wall "
       "time per tick on this machine).\n";
}

}  // namespace cooperrisk::tools
