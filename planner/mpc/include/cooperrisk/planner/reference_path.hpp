#pragma once
// The reference path of the planner's path frame (paper Eq. 11: s along the path, l to
// its left): a route's lane centre lines joined into one smooth curve with heading and
// curvature, and the maps between the path frame and the world frame.
//
// The centre lines are resampled every `spacing_m`; headings come from central
// differences over +-`smoothing_m` (so the corners of a polyline become short arcs) and
// curvature is the arc-length derivative of the heading. Between samples every quantity
// is linear in s. Before s = 0 and beyond the end the path continues straight along its
// end headings (curvature 0), so a plan may run past the route's last lane.
//
// Frame and units: world frame (metres, x east, y north), headings CCW from +x [rad],
// curvature [1/m] positive for left turns.
// Threading: immutable after create(); all queries are const and thread-safe.

#include <optional>
#include <string>
#include <vector>

#include "cooperrisk/map/polyline.hpp"

namespace cooperrisk::planner {

/// The path at an arc length.
struct PathPoint {
  double x_m = 0.0;
  double y_m = 0.0;
  double heading_rad = 0.0;
  double curvature_1pm = 0.0;
  /// d(curvature)/ds [1/m^2] (piecewise constant between samples).
  double curvature_slope_1pm2 = 0.0;
  /// The exact derivatives of this interpolant with respect to s (for gradients): of x
  /// and y (a unit vector up to the resampling), and of the heading [1/m] (close to the
  /// curvature, which is smoother).
  double dx_ds = 1.0;
  double dy_ds = 0.0;
  double dheading_ds = 0.0;
};

/// A world-frame point in the path frame.
struct PathCoordinates {
  double s_m = 0.0;
  double l_m = 0.0;
};

struct ReferencePathOptions {
  double spacing_m = 0.5;
  double smoothing_m = 2.0;
};

class ReferencePath {
 public:
  /// Nullopt (and `error` set) if the points do not make a polyline (fewer than two
  /// distinct finite points) or the options are not positive and finite.
  [[nodiscard]] static std::optional<ReferencePath> create(const std::vector<map::Point2>& points,
                                                           const ReferencePathOptions& options,
                                                           std::string* error);
  [[nodiscard]] static std::optional<ReferencePath> create(const std::vector<map::Point2>& points,
                                                           std::string* error) {
    return create(points, ReferencePathOptions{}, error);
  }

  [[nodiscard]] double length_m() const { return length_m_; }
  /// The path at arc length `s_m` (any value; straight extensions outside [0, length]).
  [[nodiscard]] PathPoint at(double s_m) const;
  /// The path-frame coordinates of a world point: the foot point on the resampled curve
  /// (or its straight extensions) and the signed lateral offset, + to the left.
  [[nodiscard]] PathCoordinates project(double x_m, double y_m) const;
  /// The world point of path coordinates (s, l): at(s) + l * left normal.
  [[nodiscard]] map::Point2 to_world(double s_m, double l_m) const;
  /// The resampled points (for drawing).
  [[nodiscard]] const std::vector<map::Point2>& points() const { return polyline_.points(); }

 private:
  ReferencePath(map::Polyline polyline, std::vector<double> headings,
                std::vector<double> curvatures, double spacing_m);

  map::Polyline polyline_;  // the resampled points
  std::vector<double> headings_;
  std::vector<double> curvatures_;
  double spacing_m_;
  double length_m_;
};

}  // namespace cooperrisk::planner
