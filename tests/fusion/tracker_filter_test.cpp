// MotionFilter against truth: the CV filter converges to the true velocity on a noiseless
// line; on noisy measurements of a target that follows the filter's own white-noise
// acceleration model the velocity error shrinks and the NEES averaged over Monte Carlo
// runs is the state dimension (4); the CTRV filter follows a constant turn and finds its
// yaw rate; a measured heading 180 deg off is flipped.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <random>

#include "cooperrisk/fusion/motion_filter.hpp"
#include "cooperrisk/fusion/state_history.hpp"

namespace cooperrisk::fusion {
namespace {

constexpr std::int64_t kTickNs = 100'000'000;  // 10 Hz
constexpr double kDt = 0.1;
constexpr double kPi = std::numbers::pi;

TrackInput measurement(double x, double y, double yaw) {
  TrackInput m;
  m.object_class = msg::ObjectClass::kCar;
  m.score = 0.9F;
  m.box = msg::Box3{x, y, 0.8, 4.5, 1.8, 1.6, yaw};
  return m;
}

TEST(TrackerFilterTest, CvConvergesToTrueVelocityOnNoiselessLine) {
  const double vx = 5.0;
  const double vy = 2.0;
  const double yaw = std::atan2(vy, vx);
  const TrackerConfig config;
  MotionFilter f(config, measurement(10.0, -3.0, yaw), 0);
  for (int k = 1; k <= 50; ++k) {
    const double t = k * kDt;
    f.predict(k * kTickNs);
    (void)f.update(measurement(10.0 + vx * t, -3.0 + vy * t, yaw));
  }
  EXPECT_NEAR(f.vx_mps(), vx, 0.02);
  EXPECT_NEAR(f.vy_mps(), vy, 0.02);
  EXPECT_NEAR(f.x_m(), 10.0 + vx * 5.0, 0.01);
  EXPECT_NEAR(f.yaw_rad(), yaw, 1e-6);
  EXPECT_NEAR(f.yaw_rate_radps(), 0.0, 1e-6);
}

// Truth that follows the CV filter's model exactly: per axis (p, v) += F + w with
// w ~ N(0, q [[dt^3/3, dt^2/2], [dt^2/2, dt]]), initial velocity from the filter's prior.
struct AxisTruth {
  double p = 0.0;
  double v = 0.0;
};

void step(AxisTruth& a, double q, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  const double l11 = std::sqrt(q * kDt * kDt * kDt / 3.0);
  const double l21 = q * kDt * kDt / 2.0 / l11;
  const double l22 = std::sqrt(q * kDt - l21 * l21);
  const double n1 = n(rng);
  const double n2 = n(rng);
  a.p += a.v * kDt + l11 * n1;
  a.v += l21 * n1 + l22 * n2;
}

TEST(TrackerFilterTest, CvNeesIsConsistentAndVelocityErrorShrinks) {
  TrackerConfig config;
  config.measurement_noise.position_m = 0.5;
  const double sigma = config.measurement_noise.position_m;
  const double q = config.process_noise.accel_psd_m2ps3;
  constexpr int kRuns = 300;
  constexpr int kSteps = 60;
  std::vector<double> nees_sum(kSteps + 1, 0.0);
  std::vector<double> vel_sq_sum(kSteps + 1, 0.0);
  std::mt19937_64 rng(12345);
  std::normal_distribution<double> meas_noise(0.0, sigma);
  std::normal_distribution<double> prior_v(0.0, config.initial_speed_stddev_mps);
  for (int run = 0; run < kRuns; ++run) {
    AxisTruth ax{0.0, prior_v(rng)};
    AxisTruth ay{0.0, prior_v(rng)};
    MotionFilter f(config, measurement(ax.p + meas_noise(rng), ay.p + meas_noise(rng), 0.0), 0);
    for (int k = 1; k <= kSteps; ++k) {
      step(ax, q, rng);
      step(ay, q, rng);
      f.predict(k * kTickNs);
      (void)f.update(measurement(ax.p + meas_noise(rng), ay.p + meas_noise(rng), 0.0));
      const Eigen::Vector4d e(f.x_m() - ax.p, f.y_m() - ay.p, f.vx_mps() - ax.v, f.vy_mps() - ay.v);
      const auto c = f.covariance();
      const Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>> p(c.data());
      nees_sum[k] += e.dot(p.ldlt().solve(e));
      vel_sq_sum[k] += e(2) * e(2) + e(3) * e(3);
    }
  }
  double total = 0.0;
  for (int k = 1; k <= kSteps; ++k) {
    const double mean = nees_sum[k] / kRuns;
    total += mean;
    // 300 runs: the mean of chi2(4) has a std dev of sqrt(8 / 300) = 0.16.
    EXPECT_NEAR(mean, 4.0, 0.65) << "step " << k;
  }
  EXPECT_NEAR(total / kSteps, 4.0, 0.25);
  const double rms_early = std::sqrt(vel_sq_sum[2] / kRuns);
  const double rms_late = std::sqrt(vel_sq_sum[kSteps] / kRuns);
  EXPECT_LT(rms_late, 0.3 * rms_early) << rms_early << " -> " << rms_late;
}

TEST(TrackerFilterTest, CvVelocityErrorShrinksOnTrulyConstantVelocity) {
  TrackerConfig config;
  std::mt19937_64 rng(99);
  std::normal_distribution<double> noise(0.0, 0.3);
  double early = 0.0;
  double late = 0.0;
  for (int run = 0; run < 100; ++run) {
    MotionFilter f(config, measurement(noise(rng), noise(rng), 0.0), 0);
    for (int k = 1; k <= 40; ++k) {
      const double t = k * kDt;
      f.predict(k * kTickNs);
      (void)f.update(measurement(12.0 * t + noise(rng), noise(rng), 0.0));
      const double e2 = std::pow(f.vx_mps() - 12.0, 2) + std::pow(f.vy_mps(), 2);
      if (k == 3) early += e2;
      if (k == 40) late += e2;
    }
  }
  EXPECT_LT(std::sqrt(late / 100), 0.25 * std::sqrt(early / 100));
  EXPECT_LT(std::sqrt(late / 100), 1.0);
}

TEST(TrackerFilterTest, CtrvFollowsConstantTurnAndEstimatesYawRate) {
  TrackerConfig config;
  config.motion_model = MotionModel::kCtrv;
  const double radius = 20.0;
  const double speed = 8.0;
  const double omega = speed / radius;  // 0.4 rad/s, left turn
  const auto truth = [&](double t) {
    const double phi = omega * t;  // heading; starts along +x at (0, -radius)
    return std::array<double, 3>{radius * std::sin(phi), -radius * std::cos(phi), phi};
  };
  std::mt19937_64 rng(5);
  std::normal_distribution<double> pos(0.0, 0.1);
  std::normal_distribution<double> head(0.0, 0.01);
  auto s0 = truth(0.0);
  MotionFilter f(config, measurement(s0[0], s0[1], s0[2]), 0);
  double late_rate_sum = 0.0;
  for (int k = 1; k <= 60; ++k) {
    const auto s = truth(k * kDt);
    f.predict(k * kTickNs);
    (void)f.update(measurement(s[0] + pos(rng), s[1] + pos(rng), s[2] + head(rng)));
    // Each estimate carries the heading noise differentiated; their mean is the rate.
    if (k > 20) {
      EXPECT_NEAR(f.yaw_rate_radps(), omega, 0.1) << "tick " << k;
    }
    if (k > 40) late_rate_sum += f.yaw_rate_radps();
  }
  const auto s = truth(6.0);
  EXPECT_NEAR(late_rate_sum / 20.0, omega, 0.02);
  EXPECT_NEAR(std::hypot(f.vx_mps(), f.vy_mps()), speed, 0.3);
  EXPECT_NEAR(f.x_m(), s[0], 0.2);
  EXPECT_NEAR(f.y_m(), s[1], 0.2);
  EXPECT_NEAR(wrap_angle(f.yaw_rad() - s[2]), 0.0, 0.03);
  // One step ahead the arc, not the tangent: the prediction stays on the circle.
  f.predict(61 * kTickNs);
  const auto next = truth(6.1);
  EXPECT_NEAR(f.x_m(), next[0], 0.2);
  EXPECT_NEAR(f.y_m(), next[1], 0.2);
}

TEST(TrackerFilterTest, MeasuredHeadingOppositeIsFlipped) {
  for (const MotionModel model : {MotionModel::kCv, MotionModel::kCtrv}) {
    TrackerConfig config;
    config.motion_model = model;
    MotionFilter f(config, measurement(0.0, 0.0, 0.2), 0);
    f.predict(kTickNs);
    EXPECT_TRUE(f.update(measurement(0.0, 0.0, 0.2 + kPi + 0.02)));
    EXPECT_NEAR(f.yaw_rad(), 0.2, 0.03);
    f.predict(2 * kTickNs);
    EXPECT_FALSE(f.update(measurement(0.0, 0.0, 0.21)));
  }
}

TEST(TrackerFilterTest, MeasuredVelocityIsUsed) {
  for (const MotionModel model : {MotionModel::kCv, MotionModel::kCtrv}) {
    TrackerConfig config;
    config.motion_model = model;
    TrackInput first = measurement(0.0, 0.0, kPi / 2);
    first.has_velocity = true;
    first.vx_mps = 0.0;
    first.vy_mps = 6.0;
    MotionFilter f(config, first, 0);
    EXPECT_NEAR(f.vy_mps(), 6.0, 1e-9);
    TrackInput second = measurement(0.0, 0.6, kPi / 2);
    second.has_velocity = true;
    second.vy_mps = 6.0;
    f.predict(kTickNs);
    (void)f.update(second);
    EXPECT_NEAR(f.vy_mps(), 6.0, 0.05);
    EXPECT_NEAR(f.vx_mps(), 0.0, 0.05);
  }
}

TEST(TrackerFilterTest, CtrvBornBackwardsTurnsAround) {
  TrackerConfig config;
  config.motion_model = MotionModel::kCtrv;
  // Box fitting gives the heading backwards every time; the target moves along +x.
  MotionFilter f(config, measurement(0.0, 0.0, kPi), 0);
  for (int k = 1; k <= 20; ++k) {
    f.predict(k * kTickNs);
    (void)f.update(measurement(10.0 * k * kDt, 0.0, kPi));
  }
  EXPECT_NEAR(wrap_angle(f.yaw_rad()), 0.0, 0.05);
  EXPECT_NEAR(f.vx_mps(), 10.0, 0.5);
}

TEST(TrackerFilterTest, PredictToOlderStampChangesNothing) {
  const TrackerConfig config;
  MotionFilter f(config, measurement(1.0, 2.0, 0.0), 5 * kTickNs);
  const auto before = f.covariance();
  f.predict(4 * kTickNs);
  EXPECT_EQ(f.stamp_ns(), 5 * kTickNs);
  EXPECT_EQ(f.covariance(), before);
}

}  // namespace
}  // namespace cooperrisk::fusion
