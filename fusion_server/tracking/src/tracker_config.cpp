#include "cooperrisk/fusion/tracker_config.hpp"

#include <sstream>

namespace cooperrisk::fusion {
namespace {

// Written so that NaN fails every check.
bool in_closed(double x, double lo, double hi) { return x >= lo && x <= hi; }
bool in_left_open(double x, double lo, double hi) { return x > lo && x <= hi; }

std::string problem(const char* key, double value, const char* expected) {
  std::ostringstream s;
  s << "tracker." << key << " = " << value << ", expected " << expected;
  return s.str();
}

template <class E>
bool is_named(E value) {
  for (const auto& [e, name] : enum_names(value)) {
    if (e == value) return true;
  }
  return false;
}

std::optional<std::string> validate_noise(const TrackerConfig& c) {
  const TrackProcessNoiseConfig& q = c.process_noise;
  if (!in_left_open(q.accel_psd_m2ps3, 0.0, 1000.0)) {
    return problem("process_noise.accel_psd_m2ps3", q.accel_psd_m2ps3, "in (0, 1000]");
  }
  if (!in_left_open(q.yaw_accel_psd_rad2ps3, 0.0, 1000.0)) {
    return problem("process_noise.yaw_accel_psd_rad2ps3", q.yaw_accel_psd_rad2ps3, "in (0, 1000]");
  }
  const TrackMeasurementNoiseConfig& r = c.measurement_noise;
  if (!in_left_open(r.position_m, 0.0, 100.0)) {
    return problem("measurement_noise.position_m", r.position_m, "in (0, 100]");
  }
  if (!in_left_open(r.heading_deg, 0.0, 180.0)) {
    return problem("measurement_noise.heading_deg", r.heading_deg, "in (0, 180]");
  }
  if (!in_left_open(r.velocity_mps, 0.0, 100.0)) {
    return problem("measurement_noise.velocity_mps", r.velocity_mps, "in (0, 100]");
  }
  if (!in_left_open(c.initial_speed_stddev_mps, 0.0, 100.0)) {
    return problem("initial_speed_stddev_mps", c.initial_speed_stddev_mps, "in (0, 100]");
  }
  if (!in_left_open(c.initial_yaw_rate_stddev_degps, 0.0, 1000.0)) {
    return problem("initial_yaw_rate_stddev_degps", c.initial_yaw_rate_stddev_degps,
                   "in (0, 1000]");
  }
  return std::nullopt;
}

std::optional<std::string> validate_association(const TrackerConfig& c) {
  const TrackGatingConfig& g = c.gating;
  if (!is_named(g.mode)) {
    return problem("gating.mode", static_cast<double>(g.mode), "mahalanobis, iou, both or either");
  }
  if (!in_left_open(g.mahalanobis_chi2, 0.0, 1e6)) {
    return problem("gating.mahalanobis_chi2", g.mahalanobis_chi2, "in (0, 1e6]");
  }
  if (!in_closed(g.min_iou, 0.0, 1.0)) return problem("gating.min_iou", g.min_iou, "in [0, 1]");
  if (!in_left_open(g.max_distance_m, 0.0, 1000.0)) {
    return problem("gating.max_distance_m", g.max_distance_m, "in (0, 1000]");
  }
  if (!is_named(c.classes.rule)) {
    return problem("classes.rule", static_cast<double>(c.classes.rule), "any, compatible or same");
  }
  if (!in_closed(c.classes.mismatch_cost, 0.0, 1e6)) {
    return problem("classes.mismatch_cost", c.classes.mismatch_cost, "in [0, 1e6]");
  }
  return std::nullopt;
}

std::optional<std::string> validate_life_cycle(const TrackerConfig& c) {
  if (c.birth_hits < 1) return problem("birth_hits", c.birth_hits, ">= 1");
  if (c.death_misses < 1) return problem("death_misses", c.death_misses, ">= 1");
  if (!in_closed(c.birth_min_score, 0.0, 1.0)) {
    return problem("birth_min_score", c.birth_min_score, "in [0, 1]");
  }
  if (!in_closed(c.birth_max_iou, 0.0, 1.0)) {
    return problem("birth_max_iou", c.birth_max_iou, "in [0, 1]");
  }
  if (!in_left_open(c.size_alpha, 0.0, 1.0)) {
    return problem("size_alpha", c.size_alpha, "in (0, 1]");
  }
  if (!in_left_open(c.score_alpha, 0.0, 1.0)) {
    return problem("score_alpha", c.score_alpha, "in (0, 1]");
  }
  if (!in_closed(c.coast_score_decay, 0.0, 1.0)) {
    return problem("coast_score_decay", c.coast_score_decay, "in [0, 1]");
  }
  if (!in_closed(c.heading_from_velocity_min_speed_mps, 0.0, 100.0)) {
    return problem("heading_from_velocity_min_speed_mps", c.heading_from_velocity_min_speed_mps,
                   "in [0, 100]");
  }
  return std::nullopt;
}

std::optional<std::string> validate_history(const TrackerConfig& c) {
  if (!in_left_open(c.history_period_s, 0.0, 60.0)) {
    return problem("history_period_s", c.history_period_s, "in (0, 60]");
  }
  if (!in_closed(c.history_length_s, 0.0, 600.0)) {
    return problem("history_length_s", c.history_length_s, "in [0, 600]");
  }
  if (!in_closed(c.history_tolerance_s, 0.0, 60.0)) {
    return problem("history_tolerance_s", c.history_tolerance_s, "in [0, 60]");
  }
  // The history keeps length + period of records; a longer window would see none.
  if (!in_left_open(c.accel_window_s, 0.0, c.history_length_s + c.history_period_s)) {
    return problem("accel_window_s", c.accel_window_s,
                   "in (0, history_length_s + history_period_s]");
  }
  if (!in_left_open(c.velocity_lookup_gate_m, 0.0, 1000.0)) {
    return problem("velocity_lookup_gate_m", c.velocity_lookup_gate_m, "in (0, 1000]");
  }
  return std::nullopt;
}

}  // namespace

std::optional<std::string> validate(const TrackerConfig& c) {
  if (!is_named(c.motion_model)) {
    return problem("motion_model", static_cast<double>(c.motion_model), "cv or ctrv");
  }
  if (auto p = validate_noise(c)) return p;
  if (auto p = validate_association(c)) return p;
  if (auto p = validate_life_cycle(c)) return p;
  return validate_history(c);
}

}  // namespace cooperrisk::fusion
