#include "cooperrisk/agents/detector_model_fit.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include "cooperrisk/agents/detector_model.hpp"

namespace cooperrisk::agents::fit {
namespace {

constexpr double kProbabilityFloor = 1e-12;

// Small dense matrices (k <= 4), row-major.
using Matrix = std::vector<std::vector<double>>;

Matrix zeros(std::size_t k) { return Matrix(k, std::vector<double>(k, 0.0)); }

// A^-1 by Gauss-Jordan with partial pivoting; false when A is (numerically) singular.
bool invert(Matrix a, Matrix& inverse) {
  const std::size_t k = a.size();
  inverse = zeros(k);
  for (std::size_t i = 0; i < k; ++i) inverse[i][i] = 1.0;
  double scale = 0.0;
  for (const auto& row : a) {
    for (double v : row) scale = std::max(scale, std::abs(v));
  }
  for (std::size_t c = 0; c < k; ++c) {
    std::size_t pivot = c;
    for (std::size_t r = c + 1; r < k; ++r) {
      if (std::abs(a[r][c]) > std::abs(a[pivot][c])) pivot = r;
    }
    if (!(std::abs(a[pivot][c]) > 1e-13 * scale)) return false;
    std::swap(a[c], a[pivot]);
    std::swap(inverse[c], inverse[pivot]);
    const double d = a[c][c];
    for (std::size_t j = 0; j < k; ++j) {
      a[c][j] /= d;
      inverse[c][j] /= d;
    }
    for (std::size_t r = 0; r < k; ++r) {
      if (r == c || a[r][c] == 0.0) continue;
      const double f = a[r][c];
      for (std::size_t j = 0; j < k; ++j) {
        a[r][j] -= f * a[c][j];
        inverse[r][j] -= f * inverse[c][j];
      }
    }
  }
  return true;
}

std::vector<double> multiply(const Matrix& a, const std::vector<double>& v) {
  std::vector<double> out(a.size(), 0.0);
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t j = 0; j < v.size(); ++j) out[i] += a[i][j] * v[j];
  }
  return out;
}

double logistic(double z) { return 1.0 / (1.0 + std::exp(-z)); }

// Bernoulli log-likelihood of one outcome with probability p (clamped).
double bernoulli(bool y, double p) {
  p = std::clamp(p, kProbabilityFloor, 1.0 - kProbabilityFloor);
  return y ? std::log(p) : std::log1p(-p);
}

// The design rows of the detection fit: 1, ln n, then r and occ when used.
struct Design {
  std::vector<std::vector<double>> rows;
  std::vector<bool> y;
};

struct ScaledLogit {
  std::vector<double> beta;
  Matrix covariance;
  double log_likelihood = -std::numeric_limits<double>::infinity();
  bool converged = false;
};

double log_likelihood(const Design& d, const std::vector<double>& beta, double m) {
  double ll = 0.0;
  for (std::size_t i = 0; i < d.rows.size(); ++i) {
    double z = 0.0;
    for (std::size_t j = 0; j < beta.size(); ++j) z += beta[j] * d.rows[i][j];
    ll += bernoulli(d.y[i], m * logistic(z));
  }
  return ll;
}

// Maximum likelihood of p = m logistic(x . beta) for a fixed m by Fisher scoring with
// step halving. With m = 1 the weights are those of IRLS.
ScaledLogit fit_scaled_logit(const Design& d, double m, std::vector<double> beta) {
  const std::size_t k = beta.size();
  ScaledLogit out;
  double ll = log_likelihood(d, beta, m);
  for (int iteration = 0; iteration < 200; ++iteration) {
    std::vector<double> score(k, 0.0);
    Matrix info = zeros(k);
    for (std::size_t i = 0; i < d.rows.size(); ++i) {
      const auto& x = d.rows[i];
      double z = 0.0;
      for (std::size_t j = 0; j < k; ++j) z += beta[j] * x[j];
      const double s = logistic(z);
      const double p = std::clamp(m * s, kProbabilityFloor, 1.0 - kProbabilityFloor);
      const double dp = m * s * (1.0 - s);  // dp / dz
      const double residual = ((d.y[i] ? 1.0 : 0.0) - p) * dp / (p * (1.0 - p));
      const double weight = dp * dp / (p * (1.0 - p));
      for (std::size_t a = 0; a < k; ++a) {
        score[a] += residual * x[a];
        for (std::size_t b = 0; b < k; ++b) info[a][b] += weight * x[a] * x[b];
      }
    }
    Matrix inverse;
    if (!invert(info, inverse)) return out;
    const std::vector<double> step = multiply(inverse, score);
    double t = 1.0;
    std::vector<double> next(k);
    double next_ll = ll;
    for (int halving = 0; halving < 40; ++halving, t *= 0.5) {
      for (std::size_t j = 0; j < k; ++j) next[j] = beta[j] + t * step[j];
      next_ll = log_likelihood(d, next, m);
      if (next_ll >= ll - 1e-12) break;
    }
    double change = 0.0;
    for (std::size_t j = 0; j < k; ++j) change = std::max(change, std::abs(next[j] - beta[j]));
    beta = next;
    const double gain = next_ll - ll;
    ll = next_ll;
    out.covariance = inverse;
    if (change < 1e-10 || std::abs(gain) < 1e-11 * (1.0 + std::abs(ll))) {
      out.converged = true;
      break;
    }
  }
  out.beta = beta;
  out.log_likelihood = ll;
  return out;
}

