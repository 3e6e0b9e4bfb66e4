#pragma once
// The predictor interface of the risk service: from the tracked objects of one ego view
// (FusedObjects: ego frame, 2 s of 2 Hz history) and the lane graph, a Gaussian-mixture
// forecast per object (paper Section III-B): M modes, each with a weight and K future
// steps (0.5 ... 3.0 s) of mean (x, y), sigma_x, sigma_y, rho, heading and speed.
//
// Output: msg::PredictionSet in the SAME ego frame as the input objects (stamp_ns =
// input stamp; step t_s = seconds after it). Weights sum to 1 per object; with
// joint_modes = true every object has the same number of modes and mode j of every
// object belongs to scene hypothesis j, whose weight is the same on every object.
//
// Predictors are created by name through the registry (registry.hpp); adding one is one
// new source file that registers itself. Predictors are pure: no bus, no YAML, no
// logging. Threading: a Predictor instance is used from one thread at a time.

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "cooperrisk/map/lane_graph.hpp"
#include "cooperrisk/msg/fused_objects.hpp"
#include "cooperrisk/msg/prediction_set.hpp"

namespace cooperrisk::prediction {

/// Future steps of every forecast (REFERENCE.md section 1: 3 s at 2 Hz).
inline constexpr int kFutureSteps = 6;
inline constexpr double kStepPeriodS = 0.5;

struct PredictionInput {
  std::string ego_id;
  /// Time the objects' current states refer to [ns].
  std::int64_t stamp_ns = 0;
  /// World pose of the ego frame the objects are given in (level: roll = pitch = 0).
  msg::Pose3 ego_pose;
  /// Ego frame; each object's history is oldest first and ends at (or near) stamp_ns.
  std::span<const msg::TrackedObject> objects;
  /// The road network in the WORLD frame, or nullptr when there is none (free motion).
  const map::LaneGraph* lanes = nullptr;
};

/// A forecast, or why there is none (`error` names the object and field, e.g.
/// "object 12: history[3].x_m = nan, expected a finite number"). Objects with bad input
/// are left out of `set` and reported; the others are still predicted.
struct PredictionResult {
  msg::PredictionSet set;
  std::string error;
};

class Predictor {
 public:
  virtual ~Predictor() = default;
  /// The registry name ("cv", "map", ...); goes to PredictionSet::predictor.
  [[nodiscard]] virtual std::string_view name() const = 0;
  [[nodiscard]] virtual PredictionResult predict(const PredictionInput& input) = 0;
};

}  // namespace cooperrisk::prediction
