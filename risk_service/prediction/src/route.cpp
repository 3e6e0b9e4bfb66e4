#include "route.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cooperrisk::prediction::detail {
namespace {

// Curvature is the heading change over a +-kCurvatureWindowM window, sampled every
// kCurvatureStepM: robust to the small kinks where two lanes join.
constexpr double kCurvatureStepM = 2.0;
constexpr double kCurvatureWindowM = 3.0;
constexpr double kMinLengthM = 0.1;

void append_points(const map::Polyline& line, double from_s, std::vector<map::Point2>& out) {
  out.push_back(line.point_at(from_s));
  for (std::size_t i = 0; i < line.points().size(); ++i) {
    if (line.vertex_s_m(i) > from_s) out.push_back(line.points()[i]);
  }
}

}  // namespace

Route::Route(map::Polyline line, std::optional<double> stop_s, map::TurnType turn)
    : line_(std::move(line)), stop_line_s_m_(stop_s), turn_(turn) {
  for (double s = 0.0; s <= line_.length_m(); s += kCurvatureStepM) {
    const double a = line_.heading_at(std::max(0.0, s - kCurvatureWindowM));
    const double b = line_.heading_at(std::min(line_.length_m(), s + kCurvatureWindowM));
    const double span =
        std::min(line_.length_m(), s + kCurvatureWindowM) - std::max(0.0, s - kCurvatureWindowM);
    if (span > 0.0) curvature_.emplace_back(s, std::abs(wrap_angle(b - a)) / span);
  }
}

std::optional<Route> Route::from_lanes(const map::LaneGraph& graph, const map::LanePath& path,
                                       double start_s_m) {
  std::vector<map::Point2> points;
  std::optional<double> stop_s;
  map::TurnType turn = map::TurnType::kStraight;
  double offset = 0.0;  // route s of the current lane's s = 0
  for (std::size_t i = 0; i < path.lane_ids.size(); ++i) {
    const map::Lane* lane = graph.lane(path.lane_ids[i]);
    if (lane == nullptr) return std::nullopt;
    const double from = i == 0 ? std::clamp(start_s_m, 0.0, lane->centre.length_m()) : 0.0;
    if (i == 0) offset = -from;
    if (!stop_s && lane->stop_line_s_m && offset + *lane->stop_line_s_m > 0.0) {
      stop_s = offset + *lane->stop_line_s_m;
    }
    if (turn == map::TurnType::kStraight) turn = lane->turn;
    append_points(lane->centre, from, points);
    offset += lane->centre.length_m();
  }
  auto line = map::Polyline::create(std::move(points));
  if (!line || line->length_m() < kMinLengthM) return std::nullopt;
  return Route(std::move(*line), stop_s, turn);
}

std::optional<Route> Route::from_polyline(const map::Polyline& line, double start_s_m,
                                          bool reverse) {
  std::vector<map::Point2> points = line.points();
  double from = std::clamp(start_s_m, 0.0, line.length_m());
  if (reverse) {
    std::reverse(points.begin(), points.end());
    from = line.length_m() - from;
  }
  auto full = map::Polyline::create(std::move(points));
  if (!full) return std::nullopt;
  std::vector<map::Point2> ahead;
  append_points(*full, from, ahead);
  if (ahead.size() < 2) {  // at the very end: a short stub along the last heading
    const double h = full->heading_at(full->length_m());
    ahead.push_back({ahead.front().x_m + std::cos(h), ahead.front().y_m + std::sin(h)});
  }
  auto rest = map::Polyline::create(std::move(ahead));
  if (!rest) return std::nullopt;
  return Route(std::move(*rest), std::nullopt, map::TurnType::kStraight);
}

Vec2 Route::point_at(double s_m) const {
  const double length = line_.length_m();
  const map::Point2 p = line_.point_at(s_m);
  if (s_m <= length) return {p.x_m, p.y_m};
  const double h = line_.heading_at(length);
  return {p.x_m + (s_m - length) * std::cos(h), p.y_m + (s_m - length) * std::sin(h)};
}

double Route::heading_at(double s_m) const { return line_.heading_at(s_m); }

Vec2 Route::offset_point(double s_m, double lateral_m) const {
  const Vec2 p = point_at(s_m);
  const double h = heading_at(s_m);
  return {p.x - lateral_m * std::sin(h), p.y + lateral_m * std::cos(h)};
}

double Route::curve_speed_envelope(double s_m, double lateral_accel_mps2, double decel_mps2) const {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& [s, kappa] : curvature_) {
    if (s + kCurvatureStepM < s_m || kappa < 1e-4) continue;
    const double v_curve = std::sqrt(lateral_accel_mps2 / kappa);
    const double ahead = std::max(0.0, s - s_m);
    best = std::min(best, std::sqrt(v_curve * v_curve + 2.0 * decel_mps2 * ahead));
  }
  return best;
}

}  // namespace cooperrisk::prediction::detail