struct Terms {
  bool range = true;
  bool occlusion = true;
};

Design design_of(std::span<const DetectionSample> samples, std::uint32_t min_points, Terms t) {
  Design d;
  for (const DetectionSample& s : samples) {
    if (s.points < min_points || s.points == 0) continue;
    std::vector<double> row{1.0, std::log(static_cast<double>(s.points))};
    if (t.range) row.push_back(s.range_m);
    if (t.occlusion) row.push_back(s.occluded ? 1.0 : 0.0);
    d.rows.push_back(std::move(row));
    d.y.push_back(s.detected);
  }
  return d;
}

ScaledLogit fit_for_m(const Design& d, double m, std::size_t k) {
  double hits = 0.0;
  for (bool y : d.y) hits += y ? 1.0 : 0.0;
  const double rate = std::clamp(hits / static_cast<double>(d.y.size()) / m, 0.02, 0.98);
  std::vector<double> beta(k, 0.0);
  beta[0] = std::log(rate / (1.0 - rate));
  return fit_scaled_logit(d, m, beta);
}

// Golden-section search for the m in [lo, hi] with the largest profile likelihood.
double best_m(const Design& d, std::size_t k, double lo, double hi) {
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double a = lo;
  double b = hi;
  double c = b - g * (b - a);
  double e = a + g * (b - a);
  double fc = fit_for_m(d, c, k).log_likelihood;
  double fe = fit_for_m(d, e, k).log_likelihood;
  while (b - a > 1e-5) {
    if (fc > fe) {
      b = e;
      e = c;
      fe = fc;
      c = b - g * (b - a);
      fc = fit_for_m(d, c, k).log_likelihood;
    } else {
      a = c;
      c = e;
      fc = fe;
      e = a + g * (b - a);
      fe = fit_for_m(d, e, k).log_likelihood;
    }
  }
  const double m = 0.5 * (a + b);
  // The likelihood may still rise at the top end.
  return fit_for_m(d, hi, k).log_likelihood >= fit_for_m(d, m, k).log_likelihood ? hi : m;
}

}  // namespace

double detection_log_likelihood(const DetectionProbabilityConfig& config,
                                std::span<const DetectionSample> samples) {
  double ll = 0.0;
  for (const DetectionSample& s : samples) {
    if (s.points < config.min_points) continue;
    ll += bernoulli(s.detected, detection_probability(config, s.points, s.range_m, s.occluded));
  }
  return ll;
}

