#pragma once
// Kinematic bicycle model (reference point: the rear axle), used by the world to move a
// CAV along its plan in closed loop. Pure function; SI units; yaw CCW from +x.

namespace cooperrisk::sim {

struct BicycleState {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
  double speed_mps = 0.0;
};

/// Integrates `dt_s` [s] with constant acceleration [m/s^2] and front-wheel steering
/// angle [rad] (exact arcs for constant steer; speed clamped at >= 0, stopping exactly
/// when it reaches 0): yaw rate = v tan(steer) / wheelbase.
[[nodiscard]] BicycleState step_bicycle(const BicycleState& s, double accel_mps2, double steer_rad,
                                        double wheelbase_m, double dt_s);

}  // namespace cooperrisk::sim
