// Rigid-transform arithmetic for the CARLA / right-handed conventions. The rotation of a
// pose is composed from the three elementary rotations (carla_transform.hpp derives the
// signs) rather than written out as a closed-form matrix, so the convention is visible.
#include "cooperrisk/io/carla_transform.hpp"

#include <algorithm>
#include <cmath>

namespace cooperrisk::io {
namespace {

using Mat3 = std::array<std::array<double, 3>, 3>;

Mat3 rot_x(double a) {
  const double c = std::cos(a);
  const double s = std::sin(a);
  return {{{1, 0, 0}, {0, c, -s}, {0, s, c}}};
}

Mat3 rot_y(double a) {
  const double c = std::cos(a);
  const double s = std::sin(a);
  return {{{c, 0, s}, {0, 1, 0}, {-s, 0, c}}};
}

Mat3 rot_z(double a) {
  const double c = std::cos(a);
  const double s = std::sin(a);
  return {{{c, -s, 0}, {s, c, 0}, {0, 0, 1}}};
}

Mat3 mul(const Mat3& a, const Mat3& b) {
  Mat3 r{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 3; ++k) r[i][j] += a[i][k] * b[k][j];
    }
  }
  return r;
}

// Rz(yaw) * Ry(pitch) * Rx(roll) decomposed: {roll, pitch, yaw}.
std::array<double, 3> zyx_angles(const Transform3& t) {
  const auto& m = t.m;
  const double sp = std::clamp(-m[2][0], -1.0, 1.0);
  if (std::abs(sp) >= 1.0 - 1e-12) {
    // Gimbal lock: only yaw - roll (or yaw + roll) is defined; put it all into yaw.
    return {0.0, std::asin(sp), std::atan2(-m[0][1], m[1][1])};
  }
  return {std::atan2(m[2][1], m[2][2]), std::asin(sp), std::atan2(m[1][0], m[0][0])};
}

constexpr std::array<double, 4> kMirror = {1.0, -1.0, 1.0, 1.0};

}  // namespace

Transform3 operator*(const Transform3& a, const Transform3& b) {
  Transform3 r;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      double sum = 0.0;
      for (int k = 0; k < 4; ++k) sum += a.m[i][k] * b.m[k][j];
      r.m[i][j] = sum;
    }
  }
  return r;
}

Transform3 inverse(const Transform3& t) {
  Transform3 r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r.m[i][j] = t.m[j][i];
  }
  for (int i = 0; i < 3; ++i) {
    r.m[i][3] = -(r.m[i][0] * t.m[0][3] + r.m[i][1] * t.m[1][3] + r.m[i][2] * t.m[2][3]);
  }
  return r;
}

Vec3 apply(const Transform3& t, const Vec3& p) {
  const auto& m = t.m;
  return {m[0][0] * p.x + m[0][1] * p.y + m[0][2] * p.z + m[0][3],
          m[1][0] * p.x + m[1][1] * p.y + m[1][2] * p.z + m[1][3],
          m[2][0] * p.x + m[2][1] * p.y + m[2][2] * p.z + m[2][3]};
}

double max_abs_difference(const Transform3& a, const Transform3& b) {
  double d = 0.0;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) d = std::max(d, std::abs(a.m[i][j] - b.m[i][j]));
  }
  return d;
}

Transform3 pose_to_world(const msg::Pose3& pose, AxisConvention convention) {
  // kCarla: UE4's pitch is nose-up and roll right-side-down about a y-right axis, which
  // are rotations by -pitch and -roll in the textbook sense (see the header).
  const double sign = convention == AxisConvention::kCarla ? -1.0 : 1.0;
  const Mat3 r =
      mul(rot_z(pose.yaw_rad), mul(rot_y(sign * pose.pitch_rad), rot_x(sign * pose.roll_rad)));
  Transform3 t;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) t.m[i][j] = r[i][j];
  }
  t.m[0][3] = pose.x_m;
  t.m[1][3] = pose.y_m;
  t.m[2][3] = pose.z_m;
  return t;
}

msg::Pose3 matrix_to_pose(const Transform3& t, AxisConvention convention) {
  const auto [roll, pitch, yaw] = zyx_angles(t);
  const double sign = convention == AxisConvention::kCarla ? -1.0 : 1.0;
  return {t.m[0][3], t.m[1][3], t.m[2][3], sign * roll, sign * pitch, yaw};
}

Transform3 x1_to_x2(const msg::Pose3& x1, const msg::Pose3& x2, AxisConvention convention) {
  return inverse(pose_to_world(x2, convention)) * pose_to_world(x1, convention);
}

Vec3 mirror_y(const Vec3& p) { return {p.x, -p.y, p.z}; }

msg::Pose3 mirror_y(const msg::Pose3& pose) {
  return {pose.x_m, -pose.y_m, pose.z_m, pose.roll_rad, -pose.pitch_rad, -pose.yaw_rad};
}

msg::Box3 mirror_y(const msg::Box3& box) {
  msg::Box3 b = box;
  b.y_m = -b.y_m;
  b.yaw_rad = -b.yaw_rad;
  return b;
}

Transform3 mirror_y(const Transform3& t) {
  Transform3 r;
  for (std::size_t i = 0; i < 4; ++i) {
    for (std::size_t j = 0; j < 4; ++j) r.m[i][j] = kMirror[i] * kMirror[j] * t.m[i][j];
  }
  return r;
}

msg::Box3 transform_box(const Transform3& a_to_b, const msg::Box3& box) {
  const Vec3 c = apply(a_to_b, {box.x_m, box.y_m, box.z_m});
  const auto& m = a_to_b.m;
  const double cx = std::cos(box.yaw_rad);
  const double sy = std::sin(box.yaw_rad);
  msg::Box3 out = box;
  out.x_m = c.x;
  out.y_m = c.y;
  out.z_m = c.z;
  out.yaw_rad = std::atan2(m[1][0] * cx + m[1][1] * sy, m[0][0] * cx + m[0][1] * sy);
  return out;
}

}  // namespace cooperrisk::io
