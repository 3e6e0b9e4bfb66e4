#pragma once
// Internal: speed profiles along a route, integrated at 0.1 s and sampled at the
// future steps.

#include <array>
#include <optional>

#include "cooperrisk/prediction/map_predictor.hpp"
#include "route.hpp"

namespace cooperrisk::prediction::detail {

enum class ProfileKind { kKeep, kCruise, kStop };

struct SpeedProfile {
  ProfileKind kind = ProfileKind::kKeep;
  /// Acceleration at t = 0 [m/s^2] (compared with the observed one).
  double initial_accel_mps2 = 0.0;
  /// Arc length along the route and speed at every future step.
  std::array<double, kFutureSteps> s_m{};
  std::array<double, kFutureSteps> v_mps{};
};

/// Constant speed.
[[nodiscard]] SpeedProfile keep_profile(double v0_mps);

/// Towards `target_mps` at accel, braking (comfortable decel) for the curves ahead.
[[nodiscard]] SpeedProfile cruise_profile(const Route& route, double v0_mps, double target_mps,
                                          const SpeedProfileConfig& config);

/// A constant-deceleration stop with the front (`half_length_m` ahead of the centre) at
/// the route's stop line when it is reachable within the horizon at <= max_decel;
/// otherwise a comfortable stop.
[[nodiscard]] SpeedProfile stop_profile(const Route& route, double v0_mps, double half_length_m,
                                        const SpeedProfileConfig& config);

}  // namespace cooperrisk::prediction::detail
