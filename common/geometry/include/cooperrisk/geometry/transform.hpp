#pragma once
// Rigid transforms from msg::Pose3, and how an upright box is expressed in a frame
// that may be tilted (a pitched roadside LiDAR).
//
// The box convention. msg::Box3 is an upright box: its z axis is the world's up. In a
// LEVEL frame (roll = pitch = 0 relative to the world) it is exact. In a TILTED frame
// (e.g. the sensor frame of a roadside unit pitched 6 deg down) the same physical box
// is described by
//   * centre   = the box centre mapped exactly into the frame;
//   * sizes    = unchanged (length along the heading, width, height along world up);
//   * yaw      = the azimuth, in the frame's xy plane, of the box heading projected
//                onto that plane.
// box_to_child() and box_to_parent() implement this pair exactly (they are inverses
// up to rounding for tilts below 90 deg), so a detector may report boxes in its sensor
// frame and a consumer recovers the world box without loss. With roll = pitch = 0
// they reduce to the planar rigid transform (yaw adds, centre rotates).
//
// Frames: `parent_from_child` maps child coordinates into the parent; the parent must
// be level (z up) for box_to_parent/box_to_child. Metres, radians.
// Threading: plain values and pure functions, safe from any thread.

#include <array>

#include "cooperrisk/msg/geometry.hpp"

namespace cooperrisk::geometry {

/// A point [m] or a direction in the frame its holder names.
struct Vec3 {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
  bool operator==(const Vec3&) const = default;
};

/// parent <- child: p_parent = rotation * p_child + translation; rotation row-major.
struct Transform3 {
  std::array<double, 9> rotation{1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
  Vec3 translation;

  /// A direction from the child into the parent.
  [[nodiscard]] Vec3 rotate(const Vec3& v) const;
  /// A direction from the parent into the child (R^T v).
  [[nodiscard]] Vec3 rotate_inverse(const Vec3& v) const;
  /// A point from the child into the parent.
  [[nodiscard]] Vec3 apply(const Vec3& p) const;
  /// A point from the parent into the child.
  [[nodiscard]] Vec3 apply_inverse(const Vec3& p) const;
};

/// parent <- child for a child whose pose in the parent is `pose`:
/// R = Rz(yaw) Ry(pitch) Rx(roll) (msg::Pose3's convention; positive pitch tilts +x down).
[[nodiscard]] Transform3 to_transform(const msg::Pose3& pose);

/// a <- c from a <- b and b <- c.
[[nodiscard]] Transform3 compose(const Transform3& a_from_b, const Transform3& b_from_c);

/// A box given in the child frame (convention above) expressed in the level parent.
[[nodiscard]] msg::Box3 box_to_parent(const msg::Box3& box_in_child,
                                      const Transform3& parent_from_child);

/// A box given in the level parent expressed in the child frame (convention above).
[[nodiscard]] msg::Box3 box_to_child(const msg::Box3& box_in_parent,
                                     const Transform3& parent_from_child);

}  // namespace cooperrisk::geometry
