#pragma once
// The per-ray intersection kernels shared by the fast scan, the brute-force scan and
// the public intersect_*() functions. Everything that depends only on the ray
// origin (constant during a scan) is precomputed once per object, so the kernels do
// the least work per ray. Fast and brute-force scans must call exactly these, in
// the same way, for their outputs to be bit-identical.

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>

#include "cooperrisk/map/map_elements.hpp"
#include "cooperrisk/sim/lidar_ray_cast.hpp"
#include "cooperrisk/sim/lidar_scene.hpp"

namespace cooperrisk::sim::detail {

/// A box with the ray origin expressed in its own frame.
struct PreparedBox {
  double cos_yaw{1.0};
  double sin_yaw{0.0};
  std::array<double, 3> half{};
  std::array<double, 3> origin{};  // ray origin in the box frame
  bool origin_inside{false};
};

inline PreparedBox prepare_box(const ParticipantBox& b, const Vec3& origin) {
  PreparedBox p;
  p.cos_yaw = std::cos(b.yaw_rad);
  p.sin_yaw = std::sin(b.yaw_rad);
  p.half[0] = 0.5 * b.length_m;
  p.half[1] = 0.5 * b.width_m;
  p.half[2] = 0.5 * b.height_m;
  const double dx = origin.x - b.x_m;
  const double dy = origin.y - b.y_m;
  p.origin[0] = p.cos_yaw * dx + p.sin_yaw * dy;
  p.origin[1] = -p.sin_yaw * dx + p.cos_yaw * dy;
  p.origin[2] = origin.z - b.z_m;
  p.origin_inside = std::abs(p.origin[0]) < p.half[0] && std::abs(p.origin[1]) < p.half[1] &&
                    std::abs(p.origin[2]) < p.half[2];
  return p;
}

/// Slab test; `d` is the world direction. True when the entry point is in (0, t_max].
inline bool hit_box(const PreparedBox& b, const Vec3& d, double t_max, RayHit& hit) {
  const std::array<double, 3> local{b.cos_yaw * d.x + b.sin_yaw * d.y,
                                    -b.sin_yaw * d.x + b.cos_yaw * d.y, d.z};
  double t_near = -std::numeric_limits<double>::infinity();
  double t_far = std::numeric_limits<double>::infinity();
  std::size_t axis = 0;
  for (std::size_t a = 0; a < 3; ++a) {
    if (local[a] == 0.0) {
      // Parallel to this slab: inside it for every t, or never.
      if (std::abs(b.origin[a]) > b.half[a]) return false;
      continue;
    }
    double t1 = (-b.half[a] - b.origin[a]) / local[a];
    double t2 = (b.half[a] - b.origin[a]) / local[a];
    if (t1 > t2) std::swap(t1, t2);
    if (t1 > t_near) {
      t_near = t1;
      axis = a;
    }
    if (t2 < t_far) t_far = t2;
    if (t_near > t_far) return false;
  }
  // t_near <= 0: the origin is inside (or on) the box, or the box is behind it.
  if (!(t_near > 0.0) || t_near > t_max) return false;
  hit = {t_near, std::abs(local[axis])};
  return true;
}

/// Even-odd rule with half-open edges, so a point on a shared vertex counts once.
inline bool point_in_polygon(const map::Point2* v, std::size_t n, double x, double y) {
  bool inside = false;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const double yi = v[i].y_m;
    const double yj = v[j].y_m;
    if ((yi > y) != (yj > y)) {
      const double x_cross = v[i].x_m + (y - yi) * (v[j].x_m - v[i].x_m) / (yj - yi);
      if (x < x_cross) inside = !inside;
    }
  }
  return inside;
}

/// An occluder with the ray origin attached.
struct PreparedOccluder {
  const map::Point2* vertices{nullptr};
  std::size_t count{0};
  double height{0.0};
  Vec3 origin;
  bool origin_inside{false};
};

inline PreparedOccluder prepare_occluder(const map::Occluder& o, const Vec3& origin) {
  PreparedOccluder p;
  p.vertices = o.polygon.data();
  p.count = o.polygon.size();
  p.height = o.height_m;
  p.origin = origin;
  p.origin_inside = p.count >= 3 && origin.z >= 0.0 && origin.z <= p.height &&
                    point_in_polygon(p.vertices, p.count, origin.x, origin.y);
  return p;
}

/// Walls and roof. True when the first hit is in (0, t_max].
inline bool hit_occluder(const PreparedOccluder& p, const Vec3& d, double t_max, RayHit& hit) {
  if (p.origin_inside || p.count < 2) return false;
  const Vec3& o = p.origin;
  bool found = false;
  double best_t = std::numeric_limits<double>::infinity();
  double best_cos = 0.0;
  for (std::size_t i = 0; i < p.count; ++i) {
    const map::Point2& a = p.vertices[i];
    const map::Point2& b = p.vertices[i + 1 == p.count ? 0 : i + 1];
    const double ex = b.x_m - a.x_m;
    const double ey = b.y_m - a.y_m;
    // o + t d = a + u e  =>  t = (w x e) / (d x e),  u = (w x d) / (d x e),  w = a - o.
    const double denom = d.x * ey - d.y * ex;
    if (denom == 0.0) continue;  // parallel to the wall (or a vertical ray)
    const double wx = a.x_m - o.x;
    const double wy = a.y_m - o.y;
    const double t = (wx * ey - wy * ex) / denom;
    if (!(t > 0.0) || t > t_max || t >= best_t) continue;
    const double u = (wx * d.y - wy * d.x) / denom;
    if (u < 0.0 || u > 1.0) continue;
    const double z = o.z + t * d.z;
    if (z < 0.0 || z > p.height) continue;
    found = true;
    best_t = t;
    best_cos = std::abs(denom) / std::hypot(ex, ey);
  }
  if (o.z > p.height && d.z < 0.0 && p.count >= 3) {
    const double t = (p.height - o.z) / d.z;
    if (t > 0.0 && t <= t_max && t < best_t &&
        point_in_polygon(p.vertices, p.count, o.x + t * d.x, o.y + t * d.y)) {
      found = true;
      best_t = t;
      best_cos = -d.z;
    }
  }
  if (!found) return false;
  hit = {best_t, best_cos};
  return true;
}

/// The plane z = 0 from above.
inline bool hit_ground(const Vec3& o, const Vec3& d, double t_max, RayHit& hit) {
  if (!(o.z > 0.0) || !(d.z < 0.0)) return false;
  const double t = -o.z / d.z;
  if (t > t_max) return false;
  hit = {t, -d.z};
  return true;
}

}  // namespace cooperrisk::sim::detail
