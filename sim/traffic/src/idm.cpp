#include "cooperrisk/sim/idm.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cooperrisk::sim {

double desired_gap_m(const IdmParams& p, double speed_mps, double approach_rate_mps) {
  const double v = std::max(0.0, speed_mps);
  const double dynamic =
      v * p.time_headway_s +
      v * approach_rate_mps / (2.0 * std::sqrt(p.max_accel_mps2 * p.comfort_decel_mps2));
  // max(0, .): a fast-receding leader must not pull s* below the standstill gap.
  return p.min_gap_m + std::max(0.0, dynamic);
}

double idm_acceleration(const IdmParams& p, double speed_mps, std::optional<Leader> leader) {
  const double v = std::max(0.0, speed_mps);
  double a = p.max_accel_mps2 * (1.0 - std::pow(v / p.desired_speed_mps, p.accel_exponent));
  if (leader) {
    // The interaction term (s*/s)^2 diverges as s -> 0; overlap has no meaning.
    if (!(leader->gap_m > 0.0)) return -kMaxBrakingMps2;
    const double ratio = desired_gap_m(p, v, v - leader->speed_mps) / leader->gap_m;
    a -= p.max_accel_mps2 * ratio * ratio;
  }
  return std::max(a, -kMaxBrakingMps2);
}

double curve_speed_limit_mps(double radius_m, double lateral_accel_mps2) {
  if (!(radius_m > 0.0) || std::isinf(radius_m)) {
    return std::numeric_limits<double>::infinity();
  }
  if (!(lateral_accel_mps2 > 0.0)) return 0.0;
  return std::sqrt(lateral_accel_mps2 * radius_m);
}

IdmParams sample_driver(const DriverSpread& s, std::mt19937_64& rng) {
  std::normal_distribution<double> factor_dist(1.0, s.desired_speed_rel_stddev);
  const double factor =
      std::clamp(factor_dist(rng), s.desired_speed_min_factor, s.desired_speed_max_factor);
  auto uniform = [&rng](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  IdmParams p = s.nominal;  // s0 and exponent shared by every driver
  p.desired_speed_mps = s.nominal.desired_speed_mps * factor;
  p.time_headway_s = uniform(s.time_headway_min_s, s.time_headway_max_s);
  p.max_accel_mps2 = uniform(s.max_accel_min_mps2, s.max_accel_max_mps2);
  p.comfort_decel_mps2 = uniform(s.comfort_decel_min_mps2, s.comfort_decel_max_mps2);
  return p;
}

double imperfect_acceleration(double a_mps2, const IdmParams& p, double sigma,
                              std::mt19937_64& rng) {
  // Draw before branching so the stream stays aligned across traffic states.
  const double u = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
  if (a_mps2 <= 0.0) return a_mps2;
  return a_mps2 - std::clamp(sigma, 0.0, 1.0) * p.max_accel_mps2 * u;
}

}  // namespace cooperrisk::sim
