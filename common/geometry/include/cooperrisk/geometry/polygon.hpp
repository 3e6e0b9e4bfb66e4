#pragma once
// Planar polygons for bird's-eye-view (BEV) geometry: area, convex clipping, and the
// footprint of an upright box.
//
// Frame and units: whatever frame the caller's points are in (typically world or sensor
// BEV), metres; polygons are vertex lists, implicitly closed, counter-clockwise (CCW)
// unless a function says otherwise.
// Threading: plain values and pure functions, safe from any thread.

#include <array>
#include <vector>

#include "cooperrisk/msg/geometry.hpp"

namespace cooperrisk::geometry {

/// A point or a direction in the plane [m].
struct Vec2 {
  double x = 0.0;
  double y = 0.0;
  bool operator==(const Vec2&) const = default;
};

/// A simple polygon: vertices in order, the last connected back to the first.
using Polygon = std::vector<Vec2>;

/// z component of the cross product (a x b): > 0 when b is counter-clockwise of a.
[[nodiscard]] constexpr double cross(const Vec2& a, const Vec2& b) { return a.x * b.y - a.y * b.x; }

/// Shoelace area [m^2]: > 0 for a CCW polygon, < 0 for a clockwise one, 0 for fewer
/// than 3 vertices. Exact for simple polygons, meaningless for self-intersecting ones.
[[nodiscard]] double signed_area(const Polygon& polygon);

/// |signed_area|.
[[nodiscard]] double polygon_area(const Polygon& polygon);

/// Sutherland-Hodgman: the part of `subject` inside the CONVEX, CCW polygon `clip`.
/// `subject` may be any simple polygon when `clip` is convex; the result can then hold
/// zero-width bridges, which do not change its area. Points on a clip edge count as
/// inside. Returns an empty polygon when the intersection is empty or `clip` has fewer
/// than 3 vertices.
[[nodiscard]] Polygon clip_convex(const Polygon& subject, const Polygon& clip);

/// True when `p` is inside `polygon` (crossing-number test; any orientation, may be
/// non-convex). Points exactly on an edge may go either way.
[[nodiscard]] bool contains(const Polygon& polygon, const Vec2& p);

/// Distance [m] from `p` to the nearest edge of `polygon` (the boundary, so 0 on an
/// edge, > 0 inside too). Infinity for an empty polygon; one vertex is a point.
[[nodiscard]] double distance_to_boundary(const Polygon& polygon, const Vec2& p);

/// The BEV footprint of an upright box: its 4 corners, CCW, starting at the front-right
/// corner (front = +length/2 along the heading, right = -width/2).
[[nodiscard]] std::array<Vec2, 4> box_corners(const msg::Box3& box);

/// box_corners() as a Polygon.
[[nodiscard]] Polygon box_polygon(const msg::Box3& box);

}  // namespace cooperrisk::geometry
