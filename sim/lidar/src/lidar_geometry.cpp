#include "cooperrisk/sim/lidar_geometry.hpp"

#include "cooperrisk/geometry/transform.hpp"

namespace cooperrisk::sim {
namespace {

// The arithmetic lives in common/geometry (same convention: Rz(yaw) Ry(pitch) Rx(roll)).
geometry::Transform3 to_geometry(const Rigid3& r) {
  return {r.rotation, {r.translation.x, r.translation.y, r.translation.z}};
}

Rigid3 from_geometry(const geometry::Transform3& g) {
  Rigid3 r;
  r.rotation = g.rotation;
  r.translation = {g.translation.x, g.translation.y, g.translation.z};
  return r;
}

}  // namespace

Rigid3 to_rigid(const Pose3& pose) {
  return from_geometry(geometry::to_transform(
      {pose.x_m, pose.y_m, pose.z_m, pose.roll_rad, pose.pitch_rad, pose.yaw_rad}));
}

Rigid3 compose(const Rigid3& a_from_b, const Rigid3& b_from_c) {
  return from_geometry(geometry::compose(to_geometry(a_from_b), to_geometry(b_from_c)));
}

}  // namespace cooperrisk::sim
