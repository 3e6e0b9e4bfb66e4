#include "map_modes.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <utility>

#include "field_setup.hpp"

namespace cooperrisk::risk::detail {
namespace {

// The exact method's Gaussian has no finite support: its bounds split off the part
// beyond kTailSigmas standard deviations (probability e^{-k^2/2} = 1.5e-8 in 2-D).
constexpr double kTailSigmas = 6.0;

// Derivative bounds of f(z) = 1 / sqrt(|z|^2 + eps^2) used below: f is the potential
// 1 / |Z| of the 3-D point Z = (z, eps), whose n-th derivative along a unit vector is
// (-1)^n n! P_n(cos) / |Z|^{n+1} with |P_n| <= 1 (Legendre generating function); for a
// symmetric form the norm is the largest such value, so with s = |z|^2 + eps^2
//   ||D^2 f|| <= 2 / s^{3/2},   ||D^4 f|| <= 24 / s^{5/2}.

double largest_eigenvalue(const Sym2& s) {
  const double mean = 0.5 * (s.xx + s.yy);
  const double half_gap = std::sqrt(0.25 * (s.xx - s.yy) * (s.xx - s.yy) + s.xy * s.xy);
  return mean + half_gap;
}

// What the model of a mode costs, as functions of the z distance r of the cell from the
// mode mean: model_error(r) bounds |expectation - model| at the cell, curvature(r) bounds
// the second derivative of the model along any unit direction at a point that far out.
struct ModelBounds {
  ExpectationMethod method = ExpectationMethod::kFast;
  double eps = 1.0;
  double rho = 0.0;           // how far the expectation reaches beyond the mean
  double trace = 0.0;         // tr S
  double fourth_moment = 0.0; // fast: sum w |o|^4 over the Gauss-Hermite points
  double tail_curvature = 0.0;

