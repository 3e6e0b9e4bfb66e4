#include "cooperrisk/prediction/motion_uncertainty.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

namespace cooperrisk::prediction {
namespace {

constexpr int kTerms = 3;  // s0^2, v^2, a^2
using Row = std::array<double, kTerms>;

// Regressors of sigma^2 at t: 1, t^2, t^4 / 4.
Row regressors(double t) { return {1.0, t * t, t * t * t * t / 4.0}; }

// Solves the normal equations restricted to the terms in `mask` (Gaussian elimination
// with partial pivoting on at most 3x3). False when singular.
bool solve_subset(const std::array<Row, kTerms>& ata, const Row& atb, unsigned mask, Row& x) {
  std::array<int, kTerms> idx{};
  int n = 0;
  for (int i = 0; i < kTerms; ++i) {
    if ((mask >> i) & 1U) idx[n++] = i;
  }
  std::array<std::array<double, kTerms + 1>, kTerms> m{};
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) m[r][c] = ata[idx[r]][idx[c]];
    m[r][n] = atb[idx[r]];
  }
  for (int col = 0; col < n; ++col) {
    int pivot = col;
    for (int r = col + 1; r < n; ++r) {
      if (std::abs(m[r][col]) > std::abs(m[pivot][col])) pivot = r;
    }
    if (std::abs(m[pivot][col]) < 1e-12) return false;
    std::swap(m[col], m[pivot]);
    for (int r = 0; r < n; ++r) {
      if (r == col) continue;
      const double f = m[r][col] / m[col][col];
      for (int c = col; c <= n; ++c) m[r][c] -= f * m[col][c];
    }
  }
  x = {};
  for (int r = 0; r < n; ++r) x[idx[r]] = m[r][n] / m[r][r];
  return true;
}

}  // namespace

double SigmaModel::at(double t_s) const {
  const double acc = a_mps2 * t_s * t_s / 2.0;
  const double vel = v_mps * t_s;
  return std::max(kMinSigmaM, std::sqrt(s0_m * s0_m + vel * vel + acc * acc));
}

PlanarSigma rotate_sigma(double along_m, double cross_m, double heading_rad) {
  const double c = std::cos(heading_rad);
  const double s = std::sin(heading_rad);
  const double a2 = along_m * along_m;
  const double c2 = cross_m * cross_m;
  const double xx = a2 * c * c + c2 * s * s;
  const double yy = a2 * s * s + c2 * c * c;
  const double xy = (a2 - c2) * c * s;
  PlanarSigma out;
  out.sigma_x_m = std::sqrt(xx);
  out.sigma_y_m = std::sqrt(yy);
  const double denom = out.sigma_x_m * out.sigma_y_m;
  out.rho = denom > 0.0 ? std::clamp(xy / denom, -0.999, 0.999) : 0.0;
  return out;
}

namespace {

// A 2x2 covariance (xx, yy, xy) as sigmas and correlation; false if not positive definite.
bool to_planar(double xx, double yy, double xy, PlanarSigma& out) {
  if (!(xx > 0.0 && yy > 0.0 && xx * yy - xy * xy > 0.0) || !std::isfinite(xx + yy + xy)) {
    return false;
  }
  out.sigma_x_m = std::sqrt(xx);
  out.sigma_y_m = std::sqrt(yy);
  out.rho = std::clamp(xy / (out.sigma_x_m * out.sigma_y_m), -0.999, 0.999);
  return true;
}

}  // namespace

PlanarSigma step_sigma(const MotionUncertainty& model, double t_s, double heading_rad,
                       const std::array<double, 16>& p) {
  const PlanarSigma motion = rotate_sigma(model.along.at(t_s), model.cross.at(t_s), heading_rad);
  const double mxx = motion.sigma_x_m * motion.sigma_x_m;
  const double myy = motion.sigma_y_m * motion.sigma_y_m;
  const double mxy = motion.rho * motion.sigma_x_m * motion.sigma_y_m;
  // Position block of A P A^T, A = [I, t I]: Ppp + t (Ppv + Pvp) + t^2 Pvv.
  const double t = t_s;
  const double txx = p[0] + t * (p[2] + p[8]) + t * t * p[10];
  const double tyy = p[5] + t * (p[7] + p[13]) + t * t * p[15];
  const double txy =
      0.5 * ((p[1] + p[4]) + t * (p[3] + p[9] + p[6] + p[12]) + t * t * (p[11] + p[14]));
  PlanarSigma out;
  if (to_planar(mxx + txx, myy + tyy, mxy + txy, out)) return out;
  return motion;
}

SigmaModel fit_sigma_model(std::span<const double> t_s, std::span<const double> rms_m) {
  std::array<Row, kTerms> ata{};
  Row atb{};
  std::vector<std::pair<Row, double>> rows;
  const std::size_t n = std::min(t_s.size(), rms_m.size());
  for (std::size_t k = 0; k < n; ++k) {
    if (!(rms_m[k] > 0.0) || !std::isfinite(t_s[k])) continue;
    const double target = rms_m[k] * rms_m[k];
    Row r = regressors(t_s[k]);
    for (double& v : r) v /= target;  // relative residuals
    rows.emplace_back(r, 1.0);
    for (int i = 0; i < kTerms; ++i) {
      for (int j = 0; j < kTerms; ++j) ata[i][j] += r[i] * r[j];
      atb[i] += r[i];
    }
  }
  if (rows.empty()) return {};
  double best_cost = std::numeric_limits<double>::infinity();
  Row best{};
  for (unsigned mask = 1; mask < (1U << kTerms); ++mask) {
    Row x{};
    if (!solve_subset(ata, atb, mask, x)) continue;
    if (std::any_of(x.begin(), x.end(), [](double v) { return v < 0.0; })) continue;
    double cost = 0.0;
    for (const auto& [r, y] : rows) {
      const double e = r[0] * x[0] + r[1] * x[1] + r[2] * x[2] - y;
      cost += e * e;
    }
    if (cost < best_cost) {
      best_cost = cost;
      best = x;
    }
  }
  return {std::sqrt(best[0]), std::sqrt(best[1]), std::sqrt(best[2])};
}

}  // namespace cooperrisk::prediction
