#pragma once
// Internal helpers shared by the predictors: the ego <-> world transform, a forecast
// in the world frame, and its conversion into an ego-frame msg::PredictedMode.

#include <array>
#include <cmath>
#include <numbers>

#include "cooperrisk/msg/fused_objects.hpp"
#include "cooperrisk/msg/prediction_set.hpp"
#include "cooperrisk/prediction/motion_uncertainty.hpp"
#include "cooperrisk/prediction/predictor.hpp"

namespace cooperrisk::prediction::detail {

[[nodiscard]] inline double wrap_angle(double a) {
  return std::remainder(a, 2.0 * std::numbers::pi);
}

/// Horizon of future step k (0-based): (k + 1) * kStepPeriodS.
[[nodiscard]] inline double step_time_s(int k) { return (k + 1) * kStepPeriodS; }

/// A planar point or direction.
struct Vec2 {
  double x = 0.0;
  double y = 0.0;
};

/// The level ego frame of a PredictionInput: world = R(yaw) * ego + t.
class EgoFrame {
 public:
  explicit EgoFrame(const msg::Pose3& pose)
      : x_(pose.x_m), y_(pose.y_m), yaw_(pose.yaw_rad), c_(std::cos(yaw_)), s_(std::sin(yaw_)) {}
  [[nodiscard]] Vec2 to_world(Vec2 p) const {
    return {c_ * p.x - s_ * p.y + x_, s_ * p.x + c_ * p.y + y_};
  }
  [[nodiscard]] Vec2 to_ego(Vec2 p) const {
    const double dx = p.x - x_;
    const double dy = p.y - y_;
    return {c_ * dx + s_ * dy, -s_ * dx + c_ * dy};
  }
  [[nodiscard]] Vec2 rotate_to_world(Vec2 d) const {
    return {c_ * d.x - s_ * d.y, s_ * d.x + c_ * d.y};
  }
  [[nodiscard]] double heading_to_world(double h) const { return wrap_angle(h + yaw_); }
  [[nodiscard]] double heading_to_ego(double h) const { return wrap_angle(h - yaw_); }

 private:
  double x_, y_, yaw_, c_, s_;
};

/// One future state of a forecast, world frame.
struct WorldStep {
  double x_m = 0.0;
  double y_m = 0.0;
  double heading_rad = 0.0;
  double speed_mps = 0.0;
};
using WorldTrajectory = std::array<WorldStep, kFutureSteps>;

/// The ego-frame mode of a world trajectory: means transformed, sigmas from `model`
/// along/cross the step's heading plus the (ego-frame) track covariance
/// (motion_uncertainty.hpp, step_sigma).
[[nodiscard]] inline msg::PredictedMode to_mode(const WorldTrajectory& traj, double weight,
                                                const MotionUncertainty& model,
                                                const std::array<double, 16>& track_covariance,
                                                const EgoFrame& frame) {
  msg::PredictedMode mode;
  mode.weight = weight;
  mode.steps.reserve(kFutureSteps);
  for (int k = 0; k < kFutureSteps; ++k) {
    const WorldStep& w = traj[static_cast<std::size_t>(k)];
    const double t = step_time_s(k);
    const Vec2 p = frame.to_ego({w.x_m, w.y_m});
    const double heading = frame.heading_to_ego(w.heading_rad);
    const PlanarSigma sigma = step_sigma(model, t, heading, track_covariance);
    mode.steps.push_back(
        {t, p.x, p.y, sigma.sigma_x_m, sigma.sigma_y_m, sigma.rho, heading, w.speed_mps});
  }
  return mode;
}

/// Which uncertainty and behaviour group an object class belongs to.
enum class ClassGroup { kVehicle, kCyclist, kPedestrian };

[[nodiscard]] inline ClassGroup class_group(msg::ObjectClass c) {
  switch (c) {
    case msg::ObjectClass::kPedestrian:
      return ClassGroup::kPedestrian;
    case msg::ObjectClass::kCyclist:
      return ClassGroup::kCyclist;
    default:
      return ClassGroup::kVehicle;  // car, truck, bus, motorcycle, unknown
  }
}

/// Heading of an object [rad, its frame]: the velocity direction when faster than
/// `min_speed_mps`, else the box yaw (a standing or creeping object's velocity
/// direction is noise).
[[nodiscard]] inline double motion_heading(const msg::TrackedObject& o, double min_speed_mps) {
  const double speed = std::hypot(o.vx_mps, o.vy_mps);
  return speed >= min_speed_mps ? std::atan2(o.vy_mps, o.vx_mps) : o.box.yaw_rad;
}

}  // namespace cooperrisk::prediction::detail
