// Tests of the CARLA / right-handed transforms against hand-computed values and, for
// random poses, against independent oracles (the closed-form UE4 matrix written out
// element by element, inverse identities, the mirror relations).
#include "cooperrisk/io/carla_transform.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace cooperrisk::io {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kTol = 1e-9;

msg::Pose3 pose(double x, double y, double z, double roll_deg, double pitch_deg, double yaw_deg) {
  return {x, y, z, roll_deg * kDeg, pitch_deg * kDeg, yaw_deg * kDeg};
}

void expect_near(const Vec3& a, const Vec3& b, double tol = kTol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

msg::Pose3 random_pose(std::mt19937& rng) {
  std::uniform_real_distribution<double> pos(-300.0, 300.0);
  std::uniform_real_distribution<double> angle(-180.0, 180.0);
  std::uniform_real_distribution<double> tilt(-60.0, 60.0);
  return pose(pos(rng), pos(rng), pos(rng) / 10.0, tilt(rng), tilt(rng), angle(rng));
}

TEST(CarlaTransform, SingleAxisRotationsFollowUe4Conventions) {
  const auto c = AxisConvention::kCarla;
  // Yaw +90: forward (+x) turns to +y (to the right in CARLA's left-handed frame).
  expect_near(apply(pose_to_world(pose(0, 0, 0, 0, 0, 90), c), {1, 0, 0}), {0, 1, 0});
  // Pitch +90: nose up, forward turns to +z.
  expect_near(apply(pose_to_world(pose(0, 0, 0, 0, 90, 0), c), {1, 0, 0}), {0, 0, 1});
  // Roll +90: the roof (+z) tips to +y (right side down).
  expect_near(apply(pose_to_world(pose(0, 0, 0, 90, 0, 0), c), {0, 0, 1}), {0, 1, 0});
  // Right-handed (REP-103): pitch +90 is nose down, roll +90 tips the roof to -y (right).
  const auto r = AxisConvention::kRightHanded;
  expect_near(apply(pose_to_world(pose(0, 0, 0, 0, 90, 0), r), {1, 0, 0}), {0, 0, -1});
  expect_near(apply(pose_to_world(pose(0, 0, 0, 90, 0, 0), r), {0, 0, 1}), {0, -1, 0});
  expect_near(apply(pose_to_world(pose(0, 0, 0, 0, 0, 90), r), {1, 0, 0}), {0, 1, 0});
}

TEST(CarlaTransform, MatchesTheClosedFormUe4Matrix) {
  // The product Rz(yaw) Ry(-pitch) Rx(-roll) multiplied out by hand.
  std::mt19937 rng(7);
  for (int i = 0; i < 200; ++i) {
    const auto p = random_pose(rng);
    const double cr = std::cos(p.roll_rad), sr = std::sin(p.roll_rad);
    const double cp = std::cos(p.pitch_rad), sp = std::sin(p.pitch_rad);
    const double cy = std::cos(p.yaw_rad), sy = std::sin(p.yaw_rad);
    Transform3 expected;
    expected.m = {{{cp * cy, cy * sp * sr - sy * cr, -cy * sp * cr - sy * sr, p.x_m},
                   {sy * cp, sy * sp * sr + cy * cr, -sy * sp * cr + cy * sr, p.y_m},
                   {sp, -cp * sr, cp * cr, p.z_m},
                   {0, 0, 0, 1}}};
    EXPECT_LT(max_abs_difference(pose_to_world(p, AxisConvention::kCarla), expected), 1e-12);
  }
}

TEST(CarlaTransform, BoxSeenFromAnAgentWithYaw90LandsAtTheHandComputedPosition) {
  // Agent LiDAR at (10, 20, 2), yaw 90, pitch 0 (CARLA). A box centre at (13, 25, 1.2):
  // offset (3, 5, -0.8); the agent's x axis is world +y and its y axis world -x, so in the
  // agent frame x = 5 (ahead), y = -3 (3 m to the LEFT: CARLA's y points right), z = -0.8.
  const auto agent = pose(10, 20, 2, 0, 0, 90);
  const Transform3 world_to_agent = inverse(pose_to_world(agent, AxisConvention::kCarla));
  const msg::Box3 box{13, 25, 1.2, 4.8, 2.0, 1.5, 100 * kDeg};
  const msg::Box3 local = transform_box(world_to_agent, box);
  EXPECT_NEAR(local.x_m, 5.0, kTol);
  EXPECT_NEAR(local.y_m, -3.0, kTol);
  EXPECT_NEAR(local.z_m, -0.8, kTol);
  EXPECT_NEAR(local.yaw_rad, 10 * kDeg, kTol);
  EXPECT_EQ(local.length_m, 4.8);

  // The same scene mirrored into the right-handed frame: the box is on the left, y > 0.
  const Transform3 rh_world_to_agent =
      inverse(pose_to_world(mirror_y(agent), AxisConvention::kRightHanded));
  const msg::Box3 rh = transform_box(rh_world_to_agent, mirror_y(box));
  EXPECT_NEAR(rh.x_m, 5.0, kTol);
  EXPECT_NEAR(rh.y_m, 3.0, kTol);
  EXPECT_NEAR(rh.z_m, -0.8, kTol);
  EXPECT_NEAR(rh.yaw_rad, -10 * kDeg, kTol);
}

TEST(CarlaTransform, PitchedUpSensorSeesALevelPointBelowItsAxis) {
  // Sensor at the origin pitched 30 deg nose-up (CARLA). A level point 10 m ahead is at
  // (10 cos 30, 0, -10 sin 30) in the sensor frame.
  const Transform3 w2s = inverse(pose_to_world(pose(0, 0, 0, 0, 30, 0), AxisConvention::kCarla));
  expect_near(apply(w2s, {10, 0, 0}), {10 * std::cos(30 * kDeg), 0, -5.0});
}

TEST(CarlaTransform, X1ToX2ComposedWithX2ToX1IsIdentity) {
  std::mt19937 rng(11);
  for (const auto c : {AxisConvention::kCarla, AxisConvention::kRightHanded}) {
    for (int i = 0; i < 200; ++i) {
      const auto a = random_pose(rng);
      const auto b = random_pose(rng);
      EXPECT_LT(max_abs_difference(x1_to_x2(a, b, c) * x1_to_x2(b, a, c), Transform3{}), 1e-9);
      // x1_to_x2 maps a point given in a's frame to the same world point seen from b.
      const Vec3 p{1.5, -2.0, 0.7};
      expect_near(apply(pose_to_world(b, c), apply(x1_to_x2(a, b, c), p)),
                  apply(pose_to_world(a, c), p), 1e-9);
    }
  }
}

TEST(CarlaTransform, MirrorMapsCarlaMatricesToRightHandedOnes) {
  std::mt19937 rng(13);
  for (int i = 0; i < 200; ++i) {
    const auto a = random_pose(rng);
    const auto b = random_pose(rng);
    // S T_carla(p) S == T_rh(mirror(p)): the pose-number rule (y, pitch, yaw negated) is
    // the matrix mirror.
    EXPECT_LT(max_abs_difference(mirror_y(pose_to_world(a, AxisConvention::kCarla)),
                                 pose_to_world(mirror_y(a), AxisConvention::kRightHanded)),
              1e-12);
    // Relative transforms commute with the mirror.
    EXPECT_LT(max_abs_difference(mirror_y(x1_to_x2(a, b, AxisConvention::kCarla)),
                                 x1_to_x2(mirror_y(a), mirror_y(b), AxisConvention::kRightHanded)),
              1e-9);
    // Distances are preserved.
    const Vec3 p{3, 4, 5};
    const Vec3 q = apply(pose_to_world(a, AxisConvention::kCarla), p);
    const Vec3 q_rh = apply(pose_to_world(mirror_y(a), AxisConvention::kRightHanded), mirror_y(p));
    expect_near(mirror_y(q), q_rh, 1e-9);
  }
  // The mirror is its own inverse.
  const auto p = pose(1, 2, 3, 4, 5, 6);
  EXPECT_EQ(mirror_y(mirror_y(p)), p);
}

TEST(CarlaTransform, MatrixToPoseInvertsPoseToWorld) {
  std::mt19937 rng(17);
  for (const auto c : {AxisConvention::kCarla, AxisConvention::kRightHanded}) {
    for (int i = 0; i < 200; ++i) {
      const auto p = random_pose(rng);  // |pitch| < 90: the decomposition is unique
      const auto q = matrix_to_pose(pose_to_world(p, c), c);
      EXPECT_NEAR(q.x_m, p.x_m, 1e-9);
      EXPECT_NEAR(q.y_m, p.y_m, 1e-9);
      EXPECT_NEAR(q.z_m, p.z_m, 1e-9);
      EXPECT_NEAR(q.roll_rad, p.roll_rad, 1e-9);
      EXPECT_NEAR(q.pitch_rad, p.pitch_rad, 1e-9);
      EXPECT_NEAR(q.yaw_rad, p.yaw_rad, 1e-9);
    }
    // Gimbal lock: the rotation is still reproduced.
    const auto g = pose(0, 0, 0, 20, 90, 50);
    EXPECT_LT(max_abs_difference(pose_to_world(matrix_to_pose(pose_to_world(g, c), c), c),
                                 pose_to_world(g, c)),
              1e-9);
  }
}

TEST(CarlaTransform, InverseUndoesTheTransform) {
  std::mt19937 rng(19);
  for (int i = 0; i < 100; ++i) {
    const auto t = pose_to_world(random_pose(rng), AxisConvention::kCarla);
    EXPECT_LT(max_abs_difference(inverse(t) * t, Transform3{}), 1e-9);
    EXPECT_LT(max_abs_difference(t * inverse(t), Transform3{}), 1e-9);
  }
}

}  // namespace
}  // namespace cooperrisk::io
