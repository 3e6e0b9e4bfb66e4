#pragma once
// "map": a multi-modal, map-based predictor in the spirit of Autoware's map-based
// prediction (an own implementation). Per object, in the WORLD frame of the lane graph
// (inputs are transformed once, outputs back into the ego frame):
//
//  * Vehicles and cyclists. Candidate lanes: centre line within lane_match.max_distance_m
//    and lane heading within lane_match.max_heading_deg of the object's heading. Paths:
//    every successor branch (straight, left, right) reachable within the 3 s horizon.
//    Speed profiles per path: keep (constant speed), cruise (towards the class's target
//    speed, capped by the curve speed sqrt(lateral_accel * R) ahead, braking for curves
//    in time), stop (at the next stop line on the path when one is reachable at no more
//    than max_decel, else a comfortable stop). Positions follow the path's centre line
//    with the current lateral offset decaying (cyclists keep theirs: they keep right).
//  * Pedestrians. Walking along every crosswalk they stand on or next to, in both
//    directions (at their speed, or walking_speed when standing), plus a stay mode.
//  * Everyone. A free-motion (cv) mode; it is the only mode of an object that matches no
//    lane or crosswalk (or when there is no map). An object slower than
//    stationary_speed_mps is predicted standing (one mode; pedestrians at a crosswalk
//    may also get walk modes: pedestrian.start_from_standstill).
//
// Weights. Each candidate gets the logit  log(prior) - E / temperature  with
//   E = 1/2 [ (lat / sigma_lateral)^2 + (dheading / sigma_heading)^2
//           + (dyaw_rate / sigma_yaw_rate)^2 + (daccel / sigma_accel)^2 ]
// where lat = RMS lateral offset of the last 1 s of history (and now) from the path's
// first lane, dheading = object heading - lane heading, dyaw_rate = the heading change
// over the last 1 s of history minus the lane's over the same distance, daccel = the
// speed change over the last 1 s minus the profile's initial acceleration. The prior is
// maneuver prior x profile prior. Softmax over the candidates gives (1 - free weight),
// the free-motion mode gets free_motion_weight. Duplicates (every step within
// merge_distance_m of a heavier mode) are merged into it; the max_modes heaviest are
// kept and renormalised.
//
// Uncertainty per mode: along-path and cross-path sigma models (motion_uncertainty.hpp)
// rotated into (sigma_x, sigma_y, rho); the free-motion mode uses the cv models.
// Scene consistency (scene_consistency.hpp) optionally turns the marginals into joint
// modes. Threading: one thread at a time per instance; no state between calls.

#include <optional>
#include <string>
#include <string_view>

#include "cooperrisk/prediction/cv_predictor.hpp"
#include "cooperrisk/prediction/motion_uncertainty.hpp"
#include "cooperrisk/prediction/predictor.hpp"
#include "cooperrisk/prediction/scene_consistency.hpp"

namespace cooperrisk::prediction {

struct LaneMatchConfig {
  /// Largest distance from a lane's centre line that counts as on the lane [m].
  double max_distance_m = 2.0;
  /// Largest |object heading - lane heading| that counts as following the lane [deg].
  double max_heading_deg = 40.0;

  template <class V>
  void visit_config(V& v) {
    v("max_distance_m", max_distance_m, "largest distance to a lane centre line [m]");
    v("max_heading_deg", max_heading_deg, "largest heading difference to the lane [deg]");
  }
};

struct SpeedProfileConfig {
  /// Cruise target of cars, trucks, buses [m/s] (REFERENCE.md section 7: v0 = 13.9).
  double vehicle_target_speed_mps = 13.9;
  double cyclist_target_speed_mps = 6.0;
  double accel_mps2 = 1.2;
  /// Deceleration of a comfortable stop and of braking for curves [m/s^2].
  double comfortable_decel_mps2 = 2.0;
  /// Hardest stop at a stop line still predicted [m/s^2].
  double max_decel_mps2 = 4.0;
  /// Curve speed sqrt(lateral_accel * R) [m/s^2].
  double lateral_accel_mps2 = 2.5;

  template <class V>
  void visit_config(V& v) {
    v("vehicle_target_speed_mps", vehicle_target_speed_mps, "cruise target, vehicles [m/s]");
    v("cyclist_target_speed_mps", cyclist_target_speed_mps, "cruise target, cyclists [m/s]");
    v("accel_mps2", accel_mps2, "acceleration towards the target [m/s^2]");
    v("comfortable_decel_mps2", comfortable_decel_mps2, "comfortable stop / curve braking [m/s^2]");
    v("max_decel_mps2", max_decel_mps2, "hardest predicted stop at a stop line [m/s^2]");
    v("lateral_accel_mps2", lateral_accel_mps2, "lateral acceleration of the curve speed [m/s^2]");
  }
};

struct ModeWeightConfig {
  double sigma_lateral_m = 0.6;
  double sigma_heading_deg = 10.0;
  double sigma_yaw_rate_degps = 8.0;
  double sigma_accel_mps2 = 0.8;
  /// Softmax temperature on the energy E (1 = the Gaussian likelihood itself; larger
  /// flattens the weights towards the priors).
  double temperature = 1.0;
  /// Maneuver priors (the traffic's turn shares: 50 % straight, 25 % each way).
  double prior_straight = 0.5;
  double prior_left = 0.25;
  double prior_right = 0.25;
  /// Speed-profile priors.
  double prior_keep = 0.3;
  double prior_cruise = 0.4;
  double prior_stop = 0.3;
  /// Weight of the free-motion mode of an object with lane (crosswalk) modes.
  double free_motion_weight = 0.05;
  double cyclist_free_motion_weight = 0.15;
  double pedestrian_free_motion_weight = 0.2;

