#pragma once
// Fitting the detector error model (detector_model_config.hpp) to the matches of a
// real detector: the estimators of the calibration procedure in
// agents/perception_model/README.md. Pure functions on plain samples; the sampling
// (scans, PCL detections, matching) lives in tests/agents/detector_calibration.*.
//
// Notation as in the config: n = LiDAR points on the object, r = horizontal range of
// its centre from the sensor [m], occ = occlusion flag.
//
// Threading: pure functions.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "cooperrisk/agents/detector_model_config.hpp"

namespace cooperrisk::agents::fit {

/// One real object: was it detected?
struct DetectionSample {
  std::uint32_t points = 0;
  double range_m = 0.0;
  bool occluded = false;
  bool detected = false;
};

/// The detection curve fitted by maximum likelihood.
struct DetectionFit {
  /// points_at_half, slope_per_log_points, range_logit_per_m, occluded_logit and
  /// max_probability fitted; min_points as given; detect_all false.
  DetectionProbabilityConfig config;
  /// Standard errors (inverse Fisher information at the optimum, delta method for
  /// ln points_at_half; max_probability from the profile likelihood's curvature).
  /// 0 for a term fixed at 0 (range or occlusion, see below) or a probability at 1.
  double log_points_at_half_se = 0.0;
  double slope_se = 0.0;
  double range_logit_se = 0.0;
  double occluded_logit_se = 0.0;
  double max_probability_se = 0.0;
  /// Log-likelihood of the samples used at the optimum.
  double log_likelihood = 0.0;
  /// Samples used (points >= min_points) and how many of them were detected.
  std::size_t samples = 0;
  std::size_t detected = 0;
  bool converged = false;
};

/// Which terms of the logit to fit. A term whose unconstrained estimate comes out with
/// the sign the config forbids (a detector that finds occluded objects more easily)
/// is fixed at 0 and the rest refitted.
struct DetectionFitOptions {
  std::uint32_t min_points = 3;
  bool fit_range = true;
  bool fit_occlusion = true;
  /// Fit max_probability (profile likelihood over [0.5, 1]); false: fixed at 1.
  bool fit_max_probability = true;
};

/// Logistic regression of detected on ln n, r and occ over the samples with
/// points >= min_points, with the model of DetectionProbabilityConfig:
///   p = m * logistic(b0 + b1 ln n - b2 r - b3 occ),  slope = b1, n50 = exp(-b0 / b1).
/// For a fixed m this is Fisher scoring (IRLS when m = 1); m is profiled by golden
/// section. Fewer than 10 samples, or no hit or no miss: converged = false.
[[nodiscard]] DetectionFit fit_detection(std::span<const DetectionSample> samples,
                                         const DetectionFitOptions& options = {});

/// Log-likelihood of `samples` (those with points >= config.min_points) under
/// detection_probability(config, ...). Probabilities are clamped to [1e-12, 1 - 1e-12].
[[nodiscard]] double detection_log_likelihood(const DetectionProbabilityConfig& config,
                                              std::span<const DetectionSample> samples);

/// One matched detection's error (a squared error, or any non-negative value whose
/// mean is the variance to model).
struct ErrorSample {
  std::uint32_t points = 0;
  double range_m = 0.0;
  bool occluded = false;
  double squared_error = 0.0;
};

/// sigma^2 = base^2 + (per_m r)^2 + sparsity^2 / n, times factor^2 when occluded (the
/// BoxNoiseConfig shape).
struct QuadratureFit {
  double base = 0.0;
  double per_m = 0.0;
  double sparsity = 0.0;
  /// Standard errors of base, per_m, sparsity (heteroscedasticity-robust HC0 errors of
  /// the squared coefficients, delta method; 0 for a coefficient fixed at 0).
  double base_se = 0.0;
  double per_m_se = 0.0;
  double sparsity_se = 0.0;
  /// sqrt(sum of occluded squared errors / sum of their unoccluded predictions),
  /// at least 1; 1 when there is no occluded sample.
  double occluded_factor = 1.0;
  std::size_t samples = 0;
  std::size_t occluded_samples = 0;
};

/// Least squares of the squared errors of the UNOCCLUDED samples on 1, r^2 (if
/// with_range) and 1/n, with non-negative coefficients (the best of all subsets of
/// the terms whose unconstrained fit is non-negative); then the occlusion factor from
/// the occluded samples.
[[nodiscard]] QuadratureFit fit_quadrature(std::span<const ErrorSample> samples, bool with_range);

/// The model's predicted variance for a sample under `fit`.
[[nodiscard]] double quadrature_variance(const QuadratureFit& fit, std::uint32_t points,
                                         double range_m, bool occluded);

/// One matched detection's confidence score.
struct ScoreSample {
  std::uint32_t points = 0;
  double score = 0.0;
};

/// Least squares of score on min + (max - min) logistic(slope ln(n / n50)) (the
/// ModelScoreConfig shape): a coarse-to-fine grid over ln n50 in [0, 7] and slope in
/// [0.1, 5], min and max by linear least squares at each node, clamped to
/// 0 <= min <= max <= 1; noise_stddev = the residual RMS.
[[nodiscard]] ModelScoreConfig fit_score(std::span<const ScoreSample> samples);

}  // namespace cooperrisk::agents::fit
