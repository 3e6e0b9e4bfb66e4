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

/// The Table-1-style summary as fixed-width text (markdown = false) or a markdown table.
[[nodiscard]] std::string summary_table(const nlohmann::json& metrics, bool markdown);

/// One figure per CAV of the v2x run at the snapshot time, written into `output_dir`;
/// throws std::runtime_error when the scenario cannot be built or a PNG not written.
[[nodiscard]] std::vector<DemoFigure> write_demo_figures(const std::string& output_dir,
                                                         const DemoPlanning& planning);

/// report.md: the table, the figures, each metric's convention.
void write_demo_report(const std::string& output_dir, const nlohmann::json& metrics,
                       const std::vector<DemoFigure>& figures);

}  // namespace cooperrisk::tools
