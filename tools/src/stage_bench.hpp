#pragma once
// The pipeline's stages timed one by one on one fixed scene (`cooperrisk bench`): the
// embedded default scenario (deploy/scenarios/crossroad_signal.yaml, compiled in) at
// t = kSceneTimeS, built once, each stage's library call repeated after warm-up runs.
//
// The scene and what each stage gets (the calls the nodes make, with their defaults):
//   lidar_scan          cav1's 64 x 1024 LiDAR over every participant and the map's
//                       occluders (agents/agent_sensor.hpp, sim::LidarSimulator::scan).
//   detect_pcl          the PCL detector (LidarDetector, defaults) on that scan with the
//                       map's static regions, the scan's conversion to a cloud included.
//   fusion              late fusion (fusion::fuse, FusionConfig{}) of the four agents'
//                       PCL detection frames of this instant, for ego cav1.
//   predict_map         the "map" predictor on cav1's view of the ground-truth tracks
//                       (eval::extract_samples: ego frame, 2 s of 2 Hz history, the
//                       paper's 70.4 x 40 m range) with the lane graph.
//   predict_cooperrisk  the learned "cooperrisk" predictor (shipped weights) on the same.
//   risk_map            RiskMapBuilder::build of the map predictions (the risk node's
//                       defaults: 282 x 160 x 7 cells, truncation, its threads).
//   risk_map_naive      the straightforward map of the same tracks (every cell x every
//                       mode, no truncation, one thread: reference_risk_grid); seconds
//                       per run, so without the warm-up run.
//   plan_warm           the MPC on that risk map along cav1's scenario route, warm
//                       started from its plan a tick earlier, 10 iterations.
//   plan_cold           the same without a warm start, 150 iterations.
// A stage whose component is not built or cannot load (e.g. no weights file) is not
// timed: its median is nullopt and `unavailable` says why.
// Threading: run from one thread; the risk map may use its own worker threads.

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace cooperrisk::tools {

/// Time of the default scenario the scene is taken at [s]: cav1 14 m before the junction,
/// every agent within fusion's communication range of it.
inline constexpr double kSceneTimeS = 14.0;

/// The stages in pipeline order ("lidar_scan", ..., "plan_cold"); JSON key = name + "_ms".
[[nodiscard]] const std::vector<std::string>& stage_names();

struct StageBenchOptions {
  /// Timed runs per stage (after the warm-up runs).
  std::size_t repetitions = 10;
  std::size_t warmup = 1;
  /// Stages to run (stage_names()); empty = all.
  std::vector<std::string> only;
  /// Called before each stage's runs and after every run: stage, runs done, runs in all.
  std::function<void(const std::string& stage, std::size_t done, std::size_t total)> progress;
};

struct StageTiming {
  std::string name;
  std::string workload;  ///< what one run does, with the scene's sizes
  std::optional<double> median_ms;
  std::optional<double> p90_ms;
  std::optional<double> min_ms;
  std::size_t runs = 0;
  std::string unavailable;  ///< why median_ms is empty (component not built or not loadable)
};

struct StageBenchResult {
  std::vector<StageTiming> stages;  ///< the selected stages, pipeline order
  nlohmann::json scene;             ///< the scene's sizes (participants, points, tracks, ...)
  double setup_s = 0.0;             ///< building the scene (not timed per stage)
};

/// The names in `list` that are not stages, comma separated ("" when all are).
[[nodiscard]] std::string unknown_stages(const std::vector<std::string>& list);

/// Builds the scene and times the selected stages. Throws std::invalid_argument for an
/// unknown stage or repetitions = 0, std::runtime_error if the scene cannot be built.
[[nodiscard]] StageBenchResult run_stage_bench(const StageBenchOptions& options);

/// {"lidar_scan_ms": median or null, ..., "stages": {name: {median_ms, p90_ms, min_ms,
/// runs, workload[, unavailable]}}, "scene": ..., "repetitions": R}.
[[nodiscard]] nlohmann::json to_json(const StageBenchResult& result, std::size_t repetitions);

}  // namespace cooperrisk::tools
