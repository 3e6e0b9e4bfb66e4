#pragma once
// Exact intersection of one ray with the primitives of a LidarScene. These are the
// functions LidarSimulator uses for every ray (the same arithmetic, so a ray cast
// here gives bit for bit the distance the scan reports before noise); useful on
// their own for visibility checks. World frame, metres. Pure, thread-safe.

#include <optional>

#include "cooperrisk/map/map_elements.hpp"
#include "cooperrisk/sim/lidar_geometry.hpp"
#include "cooperrisk/sim/lidar_scene.hpp"

namespace cooperrisk::sim {

/// A half-line origin + t direction, t > 0. `direction` must have unit length.
struct Ray {
  Vec3 origin;
  Vec3 direction;
};

/// The first surface point along a ray.
struct RayHit {
  /// Distance t from the origin to the hit [m], > 0.
  double distance_m{0.0};
  /// |cos| of the angle between the ray and the surface normal, in [0, 1].
  double cos_incidence{0.0};
};

/// The plane z = 0, seen from above (origin z > 0, direction z < 0); nullopt when
/// the ray does not reach it within `max_distance_m` (inclusive).
[[nodiscard]] std::optional<RayHit> intersect_ground(const Ray& ray, double max_distance_m);

/// Slab test in the box frame. Nullopt when the ray misses, the first hit is beyond
/// `max_distance_m` (inclusive), or the origin is inside or on the box.
[[nodiscard]] std::optional<RayHit> intersect_box(const Ray& ray, const ParticipantBox& box,
                                                  double max_distance_m);

/// The walls (the polygon's edges extruded over [0, height]) and the roof (seen
/// from above the roof) of an occluder. Nullopt when nothing is hit within
/// `max_distance_m` (inclusive), or the origin is inside the extruded polygon.
[[nodiscard]] std::optional<RayHit> intersect_occluder(const Ray& ray,
                                                       const map::Occluder& occluder,
                                                       double max_distance_m);

}  // namespace cooperrisk::sim
