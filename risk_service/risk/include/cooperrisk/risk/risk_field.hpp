#pragma once
// The risk field of paper Eq. 4-9 between the ego (A) and one traffic participant (B),
// and its expectation over a Gaussian participant position:
//
//   V = (c0 dv^2 + c1) / sqrt(c2 (ds / e^{c3 dv})^2 + c4 dl^2 + eps^2)          (Eq. 4)
//   dv = k sqrt(vA^2 + vB^2 - 2 vA vB cos(phi - phi0)),  k = mA/(mA+mB) (paper)  (Eq. 5)
//   (ds, dl) = R(phi)^T (x, y) - R(phi0)^T (x0, y0)                      (Eq. 6-9)
//
// with R(phi)^T = [cos sin; -sin cos] (the matrix of Eq. 8). eps is our softening
// (the paper's V is infinite at the source). All positions, headings and velocities are
// in one frame (the ego frame of the predictions); headings are yaw about +z from +x.
// Pure functions of their arguments; a RiskField is immutable and thread-safe.

#include <array>

#include "cooperrisk/msg/geometry.hpp"
#include "cooperrisk/risk/risk_config.hpp"

namespace cooperrisk::risk {

/// The ego's (hypothetical) state where the risk is evaluated.
struct EgoState {
  double x_m = 0.0;
  double y_m = 0.0;
  double heading_rad = 0.0;
  double speed_mps = 0.0;
};

/// A participant with a known position (the deterministic field, Eq. 4).
struct ParticipantState {
  double x_m = 0.0;
  double y_m = 0.0;
  double heading_rad = 0.0;
  double speed_mps = 0.0;
  double mass_kg = 1500.0;
};

/// A participant whose position is N(mean, covariance); heading, speed and mass are
/// taken as known (the predictor gives one heading and speed per mode step).
struct GaussianParticipant {
  double x_m = 0.0;  ///< mean
  double y_m = 0.0;
  double var_x_m2 = 0.0;  ///< covariance, positive definite
  double cov_xy_m2 = 0.0;
  double var_y_m2 = 0.0;
  double heading_rad = 0.0;
  double speed_mps = 0.0;
  double mass_kg = 1500.0;
};

/// The Gaussian of one predicted step: var = sigma^2, cov_xy = rho sigma_x sigma_y.
[[nodiscard]] GaussianParticipant gaussian_from_sigmas(double x_m, double y_m, double sigma_x_m,
                                                       double sigma_y_m, double rho,
                                                       double heading_rad, double speed_mps,
                                                       double mass_kg);

/// A risk value and its gradient with respect to the ego state.
struct RiskGradient {
  double value = 0.0;
  double d_x = 0.0;        ///< dV/dx [1/m]
  double d_y = 0.0;        ///< dV/dy [1/m]
  double d_heading = 0.0;  ///< dV/dphi [1/rad]
  double d_speed = 0.0;    ///< dV/dv [s/m]
};

/// The exposure offsets of Eq. 6-9 (or the object-frame form) [m].
struct ExposureOffset {
  double ds_m = 0.0;
  double dl_m = 0.0;
};

/// The mass of a class from `masses`; kUnknown (and anything unlisted) is a car.
[[nodiscard]] double mass_for_class(const MassConfig& masses, msg::ObjectClass object_class);

class RiskField {
 public:
  /// Throws std::invalid_argument with validate()'s message for a bad config.
  explicit RiskField(const RiskFieldConfig& config);

  [[nodiscard]] const RiskFieldConfig& config() const { return config_; }

  /// Eq. 5 (or the ego's own Delta-v), >= 0 [m/s].
  [[nodiscard]] double severity_delta_v(const EgoState& ego, double participant_heading_rad,
                                        double participant_speed_mps,
                                        double participant_mass_kg) const;
  /// Eq. 6-9 (or the object-frame form).
  [[nodiscard]] ExposureOffset exposure(const EgoState& ego, const ParticipantState& p) const;
  /// Eq. 4 with the softening: the risk of a participant at a known position.
  [[nodiscard]] double value(const EgoState& ego, const ParticipantState& p) const;

  /// E[V] over the participant's Gaussian position, by config().expectation.
  [[nodiscard]] double expected_value(const EgoState& ego, const GaussianParticipant& p) const;
  /// E[V] and its gradient with respect to (x, y, heading, speed) of the ego.
  [[nodiscard]] RiskGradient expected_value_and_gradient(const EgoState& ego,
                                                         const GaussianParticipant& p) const;

  /// Gauss-Legendre rule on theta in [0, pi/2] of the exact method, stored as the
  /// substituted variable t = tan(theta) and weight * dt/dtheta (= weight (1 + t^2)).
  struct QuadratureRule {
    std::array<double, 256> tangents{};
    std::array<double, 256> weights{};
    int size = 0;
  };
  [[nodiscard]] const QuadratureRule& quadrature_rule() const { return rule_; }

 private:
  RiskFieldConfig config_;
  QuadratureRule rule_;
};

}  // namespace cooperrisk::risk