DetectionFit fit_detection(std::span<const DetectionSample> samples,
                           const DetectionFitOptions& options) {
  DetectionFit out;
  out.config.min_points = options.min_points;
  out.config.detect_all = false;
  Terms terms{options.fit_range, options.fit_occlusion};
  // Refit without any term that comes out with the forbidden sign (at most twice).
  for (int attempt = 0; attempt < 3; ++attempt) {
    const Design d = design_of(samples, options.min_points, terms);
    out.samples = d.y.size();
    out.detected = static_cast<std::size_t>(std::count(d.y.begin(), d.y.end(), true));
    if (out.samples < 10 || out.detected == 0 || out.detected == out.samples) return out;
    const std::size_t k = 2 + (terms.range ? 1 : 0) + (terms.occlusion ? 1 : 0);
    const double m = options.fit_max_probability ? best_m(d, k, 0.5, 1.0) : 1.0;
    const ScaledLogit f = fit_for_m(d, m, k);
    if (f.beta.empty()) return out;
    const std::size_t range_col = 2;
    const std::size_t occ_col = terms.range ? 3 : 2;
    bool refit = false;
    if (terms.range && f.beta[range_col] > 0.0) {
      terms.range = false;
      refit = true;
    }
    if (terms.occlusion && f.beta[occ_col] > 0.0) {
      terms.occlusion = false;
      refit = true;
    }
    if (refit) continue;

    const double b0 = f.beta[0];
    const double b1 = f.beta[1];
    if (!(b1 > 0.0)) return out;
    out.config.slope_per_log_points = b1;
    out.config.points_at_half = std::exp(-b0 / b1);
    out.config.range_logit_per_m = terms.range ? -f.beta[range_col] : 0.0;
    out.config.occluded_logit = terms.occlusion ? -f.beta[occ_col] : 0.0;
    out.config.max_probability = m;
    const Matrix& c = f.covariance;
    // g = -b0 / b1: dg/db0 = -1/b1, dg/db1 = b0/b1^2.
    const double j0 = -1.0 / b1;
    const double j1 = b0 / (b1 * b1);
    out.log_points_at_half_se =
        std::sqrt(std::max(0.0, j0 * j0 * c[0][0] + 2.0 * j0 * j1 * c[0][1] + j1 * j1 * c[1][1]));
    out.slope_se = std::sqrt(std::max(0.0, c[1][1]));
    if (terms.range) out.range_logit_se = std::sqrt(std::max(0.0, c[range_col][range_col]));
    if (terms.occlusion) out.occluded_logit_se = std::sqrt(std::max(0.0, c[occ_col][occ_col]));
    if (options.fit_max_probability && m < 1.0 - 0.003) {
      const double h = 0.002;
      const double curvature = (fit_for_m(d, m + h, k).log_likelihood - 2.0 * f.log_likelihood +
                                fit_for_m(d, m - h, k).log_likelihood) /
                               (h * h);
      if (curvature < 0.0) out.max_probability_se = 1.0 / std::sqrt(-curvature);
    }
    out.log_likelihood = f.log_likelihood;
    out.converged = f.converged;
    return out;
  }
  return out;
}

QuadratureFit fit_quadrature(std::span<const ErrorSample> samples, bool with_range) {
  QuadratureFit out;
  std::vector<std::array<double, 3>> x;
  std::vector<double> y;
  for (const ErrorSample& s : samples) {
    if (s.occluded) continue;
    const double n = static_cast<double>(std::max<std::uint32_t>(s.points, 1));
    x.push_back({1.0, with_range ? s.range_m * s.range_m : 0.0, 1.0 / n});
    y.push_back(s.squared_error);
  }
  out.samples = y.size();
  // Every subset of the terms; keep the feasible (non-negative) one with the least SSE.
  double best_sse = std::numeric_limits<double>::infinity();
  std::array<double, 3> best_coef{0.0, 0.0, 0.0};
  std::array<double, 3> best_se{0.0, 0.0, 0.0};
  for (unsigned mask = 1; mask < 8U; ++mask) {
    if (!with_range && (mask & 2U) != 0U) continue;
    std::vector<std::size_t> cols;
    for (std::size_t j = 0; j < 3; ++j) {
      if ((mask >> j) & 1U) cols.push_back(j);
    }
    const std::size_t k = cols.size();
    if (y.size() <= k) continue;
    Matrix xtx = zeros(k);
    std::vector<double> xty(k, 0.0);
    for (std::size_t i = 0; i < y.size(); ++i) {
      for (std::size_t a = 0; a < k; ++a) {
        xty[a] += x[i][cols[a]] * y[i];
        for (std::size_t b = 0; b < k; ++b) xtx[a][b] += x[i][cols[a]] * x[i][cols[b]];
      }
    }
    Matrix inverse;
    if (!invert(xtx, inverse)) continue;
    const std::vector<double> coef = multiply(inverse, xty);
    if (std::any_of(coef.begin(), coef.end(), [](double v) { return v < 0.0; })) continue;
    double sse = 0.0;
    Matrix meat = zeros(k);
    for (std::size_t i = 0; i < y.size(); ++i) {
      double pred = 0.0;
      for (std::size_t a = 0; a < k; ++a) pred += coef[a] * x[i][cols[a]];
      const double e = y[i] - pred;
      sse += e * e;
      for (std::size_t a = 0; a < k; ++a) {
        for (std::size_t b = 0; b < k; ++b) meat[a][b] += e * e * x[i][cols[a]] * x[i][cols[b]];
      }
    }
    if (sse >= best_sse) continue;
    best_sse = sse;
    best_coef = {0.0, 0.0, 0.0};
    best_se = {0.0, 0.0, 0.0};
    for (std::size_t a = 0; a < k; ++a) {
      best_coef[cols[a]] = coef[a];
      // HC0 sandwich: (X'X)^-1 meat (X'X)^-1, diagonal.
      double v = 0.0;
      for (std::size_t p = 0; p < k; ++p) {
        for (std::size_t q = 0; q < k; ++q) v += inverse[a][p] * meat[p][q] * inverse[q][a];
      }
      best_se[cols[a]] = std::sqrt(std::max(0.0, v));
    }
  }
  const auto root = [](double c, double se, double& value, double& value_se) {
    value = std::sqrt(c);
    value_se = c > 0.0 ? se / (2.0 * value) : 0.0;
  };
  root(best_coef[0], best_se[0], out.base, out.base_se);
  root(best_coef[1], best_se[1], out.per_m, out.per_m_se);
  root(best_coef[2], best_se[2], out.sparsity, out.sparsity_se);

  double observed = 0.0;
  double predicted = 0.0;
  for (const ErrorSample& s : samples) {
    if (!s.occluded) continue;
    ++out.occluded_samples;
    observed += s.squared_error;
    predicted += quadrature_variance(out, s.points, s.range_m, false);
  }
  if (out.occluded_samples > 0 && predicted > 0.0) {
    out.occluded_factor = std::max(1.0, std::sqrt(observed / predicted));
  }
  return out;
}

