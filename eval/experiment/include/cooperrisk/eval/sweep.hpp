#pragma once
// The paper's two studies as a grid of runs (`cooperrisk sweep CONFIG`):
//
//  * Table 1: every perception mode x every predictor, with the planners (CR).
//  * Figure 4: EPA versus one V2X impairment at a time — position noise, heading noise,
//    delay (the link's fixed latency) — for every predictor. The impairment varied takes
//    each level; the other two are 0 (a clean link otherwise), so each curve starts from
//    the same noise-free run. Prediction only by default (planning_figure4: false).
//
//   base: default.yaml          # a run config, relative to this file; "" = the defaults
//   table1:
//     perception: [v2x, single, gt]
//     predictors: [cv, lstm, map, cooperrisk_marginal, cooperrisk]
//   figure4:
//     predictors: [cv, map, cooperrisk]
//     position_noise_m: [0.0, 0.2, 0.4, 0.6, 0.8, 1.0]
//     heading_noise_deg: [0.0, 0.2, 0.4, 0.6, 0.8, 1.0]
//     delay_s: [0.0, 0.1, 0.2, 0.3, 0.4, 0.5]
//
// A study with an empty list is skipped. Run ids are stable and readable
// ("table1_v2x_map", "figure4_position_noise_m_0.4_cooperrisk"); identical Figure-4 runs
// (the level-0 point of each axis) are run once and shared by the curves.
//
// Threading: pure functions.

#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cooperrisk/eval/run_config.hpp"

namespace cooperrisk::eval {

struct Table1Config {
  std::vector<PerceptionMode> perception{PerceptionMode::kV2x, PerceptionMode::kSingle,
                                         PerceptionMode::kGroundTruth};
  std::vector<std::string> predictors{"cv", "lstm", "map", "cooperrisk_marginal", "cooperrisk"};

  template <class V>
  void visit_config(V& v) {
    v("perception", perception, "perception modes (rows): v2x, single, gt");
    v("predictors", predictors, "predictors (rows within a mode)");
  }
};

struct Figure4Config {
  std::vector<std::string> predictors{"cv", "lstm", "map", "cooperrisk_marginal", "cooperrisk"};
  std::vector<double> position_noise_m{0.0, 0.2, 0.4, 0.6, 0.8, 1.0};
  std::vector<double> heading_noise_deg{0.0, 0.2, 0.4, 0.6, 0.8, 1.0};
  std::vector<double> delay_s{0.0, 0.1, 0.2, 0.3, 0.4, 0.5};
  /// Run the planners in the Figure-4 runs too (CR per noise level; slower).
  bool planning = false;

  template <class V>
  void visit_config(V& v) {
    v("predictors", predictors, "one curve per predictor");
    v("position_noise_m", position_noise_m, "levels of the shared pose's x/y noise std dev [m]");
    v("heading_noise_deg", heading_noise_deg, "levels of the shared yaw noise std dev [deg]");
    v("delay_s", delay_s, "levels of the link's fixed latency [s]");
    v("planning", planning, "also run the planners (CR per level)");
  }
};

struct SweepConfig {
  /// Run config every run starts from; relative to the sweep file; "" = the defaults.
  std::string base;
  Table1Config table1;
  Figure4Config figure4;
  /// Runs at the same time (0 = one per core).
  std::size_t jobs = 0;

  template <class V>
  void visit_config(V& v) {
    v("base", base, "run config every run starts from (relative to this file)");
    v("table1", table1, "Table 1: perception x predictor, with planners");
    v("figure4", figure4, "Figure 4: EPA vs position noise, heading noise, delay");
    v("jobs", jobs, "runs at the same time; 0 = one per core");
  }
};

/// One run of a sweep.
struct SweepRun {
  std::string id;     ///< unique, file-name safe
  std::string study;  ///< "table1" or "figure4"
  RunConfig config;
  /// Figure 4: every (axis, level) this run is a point of (the level-0 run serves all).
  struct Point {
    std::string axis;  ///< position_noise_m, heading_noise_deg or delay_s
    double level = 0.0;
  };
  std::vector<Point> points;
};

/// Loads a sweep file and its base run config (paths resolved against the file's
/// directory). Throws config::ConfigError or std::invalid_argument naming the file.
[[nodiscard]] SweepConfig load_sweep_config(const std::filesystem::path& file, RunConfig& base);

/// Every run of the sweep in a fixed order (Table 1 first). Throws std::invalid_argument
/// for an unknown predictor, a negative level, or a study that names no predictor.
[[nodiscard]] std::vector<SweepRun> expand_sweep(const SweepConfig& sweep, const RunConfig& base);

/// The result of one run: its row of metrics.json, or the error it failed with.
struct SweepOutcome {
  const SweepRun* run = nullptr;
  nlohmann::json row;  ///< null when failed
  std::string error;
};

/// table1.csv: perception, predictor, ap50, min_ade, min_fde, epa, tor, cr,
/// cr_risk_blind, frames, status (ok or the error); one line per Table-1 run.
[[nodiscard]] std::string table1_csv(const std::vector<SweepOutcome>& outcomes);
/// table1.md: the paper's columns (AP@0.5 in %, like the paper) as a markdown table.
[[nodiscard]] std::string table1_markdown(const std::vector<SweepOutcome>& outcomes);
/// figure4.csv: axis, level, predictor, epa, min_ade, min_fde, ap50, tor, status; one line
/// per (axis, level, predictor), ordered by axis, predictor, level.
[[nodiscard]] std::string figure4_csv(const std::vector<SweepOutcome>& outcomes);

}  // namespace cooperrisk::eval
