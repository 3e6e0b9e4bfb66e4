#include "inverse_distance.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>

namespace cooperrisk::risk::detail {
namespace {

// The z-space integral with its derivatives: dE = g_m . dm + g_s : dS, where g_s is
// given per entry (xx, xy, yy) with the off-diagonal counted once, dS_xy appearing
// twice in the symmetric matrix.
struct ZSpaceResult {
  double value = 0.0;
  Vec2 g_m;
  Sym2 g_s;
};

// E[1/sqrt(r)] with r = |z|^2 + eps^2 uses 1/sqrt(r) = 2/sqrt(pi) int_0^inf e^{-u^2 r} du
// and the Gaussian identity E[e^{-u^2 |z|^2}] = det(A)^{-1/2} e^{-u^2 m' A^{-1} m},
// A = I + 2 u^2 S. The substitution u = tan(theta) / L with L^2 = |m|^2 + tr S + eps^2
// (the mean of r) puts the integrand's decay near theta = pi/4 whatever the scale of
// the offsets, which is what lets a fixed rule reach 1e-5 from 1 cm to 100 m.
//
// The gradient is that of the quadrature sum itself, L(m, S) included, so that it is
// consistent with the value to rounding (an optimizer sees one smooth function).
ZSpaceResult integrate_z(Vec2 m, const Sym2& s, double eps, const RiskField::QuadratureRule& rule,
                         bool with_gradient) {
  const double scale = std::sqrt(m.x * m.x + m.y * m.y + s.xx + s.yy + eps * eps);
  ZSpaceResult out;
  double d_scale = 0.0;  // d(sum) / dL
  for (int i = 0; i < rule.size; ++i) {
    const double u = rule.tangents[i] / scale;
    const double u2 = u * u;
    const double a_xx = 1.0 + 2.0 * u2 * s.xx;
    const double a_xy = 2.0 * u2 * s.xy;
    const double a_yy = 1.0 + 2.0 * u2 * s.yy;
    const double det = a_xx * a_yy - a_xy * a_xy;
    // n = A^{-1} m by the adjugate.
    const Vec2 n{(a_yy * m.x - a_xy * m.y) / det, (a_xx * m.y - a_xy * m.x) / det};
    const double quad = m.x * n.x + m.y * n.y;
    const double g = std::exp(-u2 * (eps * eps + quad)) / std::sqrt(det);
    const double w = rule.weights[i] / scale * g;  // du = dt / scale
    out.value += w;
    if (!with_gradient) continue;
    out.g_m.x += w * (-2.0 * u2 * n.x);
    out.g_m.y += w * (-2.0 * u2 * n.y);
    // d log g / dS = -u^2 A^{-1} + 2 u^4 n n'.
    const double u4 = u2 * u2;
    out.g_s.xx += w * (-u2 * a_yy / det + 2.0 * u4 * n.x * n.x);
    out.g_s.xy += w * (u2 * a_xy / det + 2.0 * u4 * n.x * n.y);
    out.g_s.yy += w * (-u2 * a_xx / det + 2.0 * u4 * n.y * n.y);
    // u d log g / du = -2 u^2 (eps^2 + tr(A^{-1} S) + quad) + 4 u^4 n' S n, and
    // d/dL [g(t / L) / L] = -(g / L) (1 + u d log g / du) / L.
    const double trace_inv_a_s = (a_yy * s.xx - 2.0 * a_xy * s.xy + a_xx * s.yy) / det;
    const double n_s_n = s.xx * n.x * n.x + 2.0 * s.xy * n.x * n.y + s.yy * n.y * n.y;
    const double u_dlog = -2.0 * u2 * (eps * eps + trace_inv_a_s + quad) + 4.0 * u4 * n_s_n;
    d_scale -= w * (1.0 + u_dlog) / scale;
  }
  if (with_gradient) {
    // dL/dm = m / L, dL/dS_xx = dL/dS_yy = 1 / (2 L).
    out.g_m.x += d_scale * m.x / scale;
    out.g_m.y += d_scale * m.y / scale;
    out.g_s.xx += d_scale * 0.5 / scale;
    out.g_s.yy += d_scale * 0.5 / scale;
  }
  const double norm = 2.0 / std::sqrt(std::numbers::pi);
  out.value *= norm;
  out.g_m = {out.g_m.x * norm, out.g_m.y * norm};
  out.g_s = {out.g_s.xx * norm, out.g_s.xy * norm, out.g_s.yy * norm};
  return out;
}

// Legendre polynomial P_n(x) and its derivative by the three-term recurrence.
std::pair<double, double> legendre(int n, double x) {
  double p_prev = 1.0;
  double p = x;
  for (int k = 2; k <= n; ++k) {
    const double p_next = ((2.0 * k - 1.0) * x * p - (k - 1.0) * p_prev) / k;
    p_prev = p;
    p = p_next;
  }
  if (n == 0) return {1.0, 0.0};
  const double derivative = n * (x * p - p_prev) / (x * x - 1.0);
  return {p, derivative};
}

}  // namespace

Cholesky2 cholesky(const Sym2& m) {
  const double l11 = std::sqrt(m.xx);
  const double l21 = m.xy / l11;
  // Clamped: rounding may leave a tiny negative for |rho| close to 1.
  const double l22 = std::sqrt(std::max(m.yy - l21 * l21, 0.0));
  return {l11, l21, l22};
}

RiskField::QuadratureRule gauss_legendre_quarter_turn(int n) {
  if (n < 1 || n > 256) throw std::invalid_argument("Gauss-Legendre nodes must be in [1, 256]");
  RiskField::QuadratureRule rule;
  rule.size = n;
  const double half_range = std::numbers::pi / 4.0;  // [0, pi/2] = pi/4 * ([-1, 1] + 1)
  for (int i = 0; i < n; ++i) {
    // Newton from the Tricomi-style initial guess converges in a few steps.
    double x = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));
    double derivative = 1.0;
    for (int iteration = 0; iteration < 100; ++iteration) {
      const auto [p, dp] = legendre(n, x);
      derivative = dp;
      const double step = p / dp;
      x -= step;
      if (std::abs(step) < 1e-15) break;
    }
    derivative = legendre(n, x).second;
    const double theta = half_range * (x + 1.0);
    const double t = std::tan(theta);
    rule.tangents[i] = t;
    rule.weights[i] = half_range * 2.0 / ((1.0 - x * x) * derivative * derivative) * (1.0 + t * t);
  }
  return rule;
}

