#pragma once
// The per-(ego, participant) quantities shared by the field, the query API and the maps:
// Delta-v, the amplitude c0 dv^2 + c1, the scales of W = diag(a, b), the exposure
// offset mean d with its derivatives with respect to the ego pose, and the offset
// covariance C. Internal to cooperrisk_risk.

#include "cooperrisk/risk/risk_field.hpp"
#include "inverse_distance.hpp"

namespace cooperrisk::risk::detail {

/// R(phi)^T v: the rotation of Eq. 8-9 ([cos sin; -sin cos]).
[[nodiscard]] Vec2 rotate_into(double heading_rad, Vec2 v);

/// Delta-v and its derivatives with respect to the ego's speed and heading.
struct Severity {
  double dv = 0.0;
  double d_speed = 0.0;
  double d_heading = 0.0;
};
[[nodiscard]] Severity severity(const RiskFieldConfig& config, const EgoState& ego,
                                double heading_rad, double speed_mps, double mass_kg);

/// Everything E[V] needs for one ego state. The offset is affine in the ego position:
/// d(x, y) = d + d_dx (x - ego.x) + d_dy (y - ego.y).
struct Setup {
  Severity sev;
  double amplitude = 0.0;  ///< c0 dv^2 + c1
  double a = 0.0;          ///< sqrt(c2) e^{-c3 dv}
  double b = 0.0;          ///< sqrt(c4)
  Vec2 d;
  Vec2 d_dx;
  Vec2 d_dy;
  Vec2 d_dheading;
  Sym2 c;
};
[[nodiscard]] Setup make_setup(const RiskFieldConfig& config, const EgoState& ego,
                               const GaussianParticipant& p);

}  // namespace cooperrisk::risk::detail
