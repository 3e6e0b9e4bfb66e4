#include "cooperrisk/eval/run_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>

#include "cooperrisk/eval/fused_prediction_scores.hpp"

namespace cooperrisk::eval {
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

std::optional<double> max_of(const std::vector<double>& v) {
  if (v.empty()) return std::nullopt;
  return *std::max_element(v.begin(), v.end());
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

}  // namespace

nlohmann::json run_metrics_row(const RunLabels& labels, const PlanningResult& run,
                               const PlanningResult* closed) {
  const auto fused = run.pipeline.ticks.find("fusion");
  const ViewScore ap =
      fused == run.pipeline.ticks.end() ? ViewScore{} : score_detections(fused->second, {});
  const PredictionMetrics pm = score_fused_predictions(run);
  nlohmann::json latency = nlohmann::json::object();
  for (const auto& [stage, l] : run.stage_latencies) {
    latency[stage] = {
        {"mean_ms", 1e3 * l.mean_s}, {"max_ms", 1e3 * l.max_s}, {"samples", l.samples}};
  }
  nlohmann::json row = {{"scenario", labels.scenario},
                        {"perception", labels.perception},
                        {"predictor", labels.predictor},
                        {"frames", run.truth.size()},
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
                        {"cr", nullptr},
                        {"plans", 0},
                        {"plan_fallbacks", 0},
                        {"plan_solve_ms_mean", nullptr},
                        {"latency_ms", latency},
                        {"wall_s", labels.wall_s}};
  for (std::size_t i = 0; i < labels.variants.size(); ++i) {
    const auto v = run.variants.find(labels.variants[i]);
    const std::string key = i == 0 ? std::string("cr") : "cr_" + labels.variants[i];
    if (v == run.variants.end()) {
      row[key] = nullptr;
      continue;
    }
    row[key] = number_or_null(v->second.cr.rate);
    if (i == 0) {
      row["plans"] = v->second.plans;
      row["plan_fallbacks"] = v->second.fallbacks;
      row["plan_solve_ms_mean"] =
          v->second.plans > 0 ? nlohmann::json(v->second.solve_ms_mean) : nlohmann::json(nullptr);
    }
  }
  row["closed_loop_collisions"] = nullptr;
  row["progress_m"] = nullptr;
  row["mean_speed_mps"] = nullptr;
  row["route_progress_mps"] = nullptr;
  row["max_abs_jerk_mps3"] = nullptr;
  if (closed != nullptr) {
    std::size_t collisions = 0;
    std::vector<double> progress, speed, route_speed, jerk;
    for (const auto& [ego, m] : closed->driven) {
      collisions += m.events.size();
      progress.push_back(m.path_length_m);
      if (m.mean_speed_mps) speed.push_back(*m.mean_speed_mps);
      if (m.route_progress_mps) route_speed.push_back(*m.route_progress_mps);
      if (m.max_abs_jerk_mps3) jerk.push_back(*m.max_abs_jerk_mps3);
    }
    row["closed_loop_collisions"] = collisions;
    row["progress_m"] = number_or_null(mean_of(progress));
    row["mean_speed_mps"] = number_or_null(mean_of(speed));
    row["route_progress_mps"] = number_or_null(mean_of(route_speed));
    row["max_abs_jerk_mps3"] = number_or_null(max_of(jerk));
  }
  return row;
}

nlohmann::json metrics_config(const nlohmann::json& run) {
  const PredictionMetricsConfig pm;
  const ApConfig ap;
  const EvaluationRange range;
  const FutureSpec future;
  return {{"run", run},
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
            {"future_steps", future.future_steps},
            {"future_period_s", future.future_period_s}}}};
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
                                        {"predictor", "predictor", 0, 20},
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

const std::vector<std::string>& machine_dependent_keys() {
  static const std::vector<std::string> keys{"wall_s", "latency_ms", "plan_solve_ms_mean"};
  return keys;
}

}  // namespace cooperrisk::eval