  template <class V>
  void visit_config(V& v) {
    v("sigma_lateral_m", sigma_lateral_m, "lateral offset scale of the path likelihood [m]");
    v("sigma_heading_deg", sigma_heading_deg, "heading difference scale [deg]");
    v("sigma_yaw_rate_degps", sigma_yaw_rate_degps, "heading-change (last 1 s) scale [deg/s]");
    v("sigma_accel_mps2", sigma_accel_mps2, "speed-change (last 1 s) scale [m/s^2]");
    v("temperature", temperature, "softmax temperature on the energy (> 0)");
    v("prior_straight", prior_straight, "prior of a path without turns");
    v("prior_left", prior_left, "prior of a path with a left turn");
    v("prior_right", prior_right, "prior of a path with a right turn");
    v("prior_keep", prior_keep, "prior of the keep-speed profile");
    v("prior_cruise", prior_cruise, "prior of the cruise (target / curve speed) profile");
    v("prior_stop", prior_stop, "prior of the stop profile");
    v("free_motion_weight", free_motion_weight, "weight of the free mode, vehicles on lanes");
    v("cyclist_free_motion_weight", cyclist_free_motion_weight, "same, cyclists on lanes");
    v("pedestrian_free_motion_weight", pedestrian_free_motion_weight,
      "same, pedestrians at crosswalks");
  }
};

struct PedestrianConfig {
  /// Largest distance from a crosswalk's area (centre line +- width / 2) that counts [m].
  double crosswalk_margin_m = 1.5;
  /// Speed of a pedestrian predicted to start walking [m/s].
  double walking_speed_mps = 1.3;
  /// Heading scale of the crosswalk-direction likelihood of a walking pedestrian [deg].
  double sigma_heading_deg = 25.0;
  double prior_walk = 0.6;
  double prior_stay = 0.4;
  /// Give a STANDING pedestrian at a crosswalk walk modes too (off: standing objects are
  /// predicted standing, whatever their class).
  bool start_from_standstill = false;

  template <class V>
  void visit_config(V& v) {
    v("crosswalk_margin_m", crosswalk_margin_m,
      "distance beyond a crosswalk's area that counts [m]");
    v("walking_speed_mps", walking_speed_mps, "speed of a standing pedestrian who starts [m/s]");
    v("sigma_heading_deg", sigma_heading_deg, "heading scale of the crosswalk direction [deg]");
    v("prior_walk", prior_walk, "prior of walking along a crosswalk");
    v("prior_stay", prior_stay, "prior of standing still");
    v("start_from_standstill", start_from_standstill,
      "standing pedestrians at a crosswalk also get walk modes");
  }
};

struct MapConfig {
  /// Modes per object (REFERENCE.md section 1: M = 6), >= 1.
  int max_modes = 6;
  /// Slower objects are predicted standing, one mode [m/s].
  double stationary_speed_mps = 0.3;
  /// Time constant of the decay of a vehicle's lateral offset from the path [s].
  double lateral_decay_s = 1.5;
  /// Modes whose every step is this close to a heavier mode's are merged into it [m].
  double merge_distance_m = 1.0;
  LaneMatchConfig lane_match;
  SpeedProfileConfig speed;
  ModeWeightConfig weights;
  PedestrianConfig pedestrian;
  /// Sigma growth of one lane / crosswalk mode: the errors of the mode nearest the
  /// ground truth, fitted like cv's (README.md); below the cv values.
  MotionUncertainty vehicle_mode{{0.04, 0.10, 0.28}, {0.01, 0.0, 0.01}};
  MotionUncertainty cyclist_mode{{0.0, 0.11, 0.17}, {0.0, 0.0, 0.0}};
  MotionUncertainty pedestrian_mode{{0.0, 0.14, 0.19}, {0.0, 0.0, 0.0}};
  /// The free-motion mode (and objects without a map match): the cv predictor.
  CvConfig free_motion;
  SceneConfig scene;

  template <class V>
  void visit_config(V& v) {
    v("max_modes", max_modes, "modes per object (>= 1)");
    v("stationary_speed_mps", stationary_speed_mps, "slower objects are predicted standing [m/s]");
    v("lateral_decay_s", lateral_decay_s, "decay time of a vehicle's offset from the path [s]");
    v("merge_distance_m", merge_distance_m, "modes closer than this at every step merge [m]");
    v("lane_match", lane_match, "which lanes an object is on");
    v("speed", speed, "speed profiles along a path");
    v("weights", weights, "mode likelihood and priors");
    v("pedestrian", pedestrian, "crosswalk modes");
    v("vehicle_mode", vehicle_mode, "sigma growth of a vehicle's lane mode");
    v("cyclist_mode", cyclist_mode, "sigma growth of a cyclist's lane mode");
    v("pedestrian_mode", pedestrian_mode, "sigma growth of a pedestrian's crosswalk mode");
    v("free_motion", free_motion, "the free-motion (constant velocity) mode");
    v("scene", scene, "scene-consistent joint modes");
  }
};

/// The first problem as "map.<key> = <value>, expected <range>", or nullopt.
[[nodiscard]] std::optional<std::string> validate(const MapConfig& config);

class MapPredictor final : public Predictor {
 public:
  /// `config` must pass validate().
  explicit MapPredictor(MapConfig config) : config_(std::move(config)) {}
  [[nodiscard]] std::string_view name() const override { return "map"; }
  [[nodiscard]] PredictionResult predict(const PredictionInput& input) override;

 private:
  MapConfig config_;
};

}  // namespace cooperrisk::prediction
