// The estimators of the detector-model calibration (cooperrisk/agents/detector_model_fit.hpp)
// on synthetic data drawn from known parameters, and the matching of the calibration
// (tests/agents/detector_calibration.hpp) on hand-built boxes.
#include "cooperrisk/agents/detector_model_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "cooperrisk/agents/detector_model.hpp"
#include "detector_calibration.hpp"

namespace cooperrisk::agents {
namespace {

// Points log-uniform in [min, 2000], ranges uniform in [3, 80] m, 30 % occluded.
std::vector<fit::DetectionSample> draw_detections(const DetectionProbabilityConfig& truth,
                                                  std::size_t count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<fit::DetectionSample> out;
  for (std::size_t i = 0; i < count; ++i) {
    fit::DetectionSample s;
    s.points = static_cast<std::uint32_t>(std::exp(std::log(3.0) + u(rng) * std::log(2000.0 / 3.0)));
    s.range_m = 3.0 + 77.0 * u(rng);
    s.occluded = u(rng) < 0.3;
    s.detected = u(rng) < detection_probability(truth, s.points, s.range_m, s.occluded);
    out.push_back(s);
  }
  return out;
}

TEST(DetectorCalibrationTest, LogisticFitRecoversKnownParameters) {
  DetectionProbabilityConfig truth;
  truth.min_points = 3;
  truth.points_at_half = 12.0;
  truth.slope_per_log_points = 2.5;
  truth.range_logit_per_m = 0.02;
  truth.occluded_logit = 0.8;
  truth.max_probability = 0.95;
  const auto samples = draw_detections(truth, 20000, 11);
  fit::DetectionFitOptions options;
  options.min_points = 3;
  const fit::DetectionFit f = fit::fit_detection(samples, options);
  ASSERT_TRUE(f.converged);
  EXPECT_EQ(f.samples, samples.size());
  // Within 4 standard errors of the truth (the errors are the fit's own).
  EXPECT_NEAR(std::log(f.config.points_at_half), std::log(truth.points_at_half),
              4.0 * f.log_points_at_half_se);
  EXPECT_NEAR(f.config.slope_per_log_points, truth.slope_per_log_points, 4.0 * f.slope_se);
  EXPECT_NEAR(f.config.range_logit_per_m, truth.range_logit_per_m, 4.0 * f.range_logit_se);
  EXPECT_NEAR(f.config.occluded_logit, truth.occluded_logit, 4.0 * f.occluded_logit_se);
  EXPECT_NEAR(f.config.max_probability, truth.max_probability, 4.0 * f.max_probability_se);
  // The errors are of the size 20,000 samples give, not vacuous.
  EXPECT_LT(f.slope_se, 0.2);
  EXPECT_LT(f.occluded_logit_se, 0.15);
  EXPECT_GT(f.max_probability_se, 0.0);
  EXPECT_LT(f.max_probability_se, 0.01);
  // The maximum beats the truth's likelihood, by about half a chi-square(5) at most.
  const double ll_truth = fit::detection_log_likelihood(truth, samples);
  EXPECT_GE(f.log_likelihood, ll_truth - 1e-6);
  EXPECT_LT(f.log_likelihood - ll_truth, 10.0);
}

TEST(DetectorCalibrationTest, LogisticFitWithMaxProbabilityOneIsPlainIrls) {
  DetectionProbabilityConfig truth;
  truth.min_points = 1;
  truth.points_at_half = 30.0;
  truth.slope_per_log_points = 1.5;
  truth.range_logit_per_m = 0.0;
  truth.occluded_logit = 0.0;
  truth.max_probability = 1.0;
  const auto samples = draw_detections(truth, 8000, 12);
  fit::DetectionFitOptions options;
  options.min_points = 1;
  options.fit_range = false;
  options.fit_occlusion = false;
  options.fit_max_probability = false;
  const fit::DetectionFit f = fit::fit_detection(samples, options);
  ASSERT_TRUE(f.converged);
  EXPECT_EQ(f.config.max_probability, 1.0);
  EXPECT_EQ(f.config.range_logit_per_m, 0.0);
  EXPECT_NEAR(std::log(f.config.points_at_half), std::log(30.0), 4.0 * f.log_points_at_half_se);
  EXPECT_NEAR(f.config.slope_per_log_points, 1.5, 4.0 * f.slope_se);
  // At the maximum the score vanishes: sum (y - p) = 0 and sum (y - p) ln n = 0.
  double s0 = 0.0;
  double s1 = 0.0;
  for (const auto& s : samples) {
    const double r = (s.detected ? 1.0 : 0.0) -
                     detection_probability(f.config, s.points, s.range_m, s.occluded);
    s0 += r;
    s1 += r * std::log(static_cast<double>(s.points));
  }
  EXPECT_NEAR(s0, 0.0, 1e-4);
  EXPECT_NEAR(s1, 0.0, 1e-3);
}

TEST(DetectorCalibrationTest, AWrongSignTermIsFixedAtZero) {
  // Occluded objects are detected MORE often: the config cannot say that, so the
  // occlusion term is dropped (0) and the rest refitted.
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<fit::DetectionSample> samples;
  for (int i = 0; i < 5000; ++i) {
    fit::DetectionSample s{static_cast<std::uint32_t>(5 + 200 * u(rng)), 20.0, u(rng) < 0.5, false};
    const double z = 2.0 * std::log(s.points / 20.0) + (s.occluded ? 1.0 : 0.0);
    s.detected = u(rng) < 1.0 / (1.0 + std::exp(-z));
    samples.push_back(s);
  }
  fit::DetectionFitOptions options;
  options.fit_range = false;  // one range only: collinear with the intercept
  const fit::DetectionFit f = fit::fit_detection(samples, options);
  ASSERT_TRUE(f.converged);
  EXPECT_EQ(f.config.occluded_logit, 0.0);
  EXPECT_EQ(f.occluded_logit_se, 0.0);
  EXPECT_GT(f.config.slope_per_log_points, 1.0);
}

TEST(DetectorCalibrationTest, TooFewOrOneSidedSamplesDoNotConverge) {
  std::vector<fit::DetectionSample> all_hits(50, {20, 10.0, false, true});
  EXPECT_FALSE(fit::fit_detection(all_hits, {}).converged);
  std::vector<fit::DetectionSample> few(5, {20, 10.0, false, false});
  EXPECT_FALSE(fit::fit_detection(few, {}).converged);
}

TEST(DetectorCalibrationTest, QuadratureFitRecoversKnownSigmas) {
  // sigma^2 = 0.08^2 + (0.004 r)^2 + 0.6^2 / n, x 1.7^2 when occluded; squared normal
  // errors as the samples.
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<fit::ErrorSample> samples;
  for (int i = 0; i < 40000; ++i) {
    fit::ErrorSample s;
    s.points = static_cast<std::uint32_t>(std::exp(std::log(5.0) + u(rng) * std::log(400.0)));
    s.range_m = 3.0 + 77.0 * u(rng);
    s.occluded = u(rng) < 0.25;
    const double var = 0.08 * 0.08 + std::pow(0.004 * s.range_m, 2) + 0.36 / s.points;
    const double e = std::sqrt(var) * (s.occluded ? 1.7 : 1.0) * normal(rng);
    s.squared_error = e * e;
    samples.push_back(s);
  }
  const fit::QuadratureFit f = fit::fit_quadrature(samples, true);
  EXPECT_EQ(f.samples + f.occluded_samples, samples.size());
  EXPECT_NEAR(f.base, 0.08, 4.0 * f.base_se);
  EXPECT_NEAR(f.per_m, 0.004, 4.0 * f.per_m_se);
  EXPECT_NEAR(f.sparsity, 0.6, 4.0 * f.sparsity_se);
  EXPECT_LT(f.sparsity_se, 0.05);
  EXPECT_NEAR(f.occluded_factor, 1.7, 0.06);
  EXPECT_NEAR(fit::quadrature_variance(f, 100, 50.0, false),
              0.08 * 0.08 + 0.04 + 0.0036, 0.1 * (0.08 * 0.08 + 0.04 + 0.0036));
  // Without a range term in the data the fit keeps it at zero or near it, never negative.
  const fit::QuadratureFit no_range = fit::fit_quadrature(samples, false);
  EXPECT_EQ(no_range.per_m, 0.0);
  EXPECT_GE(no_range.base, 0.0);
}

TEST(DetectorCalibrationTest, QuadratureFitDropsANegativeTerm) {
  // The error falls with range (impossible in the model): the range term is 0 and the
  // rest fits the mean.
  std::vector<fit::ErrorSample> samples;
  double mean = 0.0;
  for (int i = 0; i < 200; ++i) {
    const double r = 1.0 + i * 0.4;
    samples.push_back({static_cast<std::uint32_t>(20 + i), r, false, 0.5 - 0.0001 * r * r});
    mean += samples.back().squared_error / 200.0;
  }
  const fit::QuadratureFit f = fit::fit_quadrature(samples, true);
  EXPECT_EQ(f.per_m, 0.0);
  double predicted = 0.0;
  for (const auto& s : samples) predicted += fit::quadrature_variance(f, s.points, s.range_m, false);
  EXPECT_NEAR(predicted / 200.0, mean, 1e-9);
}

TEST(DetectorCalibrationTest, ScoreFitRecoversAKnownCurve) {
  ModelScoreConfig truth;
  truth.points_at_half = 25.0;
  truth.slope_per_log_points = 1.2;
  truth.min = 0.15;
  truth.max = 0.9;
  truth.noise_stddev = 0.04;
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<fit::ScoreSample> samples;
  for (int i = 0; i < 20000; ++i) {
    const auto n = static_cast<std::uint32_t>(std::exp(u(rng) * std::log(3000.0))) + 1U;
    samples.push_back({n, mean_score(truth, n) + truth.noise_stddev * normal(rng)});
  }
  const ModelScoreConfig f = fit::fit_score(samples);
  EXPECT_NEAR(std::log(f.points_at_half), std::log(25.0), 0.05);
  EXPECT_NEAR(f.slope_per_log_points, 1.2, 0.05);
  EXPECT_NEAR(f.min, 0.15, 0.01);
  EXPECT_NEAR(f.max, 0.9, 0.01);
  EXPECT_NEAR(f.noise_stddev, 0.04, 0.002);
}

TEST(DetectorCalibrationTest, MatchingIsGreedyByIouThenDistance) {
  const msg::Box3 a{0.0, 0.0, 0.75, 4.5, 1.8, 1.5, 0.0};
  const msg::Box3 b{6.0, 0.0, 0.75, 4.5, 1.8, 1.5, 0.0};
  const msg::Box3 ped{20.0, 0.0, 0.85, 0.6, 0.6, 1.7, 0.0};
  // d0 overlaps a well; d1 overlaps a a little and b a lot; d2 is 0.8 m from the
  // pedestrian without overlap; d3 matches nothing.
  std::vector<msg::Box3> dets{{0.3, 0.1, 0.75, 4.5, 1.8, 1.5, 0.1},
                              {5.5, 0.0, 0.75, 4.5, 1.8, 1.5, 0.0},
                              {20.8, 0.0, 0.85, 0.6, 0.6, 1.7, 0.0},
                              {40.0, 0.0, 0.75, 4.5, 1.8, 1.5, 0.0}};
  const auto m = calibration::match(dets, {a, b, ped});
  EXPECT_EQ(m, (std::vector<std::int64_t>{0, 1, 2, -1}));
  // One truth, two candidates: the better IoU wins, the other is unmatched.
  const auto one = calibration::match({dets[1], dets[0]}, {a});
  EXPECT_EQ(one, (std::vector<std::int64_t>{-1, 0}));
}

}  // namespace
}  // namespace cooperrisk::agents
