#pragma once
// v2x/predictions: multi-modal Gaussian-mixture futures of every tracked object.

#include <cstdint>
#include <string>
#include <vector>

#include "cooperrisk/msg/geometry.hpp"

namespace cooperrisk::msg {

/// One future step of one mode: a 2D Gaussian over position plus heading and speed.
struct PredictedStep {
  double t_s = 0.0;          ///< time after the prediction stamp
  double x_m = 0.0;          ///< mean, ego frame
  double y_m = 0.0;
  double sigma_x_m = 0.0;
  double sigma_y_m = 0.0;
  double rho = 0.0;          ///< correlation in (-1, 1)
  double heading_rad = 0.0;
  double speed_mps = 0.0;
  bool operator==(const PredictedStep&) const = default;
};

/// One mode (hypothesis) of an object's future.
struct PredictedMode {
  double weight = 0.0;       ///< sums to 1 per object (or per scene with joint modes)
  std::vector<PredictedStep> steps;
  bool operator==(const PredictedMode&) const = default;
};

struct ObjectPrediction {
  std::uint32_t track_id = 0;
  ObjectClass object_class = ObjectClass::kUnknown;
  std::vector<PredictedMode> modes;
  bool operator==(const ObjectPrediction&) const = default;
};

/// Predictions for one ego view. Keyed by `ego_id`.
struct PredictionSet {
  std::string ego_id;
  std::int64_t stamp_ns = 0;
  std::int64_t capture_stamp_ns = 0;
  Pose3 ego_pose;            ///< world pose of the ego frame (of the view predicted)
  bool joint_modes = false;  ///< when set, mode j of every object is scene hypothesis j
  std::string predictor;     ///< registry name of the predictor that made it
  std::vector<ObjectPrediction> objects;
  bool operator==(const PredictionSet&) const = default;
};

}  // namespace cooperrisk::msg
