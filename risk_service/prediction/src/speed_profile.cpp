#include "speed_profile.hpp"

#include <algorithm>
#include <cmath>

namespace cooperrisk::prediction::detail {
namespace {

constexpr double kDtS = 0.1;
constexpr int kSubsteps = 5;  // kDtS * kSubsteps = kStepPeriodS
// Within this band around the target the cruise profile holds the speed (no hunting).
constexpr double kSpeedBandMps = 0.3;
// A stop line closer than this (front to line) is treated as reached.
constexpr double kStopReachedM = 0.5;

// Integrates `accel(s, v)` from (0, v0); speed never below 0.
template <class Accel>
SpeedProfile integrate(ProfileKind kind, double v0, Accel accel) {
  SpeedProfile p;
  p.kind = kind;
  p.initial_accel_mps2 = accel(0.0, v0);
  double s = 0.0;
  double v = v0;
  for (int k = 0; k < kFutureSteps; ++k) {
    for (int i = 0; i < kSubsteps; ++i) {
      const double a = accel(s, v);
      const double v_next = std::max(0.0, v + a * kDtS);
      s += 0.5 * (v + v_next) * kDtS;
      v = v_next;
    }
    p.s_m[static_cast<std::size_t>(k)] = s;
    p.v_mps[static_cast<std::size_t>(k)] = v;
  }
  return p;
}

}  // namespace

SpeedProfile keep_profile(double v0_mps) {
  return integrate(ProfileKind::kKeep, v0_mps, [](double, double) { return 0.0; });
}

SpeedProfile cruise_profile(const Route& route, double v0_mps, double target_mps,
                            const SpeedProfileConfig& c) {
  return integrate(ProfileKind::kCruise, v0_mps, [&](double s, double v) {
    const double limit = std::min(
        target_mps, route.curve_speed_envelope(s, c.lateral_accel_mps2, c.comfortable_decel_mps2));
    if (v < limit - kSpeedBandMps) return c.accel_mps2;
    if (v > limit + kSpeedBandMps) return -c.comfortable_decel_mps2;
    return 0.0;
  });
}

SpeedProfile stop_profile(const Route& route, double v0_mps, double half_length_m,
                          const SpeedProfileConfig& c) {
  const double horizon = kFutureSteps * kStepPeriodS;
  double decel = c.comfortable_decel_mps2;
  if (const auto stop = route.stop_line_s_m()) {
    const double gap = *stop - half_length_m;
    const bool within_horizon = gap <= v0_mps * horizon;
    if (gap > kStopReachedM && within_horizon) {
      const double needed = v0_mps * v0_mps / (2.0 * gap);
      if (needed <= c.max_decel_mps2) decel = needed;
    } else if (gap > -kStopReachedM && gap <= kStopReachedM) {
      decel = c.max_decel_mps2;  // at the line: stop now
    }
  }
  return integrate(ProfileKind::kStop, v0_mps,
                   [decel](double, double v) { return v > 0.0 ? -decel : 0.0; });
}

}  // namespace cooperrisk::prediction::detail
