// Rigid transforms for CARLA-recorded datasets (OPV2V, V2X-Real, V2XPnP) and the mirror
// into the project's right-handed frame.
//
// Two axis conventions (AxisConvention):
// * kCarla (the files, "native"): Unreal Engine 4, LEFT-handed. x forward, y RIGHT,
//   z up (vehicle); the world uses the same handedness. Angles (rad here, deg in files):
//   yaw about z, positive turning +x toward +y (clockwise seen from above); pitch
//   positive nose UP; roll positive tipping +z toward +y (right side down).
//   Local -> world rotation, with the textbook matrices Rx, Ry, Rz (each rotating the
//   numbers as usual, e.g. Rz(a) * (1,0,0) = (cos a, sin a, 0)):
//       R = Rz(yaw) * Ry(-pitch) * Rx(-roll)
//   (the signs of pitch and roll follow from UE4's "nose up" and "right side down"), which
//   is the x_to_world matrix of OpenCOOD / CARLA's Transform::GetMatrix.
// * kRightHanded (the project): x east / forward, y north / LEFT, z up; yaw CCW about z,
//   R = Rz(yaw) * Ry(pitch) * Rx(roll) (ROS REP-103: positive pitch is nose DOWN,
//   positive roll is right side down).
//
// Mirror (mirror_y) between them: S = diag(1, -1, 1). A point p becomes S p; a transform
// T = [R | t] becomes S T S = [S R S | S t], which is again a proper rotation. In terms of
// the pose numbers: y -> -y, yaw -> -yaw, pitch -> -pitch, roll unchanged (S Rz(a) S =
// Rz(-a), S Ry(a) S = Ry(a), S Rx(a) S = Rx(-a)). Because S is an isometry applied to
// everything at once (world, sensor points, boxes), distances, box sizes, overlaps and
// relative poses are preserved: mirror(x1_to_x2) = x1_to_x2 of the mirrored poses. Only
// the sense of rotation and left/right change, consistently (a point on a vehicle's left
// has y < 0 in kCarla and y > 0 in kRightHanded). The mirror is its own inverse.
//
// Units: metres and radians. Errors: none (pure arithmetic). Threading: pure functions.
#pragma once
#include <array>

#include "cooperrisk/msg/geometry.hpp"

namespace cooperrisk::io {

enum class AxisConvention {
  /// As in the dataset files: CARLA / UE4, left-handed (see the file comment).
  kCarla,
  /// The project's world frame: right-handed, x east, y north, z up, yaw CCW.
  kRightHanded,
};

/// A 3D point or vector [m].
struct Vec3 {
  double x{0.0};
  double y{0.0};
  double z{0.0};
  bool operator==(const Vec3&) const = default;
};

/// A rigid transform as a row-major 4x4 homogeneous matrix: p' = m * (p, 1).
/// Default-constructed: the identity.
struct Transform3 {
  std::array<std::array<double, 4>, 4> m{{{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}};
};

/// a * b (apply b first).
[[nodiscard]] Transform3 operator*(const Transform3& a, const Transform3& b);
/// The inverse of a rigid transform ([R^T | -R^T t]); `t` must be rigid (as all are here).
[[nodiscard]] Transform3 inverse(const Transform3& t);
/// t applied to point p.
[[nodiscard]] Vec3 apply(const Transform3& t, const Vec3& p);
/// Largest absolute element difference (for tests and checks).
[[nodiscard]] double max_abs_difference(const Transform3& a, const Transform3& b);

/// Local -> world matrix of `pose` under `convention` (see the file comment). Uses
/// pose.roll_rad, pitch_rad, yaw_rad and the position.
[[nodiscard]] Transform3 pose_to_world(const msg::Pose3& pose, AxisConvention convention);

/// The pose whose pose_to_world(.., convention) is `t`: position from the translation,
/// angles from the rotation with pitch in [-pi/2, pi/2] (at |pitch| = pi/2 roll is set to
/// 0 and yaw takes the whole rotation about z).
[[nodiscard]] msg::Pose3 matrix_to_pose(const Transform3& t, AxisConvention convention);

/// Transform from frame x1 to frame x2 (both poses in the same world and convention):
/// inv(T2) * T1, so apply(x1_to_x2(a, b), p_in_a) is the point in b's frame.
[[nodiscard]] Transform3 x1_to_x2(const msg::Pose3& x1, const msg::Pose3& x2,
                                  AxisConvention convention);

/// The mirror S between the conventions (either direction; its own inverse).
[[nodiscard]] Vec3 mirror_y(const Vec3& p);
/// y -> -y, yaw -> -yaw, pitch -> -pitch, roll unchanged.
[[nodiscard]] msg::Pose3 mirror_y(const msg::Pose3& pose);
/// y -> -y, yaw -> -yaw; sizes unchanged.
[[nodiscard]] msg::Box3 mirror_y(const msg::Box3& box);
/// S * t * S.
[[nodiscard]] Transform3 mirror_y(const Transform3& t);

/// The upright box `box` (in frame A) expressed in frame B, given `a_to_b`: the centre is
/// transformed; the yaw is that of the box's x axis after rotation, projected on B's
/// x-y plane (exact when a_to_b has no roll or pitch). Sizes unchanged. Valid in either
/// convention (the yaw of an upright box is a rotation about z in both).
[[nodiscard]] msg::Box3 transform_box(const Transform3& a_to_b, const msg::Box3& box);

}  // namespace cooperrisk::io
