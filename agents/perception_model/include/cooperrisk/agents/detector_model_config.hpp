#pragma once
// Configuration of the detector error model (DetectorErrorModel, detector_model.hpp):
// a statistical stand-in for the PCL LiDAR detector in large sweeps. The defaults are
// fitted to the PCL detector (agents/perception, default config, with the static map)
// on the CAV roof LiDAR of the shipped generated scenarios; roadside() holds the values
// fitted on the roadside units. Procedure, command and standard errors: README,
// "Calibration". Each field's comment gives its allowed range, which validate() enforces.
//
// Notation: n = LiDAR points on the object, r = horizontal range of the box centre from
// the sensor [m], occ = 1 if the object is flagged occluded else 0.
// Config protocol: core/config.hpp; this library never reads YAML.

#include <cstdint>
#include <optional>
#include <string>

namespace cooperrisk::agents {

/// Probability that a real object is detected:
///   p = 0                                                            if n < min_points
///   p = max_probability * logistic(slope_per_log_points * ln(n / points_at_half)
///                                  - range_logit_per_m * r - occluded_logit * occ)
/// or p = 1 for every object with n >= min_points when detect_all is set.
struct DetectionProbabilityConfig {
  /// Objects with fewer points are never detected (a cluster needs points), >= 0.
  std::uint32_t min_points = 5;
  /// Points at which the logistic term is 1/2 (without range and occlusion), > 0.
  double points_at_half = 0.99;
  /// Steepness in ln(n), >= 0: 3 takes p from 11 % at n50/2 to 89 % at 2 n50.
  double slope_per_log_points = 1.78;
  /// Logit lost per metre of range beyond what the point count already says, >= 0.
  double range_logit_per_m = 0.019;
  /// Logit lost when the object is occluded (a split or truncated cluster), >= 0.
  double occluded_logit = 1.11;
  /// Asymptote for well-seen objects, in [0, 1].
  double max_probability = 0.995;
  /// Detect every object with at least min_points points (oracle / zero-noise runs).
  bool detect_all = false;

  template <class V>
  void visit_config(V& v) {
    v("min_points", min_points, "fewer points than this: never detected");
    v("points_at_half", points_at_half, "points n50 where the logistic term is 1/2");
    v("slope_per_log_points", slope_per_log_points, "logistic slope in ln(points)");
    v("range_logit_per_m", range_logit_per_m, "logit subtracted per metre of range");
    v("occluded_logit", occluded_logit, "logit subtracted for an occluded object");
    v("max_probability", max_probability, "asymptotic detection probability, 0-1");
    v("detect_all", detect_all, "detect every object with >= min_points (p = 1)");
  }
};

/// Error of a detected box. Standard deviations combine in quadrature:
///   sigma_xy = sqrt(base^2 + (per_m * r)^2 + (sparsity / sqrt(n))^2) * (occluded_factor if occ)
/// on x and y of the centre (each), sigma_z = vertical_ratio * sigma_xy; the same shape
/// for the heading (no range term) and for the relative size error. n is taken as at
/// least 1. All values >= 0.
struct BoxNoiseConfig {
  double center_base_m = 0.12;
  /// Growth of the centre error with range [m per m].
  double center_per_m = 0.0021;
  /// Centre error of a one-point cluster [m]; falls with 1/sqrt(n).
  double center_sparsity_m = 0.0;
  double vertical_ratio = 0.66;
  /// Multiplies the centre, heading and size errors of occluded objects, >= 1.
  double occluded_factor = 1.8;
  double heading_base_deg = 0.42;
  double heading_sparsity_deg = 0.0;
  /// Probability that the heading comes out reversed (+180 deg), in [0, 1]: box fitting
  /// cannot tell front from back.
  double heading_flip_probability = 0.38;
  /// Relative size error (length, width, height each multiplied by 1 + sigma N(0, 1)).
  double size_base_rel = 0.039;
  double size_sparsity_rel = 0.24;
  /// Noise never shrinks a size below this [m] (nor a size already smaller).
  double min_size_m = 0.1;

  template <class V>
  void visit_config(V& v) {
    v("center_base_m", center_base_m, "centre error floor, x and y each [m]");
    v("center_per_m", center_per_m, "centre error growth with range [m per m]");
    v("center_sparsity_m", center_sparsity_m, "centre error at 1 point, falls as 1/sqrt(n) [m]");
    v("vertical_ratio", vertical_ratio, "z error as a fraction of the x/y error");
    v("occluded_factor", occluded_factor, "error multiplier for occluded objects (>= 1)");
    v("heading_base_deg", heading_base_deg, "heading error floor [deg]");
    v("heading_sparsity_deg", heading_sparsity_deg, "heading error at 1 point [deg]");
    v("heading_flip_probability", heading_flip_probability, "probability of a 180 deg flip");
    v("size_base_rel", size_base_rel, "relative size error floor");
    v("size_sparsity_rel", size_sparsity_rel, "relative size error at 1 point");
    v("min_size_m", min_size_m, "noise never shrinks a size below this [m]");
  }
};

/// Confidence score of a true detection, rising with the points on target:
///   score = clamp(min + (max - min) * logistic(slope * ln(n / points_at_half)) + N(0,
///   noise_stddev), 0, 1)
struct ModelScoreConfig {
  double points_at_half = 37.0;       ///< > 0
  double slope_per_log_points = 1.58;  ///< >= 0
  double min = 0.096;                  ///< in [0, 1]
  double max = 0.835;                  ///< in [min, 1]
  double noise_stddev = 0.112;         ///< >= 0