  // Fast: the model is the quadrature applied to the cubic Taylor polynomial about the
  // mean (the points are symmetric, so odd terms vanish, and sum w o o' = S), so the
  // difference is the quadrature of the quartic remainder, |R4(o)| <= |o|^4 / s_min^{5/2}
  // with s_min = (r - rho)^2 + eps^2 on the segment to the point.
  // Exact: the model is f at the mean, |E f - f(m)| <= tr S / s_min^{3/2} inside
  // kTailSigmas (Taylor to second order) plus what the tail beyond can add.
  [[nodiscard]] double model_error(double r) const {
    const double d = std::max(r - rho, 0.0);
    const double s = d * d + eps * eps;
    if (method == ExpectationMethod::kFast) return fourth_moment / (s * s * std::sqrt(s));
    return trace / (s * std::sqrt(s)) + tail_curvature;
  }
  // Fast: model g = f + S : D^2 f / 2, so D^2 g = D^2 f + S : D^4 f / 2 and with S >= 0,
  // ||S : D^4 f|| <= tr S ||D^4 f||.
  [[nodiscard]] double curvature(double r) const {
    const double s = r * r + eps * eps;
    const double hessian = 2.0 / (s * std::sqrt(s));
    if (method != ExpectationMethod::kFast) return hessian;
    return hessian + 12.0 * trace / (s * s * std::sqrt(s));
  }
};

ModelBounds bounds_of(const MapMode& mode, ExpectationMethod method, double eps) {
  ModelBounds b;
  b.method = method;
  b.eps = eps;
  b.trace = mode.z_covariance.xx + mode.z_covariance.yy;
  if (method == ExpectationMethod::kFast) {
    for (std::size_t k = 0; k < mode.hermite_offsets.size(); ++k) {
      const Vec2& o = mode.hermite_offsets[k];
      const double o2 = o.x * o.x + o.y * o.y;
      b.rho = std::max(b.rho, std::sqrt(o2));
      b.fourth_moment += mode.hermite_weights[k] * o2 * o2;
    }
    return b;
  }
  const double lambda = largest_eigenvalue(mode.z_covariance);
  const double k2 = kTailSigmas * kTailSigmas;
  b.rho = kTailSigmas * std::sqrt(lambda);
  // E[|z - m|^2; Mahalanobis > k] <= lambda (k^2 + 2) e^{-k^2/2}, Hessian <= 2 / eps^3.
  b.tail_curvature = lambda * (k2 + 2.0) * std::exp(-0.5 * k2) / (eps * eps * eps);
  return b;
}

// The configured expectation is needed where model_error(r) > tau / eps; closed forms of
// model_error(r) = tau / eps (both are rho + a distance).
double direct_radius(const ModelBounds& b, double tau) {
  const double eps = b.eps;
  if (b.method == ExpectationMethod::kFast) {
    // fourth_moment / s^{5/2} <= tau / eps  <=>  s >= (fourth_moment eps / tau)^{2/5}.
    const double s = std::pow(b.fourth_moment * eps / tau, 0.4);
    return b.rho + std::sqrt(std::max(s - eps * eps, 0.0));
  }
  const double budget = tau / eps - b.tail_curvature;
  if (!(budget > 0.0)) return kUnbounded;
  const double q = std::cbrt(b.trace / budget);
  return b.rho + std::sqrt(std::max(q * q - eps * eps, 0.0));
}

// The interpolant of the model over a patch with edge vectors e_x, e_y (in z) is off by
// at most (|e_x|^2 + |e_y|^2) / 8 times the largest second derivative in the patch
// (linear interpolation along each edge direction, |g - L g| <= h^2 max|g''| / 8; the
// second pass is a convex combination). With r the patch's nearest distance from the
// mean, the mode's error is at most model_error(r) + edges2 / 8 curvature(r); both fall
// with r, so the smallest r meeting tau / eps is found by bisection.
double far_radius(const ModelBounds& b, double edges2, double tau) {
  const double budget = tau / b.eps;
  const auto fits = [&](double r) {
    return b.model_error(r) + 0.125 * edges2 * b.curvature(r) <= budget;
  };
  constexpr double kFarthest = 1e7;  // z units; a mode that needs more is never coarse
  double hi = 0.5;
  while (!fits(hi)) {
    hi *= 2.0;
    if (hi > kFarthest) return kUnbounded;
  }
  // hi always fits, so stopping early only widens the zone; 2^-14 of the bracket is
  // well below a cell.
  double lo = 0.5 * hi;
  for (int i = 0; i < 14; ++i) {
    const double mid = 0.5 * (lo + hi);
    (fits(mid) ? hi : lo) = mid;
  }
  return hi;
}

// The z map of the mode: z(p) = W (d + D p) with the ego's offset setup at the origin.
MapMode make_mode(const RiskField& field, const ModeTrack& track, const EgoState& ego, double t_s) {
  const EgoState at_origin{0.0, 0.0, ego.heading_rad, ego.speed_mps};
  const Setup s = make_setup(field.config(), at_origin, track.at(t_s));
  MapMode mode;
  mode.gain = track.weight * s.amplitude;
  mode.m_col_x = {s.a * s.d_dx.x, s.b * s.d_dx.y};
  mode.m_col_y = {s.a * s.d_dy.x, s.b * s.d_dy.y};
  mode.offset = {s.a * s.d.x, s.b * s.d.y};
  mode.z_covariance = {s.a * s.a * s.c.xx, s.a * s.b * s.c.xy, s.b * s.b * s.c.yy};
  const Cholesky2 l = cholesky(s.c);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const double xi = kHermiteNodes[i];
      const double eta = kHermiteNodes[j];
      mode.hermite_offsets[3 * i + j] = {s.a * l.l11 * xi, s.b * (l.l21 * xi + l.l22 * eta)};
      mode.hermite_weights[3 * i + j] = kHermiteWeights[i] * kHermiteWeights[j];
    }
  }
  if (field.config().expectation == ExpectationMethod::kFast) {
    mode.model_covariance = mode.z_covariance;
  }
  return mode;
}

// The y range of the positions within z distance `radius` of the mean: the ellipse
// |M p + offset| <= R spans y = y_centre +- R |row 2 of M^-1|.
struct YRange {
  double lo = 0.0;
  double hi = 0.0;
};
YRange y_within(const MapMode& mode, double radius) {
  const double det = mode.m_col_x.x * mode.m_col_y.y - mode.m_col_y.x * mode.m_col_x.y;
  // Row 2 of M^-1 = (-M_yx, M_xx) / det, with M = [m_col_x m_col_y].
  const double inv_yx = -mode.m_col_x.y / det;
  const double inv_yy = mode.m_col_x.x / det;
  const double centre_y = -(inv_yx * mode.offset.x + inv_yy * mode.offset.y);
  const double half = radius * std::hypot(inv_yx, inv_yy);
  return {centre_y - half, centre_y + half};
}

