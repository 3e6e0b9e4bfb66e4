#pragma once
// Training data of the learned predictors: ground-truth prediction samples
// (eval/prediction_data) of scenario suites, turned into the features and targets of
// learned_features.hpp. A suite lists scenario files and seeds; the trainer's train and
// validation suites must not share a (scenario, seed) world, so no sample of a
// validation world is ever trained on (split by seed, never by sample).
//
// No libtorch here: plain float arrays, cached in a safetensors file so repeated
// training runs skip the simulation.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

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

/// One world of a suite.
struct WorldSpec {
  std::string scenario_path;
  std::uint64_t seed = 0;
  std::string label;  ///< "<scenario name>#<seed>"
};

/// The worlds of a suite file (sim::ScenarioSuite); throws std::invalid_argument naming
/// the file on problems.
[[nodiscard]] std::vector<WorldSpec> suite_worlds(const std::string& suite_path);

/// An error naming both when `a` and `b` share a world (same scenario file and seed).
[[nodiscard]] std::string shared_world(const std::vector<WorldSpec>& a,
                                       const std::vector<WorldSpec>& b);

/// Runs every world for `duration_s` (<= 0: the scenario's own duration) and collects its
/// samples. `progress(done_worlds, total)` after each world. Throws std::runtime_error
/// naming the world on simulator errors.
[[nodiscard]] Dataset build_dataset(const std::vector<WorldSpec>& worlds, double duration_s,
                                    const std::function<void(std::size_t, std::size_t)>& progress);

/// Saves / loads a dataset (safetensors, metadata = the world labels). load returns
/// false when `path` does not exist; throws prediction::SafetensorsError when it is bad.
void save_dataset(const Dataset& data, const std::string& path);
[[nodiscard]] bool load_dataset(const std::string& path, Dataset& data);

}  // namespace cooperrisk::train
