#include "cooperrisk/sim/lidar_ray_cast.hpp"

#include "ray_cast_detail.hpp"

namespace cooperrisk::sim {

std::optional<RayHit> intersect_ground(const Ray& ray, double max_distance_m) {
  RayHit hit;
  if (!detail::hit_ground(ray.origin, ray.direction, max_distance_m, hit)) return std::nullopt;
  return hit;
}

std::optional<RayHit> intersect_box(const Ray& ray, const ParticipantBox& box,
                                    double max_distance_m) {
  RayHit hit;
  const detail::PreparedBox prepared = detail::prepare_box(box, ray.origin);
  if (!detail::hit_box(prepared, ray.direction, max_distance_m, hit)) return std::nullopt;
  return hit;
}

std::optional<RayHit> intersect_occluder(const Ray& ray, const map::Occluder& occluder,
                                         double max_distance_m) {
  RayHit hit;
  const detail::PreparedOccluder prepared = detail::prepare_occluder(occluder, ray.origin);
  if (!detail::hit_occluder(prepared, ray.direction, max_distance_m, hit)) return std::nullopt;
  return hit;
}

}  // namespace cooperrisk::sim
