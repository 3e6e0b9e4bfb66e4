// A 2-D polyline with precomputed arc length, and the projection of points onto it.
//
// Frame: all coordinates are in the map frame (metres, x east, y north, right-handed);
// headings are radians, counter-clockwise from +x, in (-pi, pi].
// Threading: immutable after creation; all queries are const and safe to call concurrently.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

namespace cooperrisk::map {

/// A point in the map frame [m].
struct Point2 {
  double x_m{0.0};
  double y_m{0.0};

  friend bool operator==(const Point2&, const Point2&) = default;
};

/// Result of projecting a point onto a polyline (a Frenet-style (s, l) coordinate).
struct Projection {
  /// Arc length of the foot point from the first vertex [m]. Inside the polyline in
  /// [0, length]; if the closest point is the first (last) vertex and the point lies
  /// before (beyond) it, s is measured on the extended first (last) segment, so it
  /// can be < 0 or > length.
  double s_m{0.0};
  /// Signed lateral offset [m], positive to the left of the direction of travel.
  /// Inside the polyline |l| == distance_m. On the extended ends it is the
  /// perpendicular offset from the extended end segment's line.
  double l_m{0.0};
  /// Euclidean distance from the point to the closest point of the polyline itself
  /// (never to its extension) [m], >= 0.
  double distance_m{0.0};
  /// Index of the segment [vertex i, vertex i+1] that holds the closest point.
  std::size_t segment_index{0};
};

/// An open polyline of >= 2 distinct vertices. Built only through `create`, so every
/// instance has positive length and finite coordinates.
class Polyline {
 public:
  /// Builds a polyline from `points` [m, map frame]. Consecutive duplicate vertices are
  /// dropped. Returns std::nullopt if a coordinate is not finite or fewer than two
  /// distinct vertices remain (i.e. the length would be zero).
  [[nodiscard]] static std::optional<Polyline> create(std::vector<Point2> points);

  /// The vertices after de-duplication.
  [[nodiscard]] const std::vector<Point2>& points() const { return points_; }

  /// Total arc length [m], > 0.
  [[nodiscard]] double length_m() const { return cumulative_s_.back(); }

  /// Arc length of vertex `i` from the first vertex [m]; `i` < points().size().
  [[nodiscard]] double vertex_s_m(std::size_t i) const { return cumulative_s_[i]; }

  /// Point at arc length `s_m` [m]; s is clamped to [0, length_m()].
  [[nodiscard]] Point2 point_at(double s_m) const;

  /// Heading [rad] of the segment containing arc length `s_m` (clamped to
  /// [0, length_m()]). At an interior vertex the following segment's heading is used.
  [[nodiscard]] double heading_at(double s_m) const;

  /// Exact closest-point projection of `p` over all segments (see Projection for the
  /// conventions at the ends). Ties between equally close segments go to the lower
  /// segment index. At an interior vertex the side (sign of l) is decided by the mean
  /// direction of the two adjacent segments. O(number of segments).
  [[nodiscard]] Projection project(const Point2& p) const;

 private:
  Polyline(std::vector<Point2> points, std::vector<double> cumulative_s);

  /// Index of the segment containing arc length s (already clamped).
  [[nodiscard]] std::size_t segment_for(double s_m) const;

  std::vector<Point2> points_;
  std::vector<double> cumulative_s_;  // cumulative_s_[i]: arc length at vertex i
};

}  // namespace cooperrisk::map
