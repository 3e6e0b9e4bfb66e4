#pragma once
// 3-D vectors, poses and rigid transforms used by the LiDAR simulator.
//
// Frames (REP 103, right-handed): world = map frame (metres, x east, y north, z up,
// ground at z = 0); carrier = the vehicle or pole the sensor is bolted to; sensor =
// x forward, y left, z up, origin at the optical centre.
// Threading: plain values and pure functions, safe to use from any thread.

#include <array>

namespace cooperrisk::sim {

/// A point [m] or a direction (unitless) in whatever frame the holder names.
struct Vec3 {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
  bool operator==(const Vec3&) const = default;
};

/// A 6-DoF pose: position [m] and Tait-Bryan angles [rad] with the rotation
/// R = Rz(yaw) Ry(pitch) Rx(roll) (roll about x first, then pitch, then yaw; the
/// same convention and field names as msg::Pose3). Positive pitch tilts +x down.
struct Pose3 {
  double x_m = 0.0;
  double y_m = 0.0;
  double z_m = 0.0;
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  double yaw_rad = 0.0;
  bool operator==(const Pose3&) const = default;
};

/// A rigid transform parent <- child: p_parent = rotation * p_child + translation.
/// `rotation` is a proper rotation matrix, row-major.
struct Rigid3 {
  std::array<double, 9> rotation{1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
  /// Origin of the child frame in the parent frame [m].
  Vec3 translation;

  /// Rotates a direction from the child into the parent frame.
  [[nodiscard]] Vec3 rotate(const Vec3& v) const {
    const auto& r = rotation;
    return {r[0] * v.x + r[1] * v.y + r[2] * v.z, r[3] * v.x + r[4] * v.y + r[5] * v.z,
            r[6] * v.x + r[7] * v.y + r[8] * v.z};
  }
  /// Rotates a direction from the parent into the child frame (R^T v).
  [[nodiscard]] Vec3 rotate_inverse(const Vec3& v) const {
    const auto& r = rotation;
    return {r[0] * v.x + r[3] * v.y + r[6] * v.z, r[1] * v.x + r[4] * v.y + r[7] * v.z,
            r[2] * v.x + r[5] * v.y + r[8] * v.z};
  }
  /// Maps a point from the child into the parent frame.
  [[nodiscard]] Vec3 apply(const Vec3& p) const {
    const Vec3 r = rotate(p);
    return {r.x + translation.x, r.y + translation.y, r.z + translation.z};
  }
  /// Maps a point from the parent into the child frame.
  [[nodiscard]] Vec3 apply_inverse(const Vec3& p) const {
    return rotate_inverse({p.x - translation.x, p.y - translation.y, p.z - translation.z});
  }
};

/// The transform parent <- child of a child frame whose pose in the parent is `pose`.
[[nodiscard]] Rigid3 to_rigid(const Pose3& pose);

/// a <- c from a <- b and b <- c (apply `b_from_c` first, then `a_from_b`).
[[nodiscard]] Rigid3 compose(const Rigid3& a_from_b, const Rigid3& b_from_c);

}  // namespace cooperrisk::sim
