#include "cooperrisk/risk/mode_tracks.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <sstream>

namespace cooperrisk::risk {
namespace {

// A step at or below this time is taken as the current state.
constexpr double kCurrentStepS = 1e-9;

std::string describe(const msg::ObjectPrediction& object, std::size_t object_index,
                     std::size_t mode_index, const std::string& where, const char* field,
                     double value, const char* expected) {
  std::ostringstream s;
  s << "object " << object.track_id << " (index " << object_index << ") mode " << mode_index
    << where << ": " << field << " = " << value << ", expected " << expected;
  return s.str();
}

std::optional<std::string> check_step(const msg::PredictedStep& step, double previous_t) {
  const std::pair<const char*, double> finite_fields[] = {{"x_m", step.x_m},
                                                          {"y_m", step.y_m},
                                                          {"heading_rad", step.heading_rad},
                                                          {"speed_mps", step.speed_mps}};
  std::ostringstream s;
  if (!(std::isfinite(step.t_s) && step.t_s >= 0.0 && step.t_s > previous_t)) {
    s << "t_s = " << step.t_s << ", expected finite, >= 0 and above the previous step";
    return s.str();
  }
  for (const auto& [field, value] : finite_fields) {
    if (!std::isfinite(value)) {
      s << field << " = " << value << ", expected a finite number";
      return s.str();
    }
  }
  const std::pair<const char*, double> sigmas[] = {{"sigma_x_m", step.sigma_x_m},
                                                   {"sigma_y_m", step.sigma_y_m}};
  for (const auto& [field, value] : sigmas) {
    if (!(std::isfinite(value) && value > 0.0)) {
      s << field << " = " << value << ", expected finite and > 0";
      return s.str();
    }
  }
  if (!(std::abs(step.rho) < 1.0)) {
    s << "rho = " << step.rho << ", expected in (-1, 1)";
    return s.str();
  }
  return std::nullopt;
}

// The first problem of one object, or nullopt.
std::optional<std::string> check_object(const msg::ObjectPrediction& object,
                                        std::size_t object_index) {
  for (std::size_t j = 0; j < object.modes.size(); ++j) {
    const msg::PredictedMode& mode = object.modes[j];
    if (!(mode.weight >= 0.0 && mode.weight <= 1.0)) {
      return describe(object, object_index, j, "", "weight", mode.weight, "in [0, 1]");
    }
    if (mode.steps.empty()) {
      return describe(object, object_index, j, "", "steps.size()", 0.0, ">= 1");
    }
    double previous_t = -1.0;
    for (std::size_t k = 0; k < mode.steps.size(); ++k) {
      if (auto problem = check_step(mode.steps[k], previous_t)) {
        std::ostringstream s;
        s << "object " << object.track_id << " (index " << object_index << ") mode " << j
          << " step " << k << ": " << *problem;
        return s.str();
      }
      previous_t = mode.steps[k].t_s;
    }
  }
  return std::nullopt;
}

GaussianParticipant step_state(const msg::PredictedStep& s, double mass_kg) {
  return gaussian_from_sigmas(s.x_m, s.y_m, s.sigma_x_m, s.sigma_y_m, s.rho, s.heading_rad,
                              s.speed_mps, mass_kg);
}

// The current state: the first step moved back over its own time at constant velocity.
TrackStep current_step(const msg::PredictedStep& first, double mass_kg, double sigma_m) {
  const double back = first.t_s * first.speed_mps;
  GaussianParticipant state =
      gaussian_from_sigmas(first.x_m - back * std::cos(first.heading_rad),
                           first.y_m - back * std::sin(first.heading_rad), sigma_m, sigma_m, 0.0,
                           first.heading_rad, first.speed_mps, mass_kg);
  return {0.0, state};
}

ModeTrack make_track(const msg::ObjectPrediction& object, std::size_t object_index,
                     std::size_t mode_index, const RiskFieldConfig& config) {
  const msg::PredictedMode& mode = object.modes[mode_index];
  const double mass = mass_for_class(config.masses, object.object_class);
  ModeTrack track;
  track.track_id = object.track_id;
  track.object_index = static_cast<int>(object_index);
  track.mode_index = static_cast<int>(mode_index);
  track.weight = mode.weight;
  if (mode.steps.front().t_s > kCurrentStepS) {
    track.steps.push_back(current_step(mode.steps.front(), mass, config.current_sigma_m));
  }
  for (const msg::PredictedStep& s : mode.steps)
    track.steps.push_back({s.t_s, step_state(s, mass)});
  track.steps.front().t_s = 0.0;
  return track;
}

double lerp(double a, double b, double f) { return a + f * (b - a); }

double lerp_angle(double a, double b, double f) {
  const double diff = std::remainder(b - a, 2.0 * std::numbers::pi);
  return a + f * diff;
}

}  // namespace

GaussianParticipant ModeTrack::at(double t_s) const {
  if (!(t_s > steps.front().t_s)) return steps.front().state;
  if (t_s >= steps.back().t_s) return steps.back().state;
  const auto after = std::upper_bound(steps.begin(), steps.end(), t_s,
                                      [](double t, const TrackStep& s) { return t < s.t_s; });
  const TrackStep& hi = *after;
  const TrackStep& lo = *(after - 1);
  const double f = (t_s - lo.t_s) / (hi.t_s - lo.t_s);
  const GaussianParticipant& a = lo.state;
  const GaussianParticipant& b = hi.state;
  return {lerp(a.x_m, b.x_m, f),
          lerp(a.y_m, b.y_m, f),
          lerp(a.var_x_m2, b.var_x_m2, f),
          lerp(a.cov_xy_m2, b.cov_xy_m2, f),
          lerp(a.var_y_m2, b.var_y_m2, f),
          lerp_angle(a.heading_rad, b.heading_rad, f),
          lerp(a.speed_mps, b.speed_mps, f),
          a.mass_kg};
}

ModeTracks make_mode_tracks(const msg::PredictionSet& set, const RiskFieldConfig& config) {
  ModeTracks out;
  for (std::size_t i = 0; i < set.objects.size(); ++i) {
    const msg::ObjectPrediction& object = set.objects[i];
    if (auto problem = check_object(object, i)) {
      out.rejected.push_back(*problem);
      continue;
    }
    for (std::size_t j = 0; j < object.modes.size(); ++j) {
      // A weight-0 mode contributes exactly nothing; leaving it out also saves its work.
      if (object.modes[j].weight > 0.0) out.modes.push_back(make_track(object, i, j, config));
    }
  }
  return out;
}

}  // namespace cooperrisk::risk
