#pragma once
// The outputs of `cooperrisk demo` over its runs (demo_planning.hpp): metrics.json (one
// row per perception mode with the keys: scenario, perception, predictor, frames,
// ap50, min_ade, min_fde, epa, tor, cr, and more), the Table-1-style summary (stdout and
// report.md), one Figure-3-style PNG per CAV (eval/figure3_panel.hpp) and report.md.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "demo_planning.hpp"

namespace cooperrisk::tools {

struct DemoFigure {
  std::string file;  ///< name inside the output directory
  std::string ego_id;
};

/// metrics.json: {"runs": [...], "config": {...}} of the open-loop runs (closed-loop
/// driving on the v2x row only; the other rows' closed-loop keys are null).
[[nodiscard]] nlohmann::json demo_metrics(const DemoPlanning& planning);

/// One figure per CAV of `run` at its snapshot time (PlanningResult::snapshot_maps),
/// written into `output_dir` as figure3_<cav>.png; the plans drawn are those of the
/// risk_aware and risk_blind variants the run has. Throws std::runtime_error when the
/// scenario cannot be built or a PNG not written.
[[nodiscard]] std::vector<DemoFigure> write_figure3_panels(const std::string& output_dir,
                                                           const eval::PlanningSettings& settings,
                                                           const eval::PlanningResult& run);

/// The "Metrics and their conventions" section of a report (markdown).
[[nodiscard]] std::string metric_conventions_markdown();

/// report.md: the table, the figures, each metric's convention.
void write_demo_report(const std::string& output_dir, const nlohmann::json& metrics,
                       const std::vector<DemoFigure>& figures);

}  // namespace cooperrisk::tools