// Rows [begin, end) of a lattice whose row k lies at y = first_y + k spacing and falls
// within `y`, widened by one row on each side, clamped to [0, rows).
std::pair<int, int> rows_within(YRange y, double first_y, double spacing, int rows) {
  const double lo = std::floor((y.lo - first_y) / spacing);
  const double hi = std::ceil((y.hi - first_y) / spacing) + 1.0;
  const int begin = static_cast<int>(std::clamp(lo, 0.0, double(rows)));
  const int end = static_cast<int>(std::clamp(hi, double(begin), double(rows)));
  return {begin, end};
}

void set_rows(MapMode& mode, const GridGeometry& grid) {
  mode.patch_row_begin = 0;
  mode.patch_row_end = grid.patch_rows();
  mode.direct_row_begin = 0;
  mode.direct_row_end = grid.rows;
  if (mode.interpolated()) {
    // Patch row j is tested at its centre line, cell_y(P j + P / 2).
    std::tie(mode.patch_row_begin, mode.patch_row_end) =
        rows_within(y_within(mode, mode.far_radius + mode.patch_half_diagonal),
                    grid.cell_y(0.5 * kPatchCells), kPatchCells * grid.cell_size_m,
                    grid.patch_rows());
  }
  if (std::isfinite(mode.direct_radius)) {
    std::tie(mode.direct_row_begin, mode.direct_row_end) = rows_within(
        y_within(mode, mode.direct_radius), grid.cell_y(0.0), grid.cell_size_m, grid.rows);
  }
}

}  // namespace

void prepare_map_modes(const RiskField& field, const ModeTracks& tracks, const EgoState& ego,
                       double t_s, double truncation_fraction, const GridGeometry& grid,
                       std::vector<MapMode>& modes) {
  const double eps = field.config().softening_m;
  const double patch_m = kPatchCells * grid.cell_size_m;
  modes.clear();
  for (const ModeTrack& track : tracks.modes) {
    MapMode mode = make_mode(field, track, ego, t_s);
    const Vec2 edge_x{mode.m_col_x.x * patch_m, mode.m_col_x.y * patch_m};
    const Vec2 edge_y{mode.m_col_y.x * patch_m, mode.m_col_y.y * patch_m};
    mode.patch_half_diagonal =
        0.5 * std::max(std::hypot(edge_x.x + edge_y.x, edge_x.y + edge_y.y),
                       std::hypot(edge_x.x - edge_y.x, edge_x.y - edge_y.y));
    if (truncation_fraction > 0.0) {
      const ModelBounds b = bounds_of(mode, field.config().expectation, eps);
      const double edges2 = edge_x.x * edge_x.x + edge_x.y * edge_x.y + edge_y.x * edge_y.x +
                            edge_y.y * edge_y.y;
      mode.direct_radius = direct_radius(b, truncation_fraction);
      mode.far_radius = far_radius(b, edges2, truncation_fraction);
    }
    set_rows(mode, grid);
    modes.push_back(mode);
  }
}

ColumnSpan columns_within(Vec2 z_first, Vec2 z_step, double radius, int cols) {
  if (!std::isfinite(radius)) return {0, cols};
  // |z_first + c z_step|^2 <= radius^2 is a quadratic in the column c.
  const double g2 = z_step.x * z_step.x + z_step.y * z_step.y;
  const double half_b = z_first.x * z_step.x + z_first.y * z_step.y;
  const double c0 = z_first.x * z_first.x + z_first.y * z_first.y - radius * radius;
  const double disc = half_b * half_b - g2 * c0;
  if (disc < 0.0) return {0, 0};
  const double root = std::sqrt(disc);
  const double lo = std::floor((-half_b - root) / g2);
  const double hi = std::ceil((-half_b + root) / g2) + 1.0;
  const int begin = static_cast<int>(std::clamp(lo, 0.0, double(cols)));
  const int end = static_cast<int>(std::clamp(hi, 0.0, double(cols)));
  return {begin, std::max(begin, end)};
}

}  // namespace cooperrisk::risk::detail
