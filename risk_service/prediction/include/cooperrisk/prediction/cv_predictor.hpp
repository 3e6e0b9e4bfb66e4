#pragma once
// "cv": the constant-velocity baseline. One mode per object: the current position moved
// at the current velocity, heading = velocity direction (the box yaw when slower than
// min_speed_for_heading_mps), speed constant, and a Gaussian whose along- and
// cross-track sigmas grow with the horizon (motion_uncertainty.hpp), plus the track's own
// covariance propagated at constant velocity (step_sigma). The sigma models
// per class group were FITTED on the shipped generated scenarios (README.md,
// "Calibration of cv"; tests/risk/prediction_calibration_test.cpp reproduces the fit).
//
// Frames: input and output in the ego frame (constant velocity needs no map).
// Threading: predict() is const in effect (no state); one thread at a time per instance.

#include <optional>
#include <string>
#include <string_view>

#include "cooperrisk/prediction/motion_uncertainty.hpp"
#include "cooperrisk/prediction/predictor.hpp"

namespace cooperrisk::prediction {

struct CvConfig {
  /// Below this speed the heading is the box yaw, not the velocity direction [m/s].
  double min_speed_for_heading_mps = 0.5;
  /// Cars, trucks, buses, motorcycles and unknown objects.
  /// Fitted on the generated scenarios (README.md): {s0, v, a} along, then cross.
  MotionUncertainty vehicle{{0.0, 0.04, 0.45}, {0.0, 0.03, 0.19}};
  MotionUncertainty cyclist{{0.0, 0.06, 0.25}, {0.0, 0.01, 0.10}};
  MotionUncertainty pedestrian{{0.0, 0.14, 0.19}, {0.0, 0.0, 0.0}};

  template <class V>
  void visit_config(V& v) {
    v("min_speed_for_heading_mps", min_speed_for_heading_mps,
      "below this speed the heading is the box yaw [m/s]");
    v("vehicle", vehicle, "sigma growth of cars, trucks, buses, motorcycles, unknown");
    v("cyclist", cyclist, "sigma growth of cyclists");
    v("pedestrian", pedestrian, "sigma growth of pedestrians");
  }
};

/// The first problem as "cv.<key> = <value>, expected <range>", or nullopt.
[[nodiscard]] std::optional<std::string> validate(const CvConfig& config);
/// Checks one sigma model set; `key` prefixes the message ("map.free_motion.vehicle").
[[nodiscard]] std::optional<std::string> validate(const MotionUncertainty& model,
                                                  const std::string& key);

/// The uncertainty of an object class under `config`.
[[nodiscard]] const MotionUncertainty& uncertainty_for(const CvConfig& config,
                                                       msg::ObjectClass object_class);

class CvPredictor final : public Predictor {
 public:
  /// `config` must pass validate().
  explicit CvPredictor(CvConfig config) : config_(config) {}
  [[nodiscard]] std::string_view name() const override { return "cv"; }
  [[nodiscard]] PredictionResult predict(const PredictionInput& input) override;

 private:
  CvConfig config_;
};

/// The cv forecast of one (valid) object, ego frame, weight 1: shared by the map
/// predictor's free-motion mode.
[[nodiscard]] msg::PredictedMode constant_velocity_mode(const msg::TrackedObject& object,
                                                        const CvConfig& config, double weight);

}  // namespace cooperrisk::prediction
