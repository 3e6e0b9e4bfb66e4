#include "cooperrisk/geometry/transform.hpp"

#include <cmath>

namespace cooperrisk::geometry {
namespace {

double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

}  // namespace

Vec3 Transform3::rotate(const Vec3& v) const {
  const auto& r = rotation;
  return {r[0] * v.x + r[1] * v.y + r[2] * v.z, r[3] * v.x + r[4] * v.y + r[5] * v.z,
          r[6] * v.x + r[7] * v.y + r[8] * v.z};
}

Vec3 Transform3::rotate_inverse(const Vec3& v) const {
  const auto& r = rotation;
  return {r[0] * v.x + r[3] * v.y + r[6] * v.z, r[1] * v.x + r[4] * v.y + r[7] * v.z,
          r[2] * v.x + r[5] * v.y + r[8] * v.z};
}

Vec3 Transform3::apply(const Vec3& p) const {
  const Vec3 r = rotate(p);
  return {r.x + translation.x, r.y + translation.y, r.z + translation.z};
}

Vec3 Transform3::apply_inverse(const Vec3& p) const {
  return rotate_inverse({p.x - translation.x, p.y - translation.y, p.z - translation.z});
}

Transform3 to_transform(const msg::Pose3& pose) {
  const double cr = std::cos(pose.roll_rad);
  const double sr = std::sin(pose.roll_rad);
  const double cp = std::cos(pose.pitch_rad);
  const double sp = std::sin(pose.pitch_rad);
  const double cy = std::cos(pose.yaw_rad);
  const double sy = std::sin(pose.yaw_rad);
  Transform3 t;
  // Rz(yaw) * Ry(pitch) * Rx(roll), multiplied out.
  // clang-format off
  t.rotation = {cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,
                sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,
                -sp,     cp * sr,                cp * cr};
  // clang-format on
  t.translation = {pose.x_m, pose.y_m, pose.z_m};
  return t;
}

Transform3 compose(const Transform3& a_from_b, const Transform3& b_from_c) {
  Transform3 out;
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

msg::Box3 box_to_child(const msg::Box3& box_in_parent, const Transform3& parent_from_child) {
  msg::Box3 out = box_in_parent;
  const Vec3 c =
      parent_from_child.apply_inverse({box_in_parent.x_m, box_in_parent.y_m, box_in_parent.z_m});
  out.x_m = c.x;
  out.y_m = c.y;
  out.z_m = c.z;
  const Vec3 heading = parent_from_child.rotate_inverse(
      {std::cos(box_in_parent.yaw_rad), std::sin(box_in_parent.yaw_rad), 0.0});
  out.yaw_rad = std::atan2(heading.y, heading.x);
  return out;
}

msg::Box3 box_to_parent(const msg::Box3& box_in_child, const Transform3& parent_from_child) {
  msg::Box3 out = box_in_child;
  const Vec3 c = parent_from_child.apply({box_in_child.x_m, box_in_child.y_m, box_in_child.z_m});
  out.x_m = c.x;
  out.y_m = c.y;
  out.z_m = c.z;
  // The heading lies in the plane spanned by the child's z axis and its azimuth
  // direction d; that plane's normal is z x d. The heading is the horizontal direction
  // in it (parent z x normal), on the side of d.
  const double cy = std::cos(box_in_child.yaw_rad);
  const double sy = std::sin(box_in_child.yaw_rad);
  const Vec3 d = parent_from_child.rotate({cy, sy, 0.0});
  const Vec3 n = parent_from_child.rotate({-sy, cy, 0.0});
  Vec3 h{-n.y, n.x, 0.0};
  if (std::hypot(h.x, h.y) < 1e-12) h = {d.x, d.y, 0.0};  // frame tilted by 90 deg
  if (dot(h, d) < 0.0) h = {-h.x, -h.y, 0.0};
  out.yaw_rad = std::atan2(h.y, h.x);
  return out;
}

}  // namespace cooperrisk::geometry
