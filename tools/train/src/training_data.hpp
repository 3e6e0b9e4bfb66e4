#pragma once
// Training data of the learned predictors: prediction samples of scenario suites and of
// recordings, turned into the features and targets of learned_features.hpp. A suite lists
// scenario files and seeds; the trainer's train and validation suites must not share a
// (scenario, seed) world, so no sample of a validation world is ever trained on (split by
// seed, never by sample). Recordings (CommonRoad files, tracks CSV scenes) can be added
// to the training worlds.
//
// Histories: ground truth (eval/prediction_data, the default), or with detector and
// tracker noise: the fusion server's tracks of the scenario's agents (detector error
// model, the default V2X link), each matched to its ground-truth future
// (eval::fused_samples). Recordings have no agents: their histories are ground truth.
//
// No libtorch here: plain float arrays, cached in a safetensors file so repeated
// training runs skip the simulation.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "cooperrisk/fusion/fusion_node.hpp"
#include "cooperrisk/sim/scenario.hpp"

namespace cooperrisk::train {

/// Every object of every sample, scene by scene.
struct Dataset {
  /// A x (kHistorySteps * kStepFeatures): history features, agent frame.
  std::vector<float> history;
  /// A x kSceneFeatures: the object's pose in the sample's ego frame.
  std::vector<float> scene;
  /// A x (kFutureSteps * 2): ground-truth future positions, agent frame [m].
  std::vector<float> future;
  /// A x 2: box length and width [m] (for TOR).
  std::vector<float> size;
  /// Scene s holds objects [scene_begin[s], scene_begin[s + 1]).
  std::vector<std::int64_t> scene_begin{0};
  /// One label per world ("crossroad_signal#1001").
  std::vector<std::string> worlds;

  [[nodiscard]] std::int64_t objects() const { return scene_begin.back(); }
  [[nodiscard]] std::int64_t scenes() const {
    return static_cast<std::int64_t>(scene_begin.size()) - 1;
  }
};

/// One world: a scenario of a suite with its seed, or a recording replayed.
struct WorldSpec {
  std::string scenario_path;  ///< the scenario file, or the recording
  std::uint64_t seed = 0;
  std::string label;  ///< "<scenario name>#<seed>", "<file>", "<file>:<scene>"
  /// A recording's replay scenario (eval::replay_scenario); empty for a generated world.
  std::optional<sim::ScenarioConfig> replay;
};

/// The worlds of a suite file (sim::ScenarioSuite); throws std::invalid_argument naming
/// the file on problems.
[[nodiscard]] std::vector<WorldSpec> suite_worlds(const std::string& suite_path);

/// The worlds of recordings: each CommonRoad file, and every scene of each tracks CSV
/// file. Throws std::invalid_argument naming the file (and line) when one does not read.
[[nodiscard]] std::vector<WorldSpec> recorded_worlds(const std::vector<std::string>& commonroad,
                                                     const std::vector<std::string>& tracks_csv);

/// An error naming both when `a` and `b` share a world (same scenario file and seed).
[[nodiscard]] std::string shared_world(const std::vector<WorldSpec>& a,
                                       const std::vector<WorldSpec>& b);

/// The label a world's data carry in a Dataset (and its cache): the world's label, plus
/// "@v2x" / "@single" for fused histories of a generated world.
[[nodiscard]] std::string data_label(const WorldSpec& world, fusion::PerceptionMode histories);

/// Runs every world for `duration_s` (<= 0: a scenario's own duration, a recording to its
/// end) and collects its samples, with histories from `histories` (kGroundTruth: ground
/// truth; kV2x / kSingle: the fusion server's tracks in that mode; recordings always
/// ground truth). `progress(done_worlds, total)` after each world. Throws
/// std::runtime_error naming the world on simulator errors.
[[nodiscard]] Dataset build_dataset(const std::vector<WorldSpec>& worlds, double duration_s,
                                    const std::function<void(std::size_t, std::size_t)>& progress,
                                    fusion::PerceptionMode histories =
                                        fusion::PerceptionMode::kGroundTruth);

/// Saves / loads a dataset (safetensors, metadata = the world labels). load returns
/// false when `path` does not exist; throws prediction::SafetensorsError when it is bad.
void save_dataset(const Dataset& data, const std::string& path);
[[nodiscard]] bool load_dataset(const std::string& path, Dataset& data);

}  // namespace cooperrisk::train
