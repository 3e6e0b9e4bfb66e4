#include "cooperrisk/sim/lidar_geometry.hpp"

#include <cmath>

namespace cooperrisk::sim {

Rigid3 to_rigid(const Pose3& pose) {
  const double cr = std::cos(pose.roll_rad);
  const double sr = std::sin(pose.roll_rad);
  const double cp = std::cos(pose.pitch_rad);
  const double sp = std::sin(pose.pitch_rad);
  const double cy = std::cos(pose.yaw_rad);
  const double sy = std::sin(pose.yaw_rad);
  Rigid3 t;
  // Rz(yaw) * Ry(pitch) * Rx(roll), multiplied out.
  // clang-format off
  t.rotation = {cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,
                sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,
                -sp,     cp * sr,                cp * cr};
  // clang-format on
  t.translation = {pose.x_m, pose.y_m, pose.z_m};
  return t;
}

Rigid3 compose(const Rigid3& a_from_b, const Rigid3& b_from_c) {
  Rigid3 out;
  const auto& a = a_from_b.rotation;
  const auto& b = b_from_c.rotation;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      out.rotation[r * 3 + c] =
          a[r * 3 + 0] * b[0 * 3 + c] + a[r * 3 + 1] * b[1 * 3 + c] + a[r * 3 + 2] * b[2 * 3 + c];
    }
  }
  out.translation = a_from_b.apply(b_from_c.translation);
  return out;
}

}  // namespace cooperrisk::sim
