#include "cooperrisk/geometry/polygon.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

namespace cooperrisk::geometry {
namespace {

Vec2 operator-(const Vec2& a, const Vec2& b) { return {a.x - b.x, a.y - b.y}; }

// Which side of the directed line a -> b the point p is on: > 0 left (inside for a CCW
// clip polygon), < 0 right.
double side(const Vec2& a, const Vec2& b, const Vec2& p) { return cross(b - a, p - a); }

}  // namespace

double signed_area(const Polygon& polygon) {
  const std::size_t n = polygon.size();
  if (n < 3) return 0.0;
  // Shoelace relative to the first vertex: the same sum, less cancellation far from
  // the origin (world coordinates are hundreds of metres, boxes a few).
  const Vec2 o = polygon[0];
  double twice = 0.0;
  for (std::size_t i = 1; i + 1 < n; ++i) twice += cross(polygon[i] - o, polygon[i + 1] - o);
  return 0.5 * twice;
}

double polygon_area(const Polygon& polygon) { return std::abs(signed_area(polygon)); }

Polygon clip_convex(const Polygon& subject, const Polygon& clip) {
  if (clip.size() < 3) return {};
  Polygon current = subject;
  Polygon next;
  next.reserve(subject.size() + clip.size());
  for (std::size_t e = 0; e < clip.size() && !current.empty(); ++e) {
    const Vec2& a = clip[e];
    const Vec2& b = clip[(e + 1) % clip.size()];
    next.clear();
    for (std::size_t i = 0; i < current.size(); ++i) {
      const Vec2& p = current[i];
      const Vec2& q = current[(i + 1) % current.size()];
      const double sp = side(a, b, p);
      const double sq = side(a, b, q);
      if (sp >= 0.0) next.push_back(p);
      // The edge p -> q crosses the clip line strictly: add the crossing. sp - sq is
      // nonzero here because the signs differ.
      if ((sp >= 0.0) != (sq >= 0.0)) {
        const double t = sp / (sp - sq);
        next.push_back({p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)});
      }
    }
    current.swap(next);
  }
  if (current.size() < 3) current.clear();
  return current;
}

bool contains(const Polygon& polygon, const Vec2& p) {
  bool inside = false;
  const std::size_t n = polygon.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2& a = polygon[i];
    const Vec2& b = polygon[j];
    // Edge a-b straddles the horizontal line through p, crossing it right of p.
    if ((a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y)) {
      inside = !inside;
    }
  }
  return inside;
}

double distance_to_boundary(const Polygon& polygon, const Vec2& p) {
  double best = std::numeric_limits<double>::infinity();
  const std::size_t n = polygon.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = polygon[i];
    const Vec2& b = polygon[(i + 1) % n];
    const Vec2 ab = b - a;
    const Vec2 ap = p - a;
    const double len2 = ab.x * ab.x + ab.y * ab.y;
    const double t = len2 > 0.0 ? std::clamp((ap.x * ab.x + ap.y * ab.y) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, std::hypot(ap.x - t * ab.x, ap.y - t * ab.y));
  }
  return best;
}

std::array<Vec2, 4> box_corners(const msg::Box3& box) {
  const double c = std::cos(box.yaw_rad);
  const double s = std::sin(box.yaw_rad);
  const double hl = 0.5 * box.length_m;
  const double hw = 0.5 * box.width_m;
  // Corner (u, v) in the box frame -> centre + u * heading + v * left.
  const auto corner = [&](double u, double v) {
    return Vec2{box.x_m + u * c - v * s, box.y_m + u * s + v * c};
  };
  return {corner(hl, -hw), corner(hl, hw), corner(-hl, hw), corner(-hl, -hw)};
}

Polygon box_polygon(const msg::Box3& box) {
  const auto corners = box_corners(box);
  return {corners.begin(), corners.end()};
}

}  // namespace cooperrisk::geometry
