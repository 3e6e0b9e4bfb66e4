#include "map_modes.hpp"

#include <algorithm>
#include <cmath>

#include "field_setup.hpp"

namespace cooperrisk::risk::detail {
namespace {

// The exact method's Gaussian has no finite support: its bounds split off the part
// beyond kTailSigmas standard deviations (probability e^{-k^2/2} = 1.5e-8 in 2-D).
constexpr double kTailSigmas = 6.0;

double largest_eigenvalue(const Sym2& s) {
  const double mean = 0.5 * (s.xx + s.yy);
  const double half_gap = std::sqrt(0.25 * (s.xx - s.yy) * (s.xx - s.yy) + s.xy * s.xy);
  return mean + half_gap;
}

// Bounds of the zone radii. rho = how far the expectation reaches beyond the mean (the
// farthest Gauss-Hermite point; for the exact method kTailSigmas sigmas), tail_value and
// tail_curvature = what the Gaussian tail beyond rho can add (0 for Gauss-Hermite).
struct Reach {
  double rho = 0.0;
  double tail_value = 0.0;      // added to the bound of E[f] / (1 / eps)
  double tail_curvature = 0.0;  // added to the bound of |E[f] - f(mean)|
};

Reach reach_of(const MapMode& mode, ExpectationMethod method, double eps) {
  Reach r;
  if (method == ExpectationMethod::kFast) {
    for (const Vec2& o : mode.hermite_offsets) r.rho = std::max(r.rho, std::hypot(o.x, o.y));
    return r;
  }
  const double lambda = largest_eigenvalue(mode.z_covariance);
  const double k2 = kTailSigmas * kTailSigmas;
  const double tail_probability = std::exp(-0.5 * k2);
  r.rho = kTailSigmas * std::sqrt(lambda);
  r.tail_value = tail_probability;
  // E[|z - m|^2; Mahalanobis > k] <= lambda (k^2 + 2) e^{-k^2/2}, Hessian <= 2 / eps^3.
  r.tail_curvature = lambda * (k2 + 2.0) * tail_probability / (eps * eps * eps);
  return r;
}

// Skip: E[f] <= 1 / sqrt((|m| - rho)^2 + eps^2) + tail_value / eps <= tau / eps.
double skip_radius(const Reach& r, double tau, double eps) {
  const double budget = tau - r.tail_value;
  if (!(budget > 0.0)) return kUnbounded;
  const double q = eps / budget;
  return r.rho + std::sqrt(std::max(q * q - eps * eps, 0.0));
}

// Mean instead of the expectation: |E[f] - f(m)| <= tr(S) / ((|m| - rho)^2 + eps^2)^{3/2}
// + tail_curvature <= tau / eps (Taylor to second order, |Hessian of f| <= 2 / r^3, and
// the quadrature matches the covariance: sum w |o|^2 = tr S).
double near_radius(const Reach& r, const Sym2& s, double tau, double eps) {
  const double budget = tau / eps - r.tail_curvature;
  if (!(budget > 0.0)) return kUnbounded;
  const double q = std::cbrt((s.xx + s.yy) / budget);
  return r.rho + std::sqrt(std::max(q * q - eps * eps, 0.0));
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
  return mode;
}

// Rows whose cells can be within skip_radius: the ellipse |M p + offset| <= R spans
// y = y_centre +- R |row 2 of M^-1|.
void set_rows(MapMode& mode, const GridGeometry& grid) {
  mode.row_begin = 0;
  mode.row_end = grid.rows;
  if (!std::isfinite(mode.skip_radius)) return;
  const double det = mode.m_col_x.x * mode.m_col_y.y - mode.m_col_y.x * mode.m_col_x.y;
  // Row 2 of M^-1 = (-M_yx, M_xx) / det, with M = [m_col_x m_col_y].
  const double inv_yx = -mode.m_col_x.y / det;
  const double inv_yy = mode.m_col_x.x / det;
  const double centre_y = -(inv_yx * mode.offset.x + inv_yy * mode.offset.y);
  const double half = mode.skip_radius * std::hypot(inv_yx, inv_yy);
  const double lo = (centre_y - half - grid.origin_y_m) / grid.cell_size_m - 0.5;
  const double hi = (centre_y + half - grid.origin_y_m) / grid.cell_size_m - 0.5;
  mode.row_begin = static_cast<int>(std::clamp(std::floor(lo), 0.0, double(grid.rows)));
  mode.row_end = static_cast<int>(std::clamp(std::ceil(hi) + 1.0, 0.0, double(grid.rows)));
}

}  // namespace

std::vector<MapMode> prepare_map_modes(const RiskField& field, const ModeTracks& tracks,
                                       const EgoState& ego, double t_s, double truncation_fraction,
                                       const GridGeometry& grid) {
  const double eps = field.config().softening_m;
  std::vector<MapMode> modes;
  modes.reserve(tracks.modes.size());
  for (const ModeTrack& track : tracks.modes) {
    MapMode mode = make_mode(field, track, ego, t_s);
    if (truncation_fraction > 0.0) {
      const Reach r = reach_of(mode, field.config().expectation, eps);
      mode.skip_radius = skip_radius(r, truncation_fraction, eps);
      mode.near_radius = near_radius(r, mode.z_covariance, truncation_fraction, eps);
    }
    set_rows(mode, grid);
    modes.push_back(mode);
  }
  return modes;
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