  template <class V>
  void visit_config(V& v) {
    v("points_at_half", points_at_half, "points where the score is halfway from min to max");
    v("slope_per_log_points", slope_per_log_points, "logistic slope in ln(points)");
    v("min", min, "score of a very sparse object, 0-1");
    v("max", max, "score of a dense object, min-1");
    v("noise_stddev", noise_stddev, "Gaussian noise on the score");
  }
};

/// Mean size and share of one kind of false positive.
struct FalsePositiveShape {
  /// Relative frequency among false positives, >= 0 (the three need not sum to 1).
  double weight = 1.0;
  double length_m = 1.0;  ///< > 0
  double width_m = 1.0;   ///< > 0
  double height_m = 1.0;  ///< > 0

  template <class V>
  void visit_config(V& v) {
    v("weight", weight, "relative frequency among false positives");
    v("length_m", length_m, "mean length [m]");
    v("width_m", width_m, "mean width [m]");
    v("height_m", height_m, "mean height [m]");
  }
};

/// Spurious detections (bushes, poles, wall fragments): a Poisson number per frame,
/// centres area-uniform in the ring min_range_m..max_range_m around the sensor,
/// standing on the ground plane, yaw uniform, sizes from one of three shapes.
struct FalsePositiveConfig {
  /// Mean number per frame, in [0, 100].
  double rate_per_frame = 0.64;
  double min_range_m = 10.4;  ///< >= 0
  double max_range_m = 67.5;  ///< > min_range_m
  /// Pose of the sensor above the local ground, to put the boxes on it: height [m] > 0
  /// and tilt [deg] (the LidarMount convention: positive pitch tilts +x down). The
  /// defaults are the roof mount; a roadside unit is typically 5 m and 6 deg.
  double sensor_height_m = 1.9;
  double sensor_roll_deg = 0.0;
  double sensor_pitch_deg = 0.0;
  FalsePositiveShape car{0.60, 5.36, 1.92, 1.79};
  FalsePositiveShape pedestrian{0.40, 0.61, 0.68, 1.41};
  /// The PCL detector makes no cyclist-like false positives on a CAV (weight 0).
  FalsePositiveShape cyclist{0.0, 1.8, 0.6, 1.6};
  /// Relative size spread around the shape, >= 0.
  double size_rel_stddev = 0.23;
  /// Score of a false positive: N(mean, stddev) clamped to [0, 1]. Low by default.
  double score_mean = 0.29;
  double score_stddev = 0.16;

  template <class V>
  void visit_config(V& v) {
    v("rate_per_frame", rate_per_frame, "mean number of false positives per frame (Poisson)");
    v("min_range_m", min_range_m, "closest false positive [m]");
    v("max_range_m", max_range_m, "farthest false positive [m]");
    v("sensor_height_m", sensor_height_m, "sensor height above the ground [m]");
    v("sensor_roll_deg", sensor_roll_deg, "sensor roll relative to the ground [deg]");
    v("sensor_pitch_deg", sensor_pitch_deg, "sensor pitch, positive tilts +x down [deg]");
    v("car", car, "car-like false positives");
    v("pedestrian", pedestrian, "pedestrian-like false positives");
    v("cyclist", cyclist, "cyclist-like false positives");
    v("size_rel_stddev", size_rel_stddev, "relative size spread");
    v("score_mean", score_mean, "mean score of a false positive");
    v("score_stddev", score_stddev, "std dev of the score of a false positive");
  }
};

struct DetectorModelConfig {
  DetectionProbabilityConfig detection;
  BoxNoiseConfig box;
  /// Probability that a detection gets a similar but wrong class, in [0, 1]:
  /// car <-> truck <-> bus, pedestrian <-> cyclist <-> motorcycle (README).
  double class_confusion_probability = 0.077;
  ModelScoreConfig score;
  FalsePositiveConfig false_positives;
  /// Seed of the model's two random streams; give every agent its own.
  std::uint64_t seed = 1;

  /// Every object detected exactly as it is (class, box), score 1, no false positives.
  [[nodiscard]] static DetectorModelConfig perfect();
  /// A roadside unit (sim::roadside_lidar_config(): 5 m mast, pitched 6 deg): the
  /// values fitted on the roadside units (README, "Calibration"; they see more of each
  /// object and more false positives than a CAV) and the false positives on the ground
  /// 5 m below the tilted sensor. The fields it does not set keep the defaults.
  [[nodiscard]] static DetectorModelConfig roadside();

  template <class V>
  void visit_config(V& v) {
    v("detection", detection, "detection probability vs points, range, occlusion");
    v("box", box, "box centre, heading and size errors");
    v("class_confusion_probability", class_confusion_probability,
      "probability of a similar but wrong class, 0-1");
    v("score", score, "confidence score vs points");
    v("false_positives", false_positives, "spurious detections per frame");
    v("seed", seed, "seed of the model's random streams");
  }
};

/// The first problem with `config` as "detector_model.<key> = <value>, expected ...",
/// or nullopt when the config is usable.
[[nodiscard]] std::optional<std::string> validate(const DetectorModelConfig& config);

}  // namespace cooperrisk::agents
