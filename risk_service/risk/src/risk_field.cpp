#include "cooperrisk/risk/risk_field.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "field_setup.hpp"
#include "inverse_distance.hpp"

namespace cooperrisk::risk {
namespace {

using detail::Sym2;
using detail::Vec2;

double dot(Vec2 u, Vec2 v) { return u.x * v.x + u.y * v.y; }

}  // namespace

namespace detail {

Vec2 rotate_into(double heading_rad, Vec2 v) {
  const double c = std::cos(heading_rad);
  const double s = std::sin(heading_rad);
  return {c * v.x + s * v.y, -s * v.x + c * v.y};
}

// R^T Sigma R for the rotation above: the covariance of R^T p.
static Sym2 rotate_covariance_into(double heading_rad, const Sym2& m) {
  const double c = std::cos(heading_rad);
  const double s = std::sin(heading_rad);
  return {c * c * m.xx + 2.0 * c * s * m.xy + s * s * m.yy,
          (c * c - s * s) * m.xy + c * s * (m.yy - m.xx),
          s * s * m.xx - 2.0 * c * s * m.xy + c * c * m.yy};
}

Severity severity(const RiskFieldConfig& config, const EgoState& ego, double heading_rad,
                  double speed_mps, double mass_kg) {
  const double ego_mass = config.ego_mass_kg;
  const double share = config.severity == SeverityForm::kPaper ? ego_mass / (ego_mass + mass_kg)
                                                               : mass_kg / (ego_mass + mass_kg);
  const double va = ego.speed_mps;
  const double vb = speed_mps;
  const double alpha = ego.heading_rad - heading_rad;
  // |v_A - v_B|^2 by the law of cosines; rounding can take it slightly below zero.
  const double relative2 = std::max(va * va + vb * vb - 2.0 * va * vb * std::cos(alpha), 0.0);
  const double relative = std::sqrt(relative2);
  Severity out;
  out.dv = share * relative;
  // At equal velocities |v_A - v_B| has a kink; 0 is a valid subgradient there.
  if (relative > 1e-12) {
    out.d_speed = share * (va - vb * std::cos(alpha)) / relative;
    out.d_heading = share * va * vb * std::sin(alpha) / relative;
  }
  return out;
}

Setup make_setup(const RiskFieldConfig& config, const EgoState& ego, const GaussianParticipant& p) {
  Setup s;
  s.sev = severity(config, ego, p.heading_rad, p.speed_mps, p.mass_kg);
  s.amplitude = config.c0 * s.sev.dv * s.sev.dv + config.c1;
  s.a = std::sqrt(config.c2) * std::exp(-config.c3 * s.sev.dv);
  s.b = std::sqrt(config.c4);
  // Both forms rotate the participant's position by its own heading, so C is the same.
  s.c = rotate_covariance_into(p.heading_rad, {p.var_x_m2, p.cov_xy_m2, p.var_y_m2});
  const Vec2 ego_position{ego.x_m, ego.y_m};
  if (config.exposure == ExposureForm::kPaper) {
    const Vec2 ego_star = rotate_into(ego.heading_rad, ego_position);
    const Vec2 object_star = rotate_into(p.heading_rad, {p.x_m, p.y_m});
    s.d = {ego_star.x - object_star.x, ego_star.y - object_star.y};
    s.d_dx = rotate_into(ego.heading_rad, {1.0, 0.0});
    s.d_dy = rotate_into(ego.heading_rad, {0.0, 1.0});
    // d/dphi of R(phi)^T p = R(phi)^T applied to (y, -x).
    s.d_dheading = rotate_into(ego.heading_rad, {ego.y_m, -ego.x_m});
  } else {
    s.d = rotate_into(p.heading_rad, {ego.x_m - p.x_m, ego.y_m - p.y_m});
    s.d_dx = rotate_into(p.heading_rad, {1.0, 0.0});
    s.d_dy = rotate_into(p.heading_rad, {0.0, 1.0});
    s.d_dheading = {0.0, 0.0};
  }
  return s;
}

}  // namespace detail

using detail::make_setup;
using detail::Setup;

GaussianParticipant gaussian_from_sigmas(double x_m, double y_m, double sigma_x_m, double sigma_y_m,
                                         double rho, double heading_rad, double speed_mps,
                                         double mass_kg) {
  return {x_m,
          y_m,
          sigma_x_m * sigma_x_m,
          rho * sigma_x_m * sigma_y_m,
          sigma_y_m * sigma_y_m,
          heading_rad,
          speed_mps,
          mass_kg};
}

double mass_for_class(const MassConfig& masses, msg::ObjectClass object_class) {
  switch (object_class) {
    case msg::ObjectClass::kTruck:
      return masses.truck_kg;
    case msg::ObjectClass::kBus:
      return masses.bus_kg;
    case msg::ObjectClass::kPedestrian:
      return masses.pedestrian_kg;
    case msg::ObjectClass::kCyclist:
      return masses.cyclist_kg;
    case msg::ObjectClass::kMotorcycle:
      return masses.motorcycle_kg;
    case msg::ObjectClass::kCar:
    case msg::ObjectClass::kUnknown:
    default:
      return masses.car_kg;
  }
}

RiskField::RiskField(const RiskFieldConfig& config) : config_(config) {
  if (auto problem = validate(config)) throw std::invalid_argument(*problem);
  rule_ = detail::gauss_legendre_quarter_turn(config.exact_nodes);
}

double RiskField::severity_delta_v(const EgoState& ego, double participant_heading_rad,
                                   double participant_speed_mps, double participant_mass_kg) const {
  return detail::severity(config_, ego, participant_heading_rad, participant_speed_mps,
                          participant_mass_kg)
      .dv;
}

ExposureOffset RiskField::exposure(const EgoState& ego, const ParticipantState& p) const {
  const Setup s =
      make_setup(config_, ego, {p.x_m, p.y_m, 0, 0, 0, p.heading_rad, p.speed_mps, p.mass_kg});
  return {s.d.x, s.d.y};
}

double RiskField::value(const EgoState& ego, const ParticipantState& p) const {
  const Setup s =
      make_setup(config_, ego, {p.x_m, p.y_m, 0, 0, 0, p.heading_rad, p.speed_mps, p.mass_kg});
  const double eps = config_.softening_m;
  const double z2 = s.a * s.a * s.d.x * s.d.x + s.b * s.b * s.d.y * s.d.y;
  return s.amplitude / std::sqrt(z2 + eps * eps);
}

double RiskField::expected_value(const EgoState& ego, const GaussianParticipant& p) const {
  return expected_value_and_gradient(ego, p).value;
}

RiskGradient RiskField::expected_value_and_gradient(const EgoState& ego,
                                                    const GaussianParticipant& p) const {
  const Setup s = make_setup(config_, ego, p);
  const double eps = config_.softening_m;
  const detail::InverseDistance inv =
      config_.expectation == ExpectationMethod::kExact
          ? detail::exact_inverse_distance(s.d, s.c, s.a, s.b, eps, rule_)
          : detail::fast_inverse_distance(s.d, s.c, s.a, s.b, eps);
  // V = A(dv) I(d, a(dv)): dv moves both the severity and the longitudinal stretch.
  const double d_amplitude_d_dv = 2.0 * config_.c0 * s.sev.dv;
  const double d_a_d_dv = -config_.c3 * s.a;
  const double d_value_d_dv = d_amplitude_d_dv * inv.value + s.amplitude * inv.d_a * d_a_d_dv;
  RiskGradient g;
  g.value = s.amplitude * inv.value;
  g.d_x = s.amplitude * dot(inv.d_offset, s.d_dx);
  g.d_y = s.amplitude * dot(inv.d_offset, s.d_dy);
  g.d_heading = s.amplitude * dot(inv.d_offset, s.d_dheading) + d_value_d_dv * s.sev.d_heading;
  g.d_speed = d_value_d_dv * s.sev.d_speed;
  return g;
}

}  // namespace cooperrisk::risk
