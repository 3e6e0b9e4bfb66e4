#pragma once
// Shared oracles of the risk tests: brute-force Monte Carlo over a participant's
// Gaussian position through the deterministic field (Eq. 4), independent of the
// expectation code under test.
#include <cmath>
#include <cstdint>
#include <random>

#include "cooperrisk/core/random.hpp"
#include "cooperrisk/risk/risk_field.hpp"

namespace cooperrisk::risk::test {

struct MonteCarlo {
  double mean = 0.0;
  double standard_error = 0.0;
};

// E[V] by sampling the position N(mean, cov) with the Cholesky factor; antithetic pairs
// (z, -z) halve the variance of the smooth part at no cost in bias.
inline MonteCarlo monte_carlo(const RiskField& field, const EgoState& ego,
                              const GaussianParticipant& p, int pairs, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const double l11 = std::sqrt(p.var_x_m2);
  const double l21 = p.cov_xy_m2 / l11;
  const double l22 = std::sqrt(p.var_y_m2 - l21 * l21);
  double sum = 0.0;
  double sum2 = 0.0;
  for (int i = 0; i < pairs; ++i) {
    const double u = random::standard_normal(rng);
    const double v = random::standard_normal(rng);
    const double dx = l11 * u;
    const double dy = l21 * u + l22 * v;
    const ParticipantState plus{p.x_m + dx, p.y_m + dy, p.heading_rad, p.speed_mps, p.mass_kg};
    const ParticipantState minus{p.x_m - dx, p.y_m - dy, p.heading_rad, p.speed_mps, p.mass_kg};
    const double pair_mean = 0.5 * (field.value(ego, plus) + field.value(ego, minus));
    sum += pair_mean;
    sum2 += pair_mean * pair_mean;
  }
  const double mean = sum / pairs;
  const double variance = std::max(sum2 / pairs - mean * mean, 0.0);
  return {mean, std::sqrt(variance / pairs)};
}

}  // namespace cooperrisk::risk::test