InverseDistance exact_inverse_distance(Vec2 d, const Sym2& c, double a, double b, double eps,
                                       const RiskField::QuadratureRule& rule) {
  const Vec2 m{a * d.x, b * d.y};
  const Sym2 s{a * a * c.xx, a * b * c.xy, b * b * c.yy};
  const ZSpaceResult z = integrate_z(m, s, eps, rule, true);
  InverseDistance out;
  out.value = z.value;
  out.d_offset = {a * z.g_m.x, b * z.g_m.y};
  // dm/da = (d.x, 0); dS/da = [2 a C_xx, b C_xy; b C_xy, 0].
  out.d_a = z.g_m.x * d.x + z.g_s.xx * 2.0 * a * c.xx + 2.0 * z.g_s.xy * b * c.xy;
  return out;
}

double exact_inverse_distance_z(Vec2 m, const Sym2& s, double eps,
                                const RiskField::QuadratureRule& rule) {
  return integrate_z(m, s, eps, rule, false).value;
}

InverseDistance fast_inverse_distance(Vec2 d, const Sym2& c, double a, double b, double eps) {
  const Cholesky2 l = cholesky(c);
  InverseDistance out;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const double xi = kHermiteNodes[i];
      const double eta = kHermiteNodes[j];
      const double dx = d.x + l.l11 * xi;
      const double dy = d.y + l.l21 * xi + l.l22 * eta;
      const double f = 1.0 / std::sqrt(a * a * dx * dx + b * b * dy * dy + eps * eps);
      const double w = kHermiteWeights[i] * kHermiteWeights[j];
      const double f3 = w * f * f * f;
      out.value += w * f;
      out.d_offset.x -= f3 * a * a * dx;
      out.d_offset.y -= f3 * b * b * dy;
      out.d_a -= f3 * a * dx * dx;
    }
  }
  return out;
}

}  // namespace cooperrisk::risk::detail
