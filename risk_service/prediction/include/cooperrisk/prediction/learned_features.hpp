#pragma once
// The inputs and outputs of the learned predictors (lstm, cooperrisk,
// cooperrisk_marginal), shared by the Eigen inference and the libtorch trainer so both
// see exactly the same numbers (docs/models.md, "Features").
//
// Agent frame: origin at the object's current box centre, x along its motion heading
// (velocity direction above 0.5 m/s, else the box yaw; as cv), y to its left. Every
// history step (the last kHistorySteps states, oldest first; missing older states are
// zero with valid = 0) becomes kStepFeatures numbers in that frame:
//   0-1 x, y / kPositionScale       2-3 cos, sin of (yaw - heading)
//   4-5 vx, vy / kVelocityScale     6-7 ax, ay / kAccelerationScale (velocity difference
//                                       to the previous valid state / dt; 0 for the first)
//   8   length / kSizeScale         9 width / kSizeScale
//   10  is pedestrian               11 is cyclist            12 valid (1 / 0)
// The scene features of an object (its pose in the ego frame, for the attention
// positions of the transformer): x, y / kScenePositionScale, cos, sin of heading.
//
// Outputs: per future step (0.5 ... 3.0 s) a bivariate Gaussian in the agent frame:
// mean [m], log sigmas clipped to [kLogSigmaMin, kLogSigmaMax] and correlation clipped
// to +-kRhoMax (REFERENCE.md section 9). to_ego_mode() turns it into a msg mode.
//
// Threading: pure functions.

#include <array>
#include <vector>

#include "cooperrisk/msg/fused_objects.hpp"
#include "cooperrisk/msg/prediction_set.hpp"
#include "cooperrisk/prediction/predictor.hpp"

namespace cooperrisk::prediction::learned {

inline constexpr int kHistorySteps = 5;
inline constexpr int kStepFeatures = 13;
inline constexpr int kSceneFeatures = 4;
/// Per future step: mu_x, mu_y, log sigma_x, log sigma_y, rho (agent frame).
inline constexpr int kGaussianParams = 5;
inline constexpr float kPositionScale = 10.0F;
inline constexpr float kVelocityScale = 10.0F;
inline constexpr float kAccelerationScale = 5.0F;
inline constexpr float kSizeScale = 5.0F;
inline constexpr float kScenePositionScale = 50.0F;
/// Network mean outputs are in units of this many metres.
inline constexpr float kOutputScale = 10.0F;
inline constexpr float kLogSigmaMin = -1.609F;
inline constexpr float kLogSigmaMax = 5.0F;
inline constexpr float kRhoMax = 0.5F;
inline constexpr double kMinSpeedForHeadingMps = 0.5;
/// A predicted step's heading is the direction of travel from the previous mean where
/// the travel exceeds this, else the previous heading [m].
inline constexpr double kMinTravelForHeadingM = 0.25;

/// An object's agent frame in its ego frame.
struct AgentFrame {
  double x_m = 0.0;
  double y_m = 0.0;
  double heading_rad = 0.0;
};

[[nodiscard]] AgentFrame agent_frame(const msg::TrackedObject& object);

/// The history features, kHistorySteps rows of kStepFeatures, row-major.
[[nodiscard]] std::array<float, kHistorySteps * kStepFeatures> history_features(
    const msg::TrackedObject& object, const AgentFrame& frame);

/// The scene features (ego-frame pose), kSceneFeatures values.
[[nodiscard]] std::array<float, kSceneFeatures> scene_features(const AgentFrame& frame);

/// A point in the ego frame expressed in `frame` [m].
[[nodiscard]] std::array<double, 2> to_agent(const AgentFrame& frame, double x_m, double y_m);

/// One predicted step, agent frame, clipped.
struct GaussianStep {
  double mu_x_m = 0.0;
  double mu_y_m = 0.0;
  double log_sigma_x = 0.0;
  double log_sigma_y = 0.0;
  double rho = 0.0;
};

/// The network's raw outputs of one step (kGaussianParams values) scaled and clipped.
[[nodiscard]] GaussianStep decode_step(const float* raw);

/// A mode in the ego frame: means rotated back, the covariance rotated (sigma_x,
/// sigma_y, rho of the ego axes), heading = direction of travel between consecutive
/// means (held below kMinTravelForHeadingM of travel), speed = travel / step period.
[[nodiscard]] msg::PredictedMode to_ego_mode(const std::array<GaussianStep, kFutureSteps>& steps,
                                             const AgentFrame& frame, double weight);

}  // namespace cooperrisk::prediction::learned
