#pragma once
// The metrics of one run as a row of metrics.json (`cooperrisk demo`, `run`, `eval`,
// `sweep`): {"runs": [row, ...], "config": {...}}. A row's keys: scenario, perception,
// predictor, frames, ap50, min_ade, min_fde, epa, tor, cr, and more (run_metrics.cpp;
// every convention in docs/metrics.md). Values that could not be computed (no plans, no
// scored prediction frame) are null, never 0.
//
// The same row comes from a live run (run_planning's PlanningResult) and from a
// recording of it (recorded_run.hpp): both are scored by these functions on the same
// messages, so `cooperrisk eval run.db` reproduces the live run's numbers.
//
// Threading: pure functions.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cooperrisk/eval/planning_run.hpp"

namespace cooperrisk::eval {

struct RunLabels {
  std::string scenario;
  std::string perception;  ///< v2x, single or gt
  std::string predictor;
  /// Plan variants in topic order: the first published on v2x/plan (its CR is `cr`),
  /// each other's CR is `cr_<name>`.
  std::vector<std::string> variants;
  double wall_s = 0.0;
};

/// The row of `run`. Closed-loop keys (closed_loop_collisions, progress_m,
/// mean_speed_mps, route_progress_mps, max_abs_jerk_mps3) are of `closed_loop` (null when it is nullptr): pass
/// `&run` for a closed-loop run, another run's result when that one drove.
[[nodiscard]] nlohmann::json run_metrics_row(const RunLabels& labels, const PlanningResult& run,
                                             const PlanningResult* closed_loop);

/// The "config" object: the metric definitions' parameters (AP IoU and sort convention,
/// evaluation range, prediction matching) plus `run` (the run config as given).
[[nodiscard]] nlohmann::json metrics_config(const nlohmann::json& run);

/// The Table-1-style summary of metrics.json as fixed-width text or a markdown table.
[[nodiscard]] std::string summary_table(const nlohmann::json& metrics, bool markdown);

/// Keys of a row that depend on the machine (wall times, stage latencies), left out when
/// two runs' metrics are compared.
[[nodiscard]] const std::vector<std::string>& machine_dependent_keys();

}  // namespace cooperrisk::eval
