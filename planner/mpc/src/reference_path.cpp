#include "cooperrisk/planner/reference_path.hpp"

#include <algorithm>
#include <cmath>

#include "angle.hpp"

namespace cooperrisk::planner {

using detail::wrap_angle;

std::optional<ReferencePath> ReferencePath::create(const std::vector<map::Point2>& points,
                                                   const ReferencePathOptions& options,
                                                   std::string* error) {
  auto fail = [&](std::string message) -> std::optional<ReferencePath> {
    if (error != nullptr) *error = std::move(message);
    return std::nullopt;
  };
  if (!(options.spacing_m > 0.0) || !std::isfinite(options.spacing_m))
    return fail("reference path: spacing_m must be > 0 and finite");
  if (!(options.smoothing_m > 0.0) || !std::isfinite(options.smoothing_m))
    return fail("reference path: smoothing_m must be > 0 and finite");
  const auto source = map::Polyline::create(points);
  if (!source) return fail("reference path: needs at least two distinct finite points");

  // Resample at (nearly) uniform spacing that ends exactly at the last point.
  const double length = source->length_m();
  const auto intervals =
      std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(length / options.spacing_m)));
  const double spacing = length / static_cast<double>(intervals);
  std::vector<map::Point2> samples;
  samples.reserve(intervals + 1);
  for (std::size_t i = 0; i <= intervals; ++i)
    samples.push_back(source->point_at(static_cast<double>(i) * spacing));

  // Headings by central differences over +-smoothing along the source polyline.
  std::vector<double> headings(samples.size());
  const double h = options.smoothing_m;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const double s = static_cast<double>(i) * spacing;
    const map::Point2 a = source->point_at(std::max(0.0, s - h));
    const map::Point2 b = source->point_at(std::min(length, s + h));
    headings[i] = std::atan2(b.y_m - a.y_m, b.x_m - a.x_m);
  }
  // Curvature: the heading's derivative (central differences of the unwrapped heading).
  std::vector<double> curvatures(samples.size(), 0.0);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const std::size_t lo = i == 0 ? 0 : i - 1;
    const std::size_t hi = std::min(samples.size() - 1, i + 1);
    if (hi == lo) continue;
    curvatures[i] =
        wrap_angle(headings[hi] - headings[lo]) / (static_cast<double>(hi - lo) * spacing);
  }
  auto polyline = map::Polyline::create(samples);
  if (!polyline) return fail("reference path: resampling failed");
  return ReferencePath(std::move(*polyline), std::move(headings), std::move(curvatures), spacing);
}

ReferencePath::ReferencePath(map::Polyline polyline, std::vector<double> headings,
                             std::vector<double> curvatures, double spacing_m)
    : polyline_(std::move(polyline)),
      headings_(std::move(headings)),
      curvatures_(std::move(curvatures)),
      spacing_m_(spacing_m),
      length_m_(polyline_.length_m()) {}

PathPoint ReferencePath::at(double s_m) const {
  const std::vector<map::Point2>& p = polyline_.points();
  if (s_m <= 0.0 || s_m >= length_m_) {
    // Straight extension along the end heading.
    const bool start = s_m <= 0.0;
    const map::Point2 end = start ? p.front() : p.back();
    const double heading = start ? headings_.front() : headings_.back();
    const double d = start ? s_m : s_m - length_m_;
    return {end.x_m + d * std::cos(heading),
            end.y_m + d * std::sin(heading),
            heading,
            0.0,
            0.0,
            std::cos(heading),
            std::sin(heading),
            0.0};
  }
  const double u = s_m / spacing_m_;
  const auto i = std::min(static_cast<std::size_t>(u), p.size() - 2);
  const double w = u - static_cast<double>(i);
  const double turn = wrap_angle(headings_[i + 1] - headings_[i]);
  const double dx = p[i + 1].x_m - p[i].x_m;
  const double dy = p[i + 1].y_m - p[i].y_m;
  return {p[i].x_m + w * dx,
          p[i].y_m + w * dy,
          wrap_angle(headings_[i] + w * turn),
          curvatures_[i] + w * (curvatures_[i + 1] - curvatures_[i]),
          (curvatures_[i + 1] - curvatures_[i]) / spacing_m_,
          dx / spacing_m_,
          dy / spacing_m_,
          turn / spacing_m_};
}

PathCoordinates ReferencePath::project(double x_m, double y_m) const {
  const map::Projection foot = polyline_.project({x_m, y_m});
  return {foot.s_m, foot.l_m};
}

map::Point2 ReferencePath::to_world(double s_m, double l_m) const {
  const PathPoint c = at(s_m);
  return {c.x_m - l_m * std::sin(c.heading_rad), c.y_m + l_m * std::cos(c.heading_rad)};
}

}  // namespace cooperrisk::planner
