#include "cooperrisk/sim/kinematic_bicycle.hpp"

#include <algorithm>
#include <cmath>

namespace cooperrisk::sim {

BicycleState step_bicycle(const BicycleState& s, double accel_mps2, double steer_rad,
                          double wheelbase_m, double dt_s) {
  // Time actually moving: braking may stop the vehicle inside the step.
  double t_move = dt_s;
  if (accel_mps2 < 0.0 && s.speed_mps + accel_mps2 * dt_s < 0.0) t_move = -s.speed_mps / accel_mps2;
  const double distance = s.speed_mps * t_move + 0.5 * accel_mps2 * t_move * t_move;
  const double curvature = std::tan(steer_rad) / wheelbase_m;
  BicycleState out = s;
  out.speed_mps = std::max(0.0, s.speed_mps + accel_mps2 * t_move);
  const double dyaw = curvature * distance;
  if (std::abs(dyaw) < 1e-9) {
    out.x_m += distance * std::cos(s.yaw_rad);
    out.y_m += distance * std::sin(s.yaw_rad);
  } else {
    // Along a circular arc of radius 1/curvature.
    out.x_m += (std::sin(s.yaw_rad + dyaw) - std::sin(s.yaw_rad)) / curvature;
    out.y_m += (std::cos(s.yaw_rad) - std::cos(s.yaw_rad + dyaw)) / curvature;
  }
  out.yaw_rad = std::remainder(s.yaw_rad + dyaw, 2.0 * 3.14159265358979323846);
  return out;
}

}  // namespace cooperrisk::sim