double quadrature_variance(const QuadratureFit& fit, std::uint32_t points, double range_m,
                           bool occluded) {
  const double n = static_cast<double>(std::max<std::uint32_t>(points, 1));
  const double v = fit.base * fit.base + fit.per_m * fit.per_m * range_m * range_m +
                   fit.sparsity * fit.sparsity / n;
  return occluded ? v * fit.occluded_factor * fit.occluded_factor : v;
}

ModelScoreConfig fit_score(std::span<const ScoreSample> samples) {
  // Group by point count: the grid then costs one pass over the distinct counts.
  struct Group {
    double ln_n = 0.0;
    double count = 0.0;
    double sum = 0.0;
    double sum_sq = 0.0;
  };
  std::map<std::uint32_t, Group> by_points;
  for (const ScoreSample& s : samples) {
    Group& g = by_points[std::max<std::uint32_t>(s.points, 1)];
    g.count += 1.0;
    g.sum += s.score;
    g.sum_sq += s.score * s.score;
  }
  std::vector<Group> groups;
  double total = 0.0;
  for (auto& [n, g] : by_points) {
    g.ln_n = std::log(static_cast<double>(n));
    groups.push_back(g);
    total += g.count;
  }
  ModelScoreConfig out;
  if (total < 3.0) return out;

  struct Node {
    double sse = std::numeric_limits<double>::infinity();
    double u = 0.0;
    double slope = 0.0;
    double lo = 0.0;
    double hi = 0.0;
  };
  // SSE of score ~ lo + (hi - lo) g, g = logistic(slope (ln n - u)), least squares in
  // (lo, hi - lo), then clamped to 0 <= lo <= hi <= 1.
  const auto evaluate = [&](double u, double slope) {
    double sw = 0.0, sg = 0.0, sgg = 0.0, sy = 0.0, sgy = 0.0, syy = 0.0;
    for (const Group& g : groups) {
      const double v = logistic(slope * (g.ln_n - u));
      sw += g.count;
      sg += g.count * v;
      sgg += g.count * v * v;
      sy += g.sum;
      sgy += v * g.sum;
      syy += g.sum_sq;
    }
    const double det = sw * sgg - sg * sg;
    double a = sy / sw;
    double b = 0.0;
    if (det > 1e-12 * sw * sw) {
      a = (sgg * sy - sg * sgy) / det;
      b = (sw * sgy - sg * sy) / det;
    }
    Node node;
    node.u = u;
    node.slope = slope;
    node.lo = std::clamp(a, 0.0, 1.0);
    node.hi = std::clamp(a + b, node.lo, 1.0);
    const double a2 = node.lo;
    const double b2 = node.hi - node.lo;
    // sum w (y - a - b g)^2 expanded over the group sums.
    node.sse = syy - 2.0 * a2 * sy - 2.0 * b2 * sgy + a2 * a2 * sw + 2.0 * a2 * b2 * sg +
               b2 * b2 * sgg;
    return node;
  };
  Node best;
  for (double u = 0.0; u <= 7.0 + 1e-9; u += 0.1) {
    for (double slope = 0.1; slope <= 5.0 + 1e-9; slope += 0.1) {
      const Node n = evaluate(u, slope);
      if (n.sse < best.sse) best = n;
    }
  }
  const Node coarse = best;
  for (double u = coarse.u - 0.1; u <= coarse.u + 0.1 + 1e-9; u += 0.005) {
    for (double slope = std::max(0.01, coarse.slope - 0.1); slope <= coarse.slope + 0.1 + 1e-9;
         slope += 0.005) {
      const Node n = evaluate(u, slope);
      if (n.sse < best.sse) best = n;
    }
  }
  out.points_at_half = std::exp(best.u);
  out.slope_per_log_points = best.slope;
  out.min = best.lo;
  out.max = best.hi;
  out.noise_stddev = std::sqrt(std::max(0.0, best.sse) / total);
  return out;
}

}  // namespace cooperrisk::agents::fit
