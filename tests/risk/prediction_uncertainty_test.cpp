// Sigma models: the fit recovers known parameters, rotation into (sigma_x, sigma_y, rho),
// and the track covariance moved at constant velocity.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "cooperrisk/prediction/motion_uncertainty.hpp"

namespace cooperrisk::prediction {
namespace {

const std::vector<double> kTimes = {0.5, 1.0, 1.5, 2.0, 2.5, 3.0};

std::vector<double> sample(const SigmaModel& m) {
  std::vector<double> out;
  for (const double t : kTimes) out.push_back(m.at(t));
  return out;
}

TEST(SigmaModelTest, FitRecoversTheModelThatMadeTheData) {
  for (const SigmaModel truth : {SigmaModel{0.2, 0.3, 0.8}, SigmaModel{0.0, 0.1, 0.5},
                                 SigmaModel{0.4, 0.0, 0.0}, SigmaModel{0.1, 0.6, 0.0}}) {
    const SigmaModel fit = fit_sigma_model(kTimes, sample(truth));
    EXPECT_NEAR(fit.s0_m, truth.s0_m, 1e-6);
    EXPECT_NEAR(fit.v_mps, truth.v_mps, 1e-6);
    EXPECT_NEAR(fit.a_mps2, truth.a_mps2, 1e-6);
  }
}

TEST(SigmaModelTest, FitNeverReturnsNegativeTermsAndIgnoresEmptyBins) {
  // Decreasing data would want a negative growth term.
  const SigmaModel fit = fit_sigma_model(kTimes, std::vector<double>{1.0, 0.9, 0.8, 0.7, 0.6, 0.0});
  EXPECT_GE(fit.s0_m, 0.0);
  EXPECT_GE(fit.v_mps, 0.0);
  EXPECT_GE(fit.a_mps2, 0.0);
  EXPECT_GT(fit.s0_m, 0.5);
  const SigmaModel none = fit_sigma_model(kTimes, std::vector<double>(6, 0.0));
  EXPECT_EQ(none.at(2.0), kMinSigmaM);
}

TEST(SigmaModelTest, RotationOfAlongAndCrossTrack) {
  const PlanarSigma east = rotate_sigma(2.0, 0.5, 0.0);
  EXPECT_NEAR(east.sigma_x_m, 2.0, 1e-12);
  EXPECT_NEAR(east.sigma_y_m, 0.5, 1e-12);
  EXPECT_NEAR(east.rho, 0.0, 1e-12);
  const PlanarSigma north = rotate_sigma(2.0, 0.5, std::numbers::pi / 2);
  EXPECT_NEAR(north.sigma_x_m, 0.5, 1e-12);
  EXPECT_NEAR(north.sigma_y_m, 2.0, 1e-12);
  const PlanarSigma diagonal = rotate_sigma(2.0, 0.5, std::numbers::pi / 4);
  EXPECT_NEAR(diagonal.sigma_x_m, diagonal.sigma_y_m, 1e-12);
  EXPECT_NEAR(diagonal.rho, (4.0 - 0.25) / (4.0 + 0.25), 1e-12);
}

TEST(SigmaModelTest, TrackCovarianceIsAddedAndPropagated) {
  const MotionUncertainty none{};  // floor only
  std::array<double, 16> p{};
  p[0] = 0.25;   // var x
  p[5] = 0.25;   // var y
  p[10] = 1.0;   // var vx
  p[15] = 0.04;  // var vy
  const PlanarSigma s = step_sigma(none, 2.0, 0.0, p);
  EXPECT_NEAR(s.sigma_x_m, std::sqrt(kMinSigmaM * kMinSigmaM + 0.25 + 4.0 * 1.0), 1e-12);
  EXPECT_NEAR(s.sigma_y_m, std::sqrt(kMinSigmaM * kMinSigmaM + 0.25 + 4.0 * 0.04), 1e-12);
  std::array<double, 16> bad{};
  bad[0] = -5.0;  // not a covariance: ignored
  EXPECT_NEAR(step_sigma(none, 1.0, 0.0, bad).sigma_x_m, kMinSigmaM, 1e-12);
}

}  // namespace
}  // namespace cooperrisk::prediction
