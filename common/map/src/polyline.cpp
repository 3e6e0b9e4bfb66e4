#include "cooperrisk/map/polyline.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace cooperrisk::map {
namespace {

double cross(double ax, double ay, double bx, double by) { return ax * by - ay * bx; }

}  // namespace

std::optional<Polyline> Polyline::create(std::vector<Point2> points) {
  std::vector<Point2> kept;
  kept.reserve(points.size());
  for (const Point2& p : points) {
    if (!std::isfinite(p.x_m) || !std::isfinite(p.y_m)) return std::nullopt;
    // Zero-length segments have no direction; dropping them keeps project() and
    // heading_at() free of special cases.
    if (kept.empty() || !(p == kept.back())) kept.push_back(p);
  }
  if (kept.size() < 2) return std::nullopt;
  std::vector<double> cumulative(kept.size(), 0.0);
  for (std::size_t i = 1; i < kept.size(); ++i) {
    cumulative[i] = cumulative[i - 1] +
                    std::hypot(kept[i].x_m - kept[i - 1].x_m, kept[i].y_m - kept[i - 1].y_m);
  }
  if (!(cumulative.back() > 0.0) || !std::isfinite(cumulative.back())) return std::nullopt;
  return Polyline(std::move(kept), std::move(cumulative));
}

Polyline::Polyline(std::vector<Point2> points, std::vector<double> cumulative_s)
    : points_(std::move(points)), cumulative_s_(std::move(cumulative_s)) {}

std::size_t Polyline::segment_for(double s_m) const {
  // First vertex with cumulative s strictly greater than s; the segment ends there.
  const auto it = std::upper_bound(cumulative_s_.begin(), cumulative_s_.end(), s_m);
  const auto after = static_cast<std::size_t>(it - cumulative_s_.begin());
  const std::size_t last_segment = points_.size() - 2;
  if (after == 0) return 0;
  return std::min(after - 1, last_segment);
}

Point2 Polyline::point_at(double s_m) const {
  const double s = std::clamp(s_m, 0.0, length_m());
  const std::size_t i = segment_for(s);
  const Point2& a = points_[i];
  const Point2& b = points_[i + 1];
  const double seg_len = cumulative_s_[i + 1] - cumulative_s_[i];
  const double t = std::clamp((s - cumulative_s_[i]) / seg_len, 0.0, 1.0);
  return {a.x_m + t * (b.x_m - a.x_m), a.y_m + t * (b.y_m - a.y_m)};
}

double Polyline::heading_at(double s_m) const {
  const std::size_t i = segment_for(std::clamp(s_m, 0.0, length_m()));
  return std::atan2(points_[i + 1].y_m - points_[i].y_m, points_[i + 1].x_m - points_[i].x_m);
}

Projection Polyline::project(const Point2& p) const {
  const std::size_t n_seg = points_.size() - 1;
  double best_d2 = std::numeric_limits<double>::infinity();
  std::size_t best_i = 0;
  double best_t_raw = 0.0;  // unclamped segment parameter of the winner
  for (std::size_t i = 0; i < n_seg; ++i) {
    const Point2& a = points_[i];
    const Point2& b = points_[i + 1];
    const double dx = b.x_m - a.x_m;
    const double dy = b.y_m - a.y_m;
    const double t_raw = ((p.x_m - a.x_m) * dx + (p.y_m - a.y_m) * dy) / (dx * dx + dy * dy);
    const double t = std::clamp(t_raw, 0.0, 1.0);
    const double ex = p.x_m - (a.x_m + t * dx);
    const double ey = p.y_m - (a.y_m + t * dy);
    const double d2 = ex * ex + ey * ey;
    if (d2 < best_d2) {
      best_d2 = d2;
      best_i = i;
      best_t_raw = t_raw;
    }
  }

  const Point2& a = points_[best_i];
  const Point2& b = points_[best_i + 1];
  const double seg_len = cumulative_s_[best_i + 1] - cumulative_s_[best_i];
  const double ux = (b.x_m - a.x_m) / seg_len;
  const double uy = (b.y_m - a.y_m) / seg_len;
  Projection out;
  out.segment_index = best_i;
  out.distance_m = std::sqrt(best_d2);

  const bool before_start = best_i == 0 && best_t_raw < 0.0;
  const bool after_end = best_i == n_seg - 1 && best_t_raw > 1.0;
  if (before_start || after_end) {
    // Extended end segment: s runs on past the end, l is the offset from its line.
    out.s_m = cumulative_s_[best_i] + best_t_raw * seg_len;
    out.l_m = cross(ux, uy, p.x_m - a.x_m, p.y_m - a.y_m);
    return out;
  }

  const double t = std::clamp(best_t_raw, 0.0, 1.0);
  out.s_m = cumulative_s_[best_i] + t * seg_len;
  const double fx = a.x_m + t * (b.x_m - a.x_m);
  const double fy = a.y_m + t * (b.y_m - a.y_m);
  // Side of the point. At an interior vertex the foot point has no unique tangent, and a
  // point on the outside of a corner can be collinear with one segment; the mean of the
  // two adjacent directions (the corner's bisector tangent) decides the side there.
  double tx = ux;
  double ty = uy;
  const std::size_t vertex = t <= 0.0 ? best_i : (t >= 1.0 ? best_i + 1 : 0);
  if (vertex > 0 && vertex < points_.size() - 1) {
    const Point2& prev = points_[vertex - 1];
    const Point2& cur = points_[vertex];
    const Point2& next = points_[vertex + 1];
    const double l_in = cumulative_s_[vertex] - cumulative_s_[vertex - 1];
    const double l_out = cumulative_s_[vertex + 1] - cumulative_s_[vertex];
    const double mx = (cur.x_m - prev.x_m) / l_in + (next.x_m - cur.x_m) / l_out;
    const double my = (cur.y_m - prev.y_m) / l_in + (next.y_m - cur.y_m) / l_out;
    if (std::hypot(mx, my) > 1e-9) {  // else a 180-degree reversal: keep the segment's
      tx = mx;
      ty = my;
    }
  }
  const double side = cross(tx, ty, p.x_m - fx, p.y_m - fy);
  out.l_m = side < 0.0 ? -out.distance_m : out.distance_m;
  return out;
}

}  // namespace cooperrisk::map
