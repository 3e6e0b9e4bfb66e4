#include "cooperrisk/agents/detector_model_config.hpp"

#include <cmath>
#include <sstream>
#include <string_view>
#include <utility>

namespace cooperrisk::agents {
namespace {

// Written so that NaN fails every check.
bool in_range(double x, double lo, double hi) { return x >= lo && x <= hi; }
bool finite_at_least(double x, double lo) { return x >= lo && std::isfinite(x); }
bool finite_above(double x, double lo) { return x > lo && std::isfinite(x); }

std::string problem(std::string_view key, double value, const char* expected) {
  std::ostringstream s;
  s << "detector_model." << key << " = " << value << ", expected " << expected;
  return s.str();
}

std::optional<std::string> check_detection(const DetectionProbabilityConfig& d) {
  if (!finite_above(d.points_at_half, 0.0)) {
    return problem("detection.points_at_half", d.points_at_half, "finite and > 0");
  }
  for (const auto& [key, value] :
       {std::pair{"detection.slope_per_log_points", d.slope_per_log_points},
        std::pair{"detection.range_logit_per_m", d.range_logit_per_m},
        std::pair{"detection.occluded_logit", d.occluded_logit}}) {
    if (!finite_at_least(value, 0.0)) return problem(key, value, "finite and >= 0");
  }
  if (!in_range(d.max_probability, 0.0, 1.0)) {
    return problem("detection.max_probability", d.max_probability, "in [0, 1]");
  }
  return std::nullopt;
}

std::optional<std::string> check_box(const BoxNoiseConfig& b) {
  for (const auto& [key, value] : {std::pair{"box.center_base_m", b.center_base_m},
                                   std::pair{"box.center_per_m", b.center_per_m},
                                   std::pair{"box.center_sparsity_m", b.center_sparsity_m},
                                   std::pair{"box.vertical_ratio", b.vertical_ratio},
                                   std::pair{"box.heading_base_deg", b.heading_base_deg},
                                   std::pair{"box.heading_sparsity_deg", b.heading_sparsity_deg},
                                   std::pair{"box.size_base_rel", b.size_base_rel},
                                   std::pair{"box.size_sparsity_rel", b.size_sparsity_rel},
                                   std::pair{"box.min_size_m", b.min_size_m}}) {
    if (!finite_at_least(value, 0.0)) return problem(key, value, "finite and >= 0");
  }
  if (!finite_at_least(b.occluded_factor, 1.0)) {
    return problem("box.occluded_factor", b.occluded_factor, "finite and >= 1");
  }
  if (!in_range(b.heading_flip_probability, 0.0, 1.0)) {
    return problem("box.heading_flip_probability", b.heading_flip_probability, "in [0, 1]");
  }
  return std::nullopt;
}

std::optional<std::string> check_score(const ModelScoreConfig& s) {
  if (!finite_above(s.points_at_half, 0.0)) {
    return problem("score.points_at_half", s.points_at_half, "finite and > 0");
  }
  if (!finite_at_least(s.slope_per_log_points, 0.0)) {
    return problem("score.slope_per_log_points", s.slope_per_log_points, "finite and >= 0");
  }
  if (!in_range(s.min, 0.0, 1.0)) return problem("score.min", s.min, "in [0, 1]");
  if (!in_range(s.max, s.min, 1.0)) return problem("score.max", s.max, "in [score.min, 1]");
  if (!finite_at_least(s.noise_stddev, 0.0)) {
    return problem("score.noise_stddev", s.noise_stddev, "finite and >= 0");
  }
  return std::nullopt;
}

std::optional<std::string> check_shape(std::string_view name, const FalsePositiveShape& s) {
  const std::string prefix = "false_positives." + std::string(name) + ".";
  if (!finite_at_least(s.weight, 0.0)) {
    return problem(prefix + "weight", s.weight, "finite and >= 0");
  }
  for (const auto& [key, value] :
       {std::pair{"length_m", s.length_m}, std::pair{"width_m", s.width_m},
        std::pair{"height_m", s.height_m}}) {
    if (!finite_above(value, 0.0)) return problem(prefix + key, value, "finite and > 0");
  }
  return std::nullopt;
}

std::optional<std::string> check_false_positives(const FalsePositiveConfig& f) {
  if (!in_range(f.rate_per_frame, 0.0, 100.0)) {
    return problem("false_positives.rate_per_frame", f.rate_per_frame, "in [0, 100]");
  }
  if (!finite_at_least(f.min_range_m, 0.0)) {
    return problem("false_positives.min_range_m", f.min_range_m, "finite and >= 0");
  }
  if (!finite_above(f.max_range_m, f.min_range_m)) {
    return problem("false_positives.max_range_m", f.max_range_m, "finite and > min_range_m");
  }
  if (!finite_above(f.sensor_height_m, 0.0)) {
    return problem("false_positives.sensor_height_m", f.sensor_height_m, "finite and > 0");
  }
  if (!in_range(f.sensor_roll_deg, -90.0, 90.0)) {
    return problem("false_positives.sensor_roll_deg", f.sensor_roll_deg, "in [-90, 90]");
  }
  if (!in_range(f.sensor_pitch_deg, -90.0, 90.0)) {
    return problem("false_positives.sensor_pitch_deg", f.sensor_pitch_deg, "in [-90, 90]");
  }
  if (auto e = check_shape("car", f.car)) return e;
  if (auto e = check_shape("pedestrian", f.pedestrian)) return e;
  if (auto e = check_shape("cyclist", f.cyclist)) return e;
  if (f.rate_per_frame > 0.0 && !(f.car.weight + f.pedestrian.weight + f.cyclist.weight > 0.0)) {
    return problem("false_positives.car.weight", f.car.weight,
                   "the three shape weights to sum to > 0 when rate_per_frame > 0");
  }
  if (!finite_at_least(f.size_rel_stddev, 0.0)) {
    return problem("false_positives.size_rel_stddev", f.size_rel_stddev, "finite and >= 0");
  }
  if (!in_range(f.score_mean, 0.0, 1.0)) {
    return problem("false_positives.score_mean", f.score_mean, "in [0, 1]");
  }
  if (!finite_at_least(f.score_stddev, 0.0)) {
    return problem("false_positives.score_stddev", f.score_stddev, "finite and >= 0");
  }
  return std::nullopt;
}

}  // namespace

DetectorModelConfig DetectorModelConfig::perfect() {
  DetectorModelConfig c;
  c.detection.min_points = 0;
  c.detection.detect_all = true;
  c.box = BoxNoiseConfig{};
  c.box.center_base_m = 0.0;
  c.box.center_per_m = 0.0;
  c.box.center_sparsity_m = 0.0;
  c.box.heading_base_deg = 0.0;
  c.box.heading_sparsity_deg = 0.0;
  c.box.heading_flip_probability = 0.0;
  c.box.size_base_rel = 0.0;
  c.box.size_sparsity_rel = 0.0;
  c.class_confusion_probability = 0.0;
  c.score.min = 1.0;
  c.score.max = 1.0;
  c.score.noise_stddev = 0.0;
  c.false_positives.rate_per_frame = 0.0;
  return c;
}

// Fitted on the 434 roadside-unit scans of cooperrisk_detector_calibration (README).
DetectorModelConfig DetectorModelConfig::roadside() {
  DetectorModelConfig c;
  DetectionProbabilityConfig& d = c.detection;
  d.points_at_half = 4.45;
  d.slope_per_log_points = 3.47;
  d.range_logit_per_m = 0.0;
  d.occluded_logit = 2.34;
  d.max_probability = 0.991;
  BoxNoiseConfig& b = c.box;
  b.center_base_m = 0.111;
  b.center_per_m = 0.00175;
  b.vertical_ratio = 0.39;
  b.occluded_factor = 1.91;
  b.heading_base_deg = 0.21;
  b.heading_sparsity_deg = 4.39;
  b.heading_flip_probability = 0.42;
  b.size_base_rel = 0.027;
  b.size_sparsity_rel = 0.223;
  c.class_confusion_probability = 0.048;
  c.score = {45.6, 2.48, 0.154, 0.975, 0.096};
  FalsePositiveConfig& f = c.false_positives;
  f.rate_per_frame = 2.64;
  f.min_range_m = 25.6;
  f.max_range_m = 61.3;
  f.sensor_height_m = 5.0;
  f.sensor_pitch_deg = 6.0;
  f.car = {0.62, 5.37, 2.00, 1.82};
  f.pedestrian = {0.37, 0.67, 0.71, 1.45};
  f.cyclist = {0.01, 2.15, 0.73, 2.04};
  f.size_rel_stddev = 0.24;
  f.score_mean = 0.19;
  f.score_stddev = 0.11;
  return c;
}

std::optional<std::string> validate(const DetectorModelConfig& c) {
  if (auto e = check_detection(c.detection)) return e;
  if (auto e = check_box(c.box)) return e;
  if (!in_range(c.class_confusion_probability, 0.0, 1.0)) {
    return problem("class_confusion_probability", c.class_confusion_probability, "in [0, 1]");
  }
  if (auto e = check_score(c.score)) return e;
  return check_false_positives(c.false_positives);
}

}  // namespace cooperrisk::agents
