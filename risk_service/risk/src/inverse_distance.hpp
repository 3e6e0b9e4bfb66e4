#pragma once
// The Gaussian expectation at the heart of the risk field: with W = diag(a, b) and the
// exposure offset Delta ~ N(d, C),
//
//   I(d, C, a, b) = E[ 1 / sqrt(|W Delta|^2 + eps^2) ],
//
// so that E[V] = (c0 dv^2 + c1) * I with a = sqrt(c2) e^{-c3 dv}, b = sqrt(c4).
// Internal to cooperrisk_risk.

#include "cooperrisk/risk/risk_field.hpp"

namespace cooperrisk::risk::detail {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
};

/// A symmetric 2 x 2 matrix.
struct Sym2 {
  double xx = 0.0;
  double xy = 0.0;
  double yy = 0.0;
};

/// Lower-triangular Cholesky factor [l11 0; l21 l22] of a positive definite Sym2.
struct Cholesky2 {
  double l11 = 0.0;
  double l21 = 0.0;
  double l22 = 0.0;
};
[[nodiscard]] Cholesky2 cholesky(const Sym2& m);

/// I and its derivatives with respect to d and a (C and b are fixed for the ego).
struct InverseDistance {
  double value = 0.0;
  Vec2 d_offset;
  double d_a = 0.0;
};

/// Probabilists' 3-point Gauss-Hermite rule: nodes 0, +-sqrt(3), weights 2/3, 1/6.
inline constexpr double kHermiteNodes[3] = {-1.7320508075688772, 0.0, 1.7320508075688772};
inline constexpr double kHermiteWeights[3] = {1.0 / 6.0, 2.0 / 3.0, 1.0 / 6.0};

/// Gauss-Legendre rule with `n` nodes on [0, pi/2], n in [1, 256].
[[nodiscard]] RiskField::QuadratureRule gauss_legendre_quarter_turn(int n);

/// The exact 1-D integral (REFERENCE section 2) after u = tan(theta) / L.
[[nodiscard]] InverseDistance exact_inverse_distance(Vec2 d, const Sym2& c, double a, double b,
                                                     double eps,
                                                     const RiskField::QuadratureRule& rule);
/// E[1 / sqrt(|z|^2 + eps^2)] for z ~ N(m, s) directly in z space (value only).
[[nodiscard]] double exact_inverse_distance_z(Vec2 m, const Sym2& s, double eps,
                                              const RiskField::QuadratureRule& rule);
/// 3 x 3 Gauss-Hermite on Delta = d + L xi (L the Cholesky factor of C).
[[nodiscard]] InverseDistance fast_inverse_distance(Vec2 d, const Sym2& c, double a, double b,
                                                    double eps);

}  // namespace cooperrisk::risk::detail
