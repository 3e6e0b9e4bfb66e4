#include "cooperrisk/geometry/transform.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace cooperrisk::geometry {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double wrap(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

TEST(TransformTest, LevelFrameIsThePlanarRigidTransform) {
  // Child at (1, 2, 3) turned by 90 deg: child +x is parent +y.
  const Transform3 t = to_transform({1.0, 2.0, 3.0, 0.0, 0.0, 90.0 * kDeg});
  const msg::Box3 in_child{10.0, 0.0, -2.0, 4.5, 1.8, 1.5, 0.3};
  const msg::Box3 p = box_to_parent(in_child, t);
  EXPECT_NEAR(p.x_m, 1.0, 1e-12);
  EXPECT_NEAR(p.y_m, 12.0, 1e-12);
  EXPECT_NEAR(p.z_m, 1.0, 1e-12);
  EXPECT_NEAR(wrap(p.yaw_rad - (0.3 + 90.0 * kDeg)), 0.0, 1e-12);
  EXPECT_EQ(p.length_m, 4.5);
  EXPECT_EQ(p.width_m, 1.8);
  EXPECT_EQ(p.height_m, 1.5);
  const msg::Box3 back = box_to_child(p, t);
  EXPECT_NEAR(back.x_m, 10.0, 1e-12);
  EXPECT_NEAR(wrap(back.yaw_rad - 0.3), 0.0, 1e-12);
}

TEST(TransformTest, PitchedSensorSeesTheProjectedHeading) {
  // Roadside LiDAR 5 m up, pitched 6 deg down. A box heading 45 deg in the parent has
  // heading (cos p cos 45, sin 45, sin p cos 45) in the sensor: azimuth atan(1 / cos 6).
  const Transform3 t = to_transform({0.0, 0.0, 5.0, 0.0, 6.0 * kDeg, 0.0});
  const msg::Box3 world{20.0, 0.0, 0.75, 4.5, 1.8, 1.5, 45.0 * kDeg};
  const msg::Box3 s = box_to_child(world, t);
  EXPECT_NEAR(s.yaw_rad, std::atan(1.0 / std::cos(6.0 * kDeg)), 1e-12);
  // Centre: offset (20, 0, -4.25) rotated by Ry(6 deg)^T.
  const double c = std::cos(6.0 * kDeg);
  const double sn = std::sin(6.0 * kDeg);
  EXPECT_NEAR(s.x_m, c * 20.0 + sn * 4.25, 1e-12);
  EXPECT_NEAR(s.z_m, sn * 20.0 - c * 4.25, 1e-12);
  const msg::Box3 back = box_to_parent(s, t);
  EXPECT_NEAR(back.x_m, 20.0, 1e-12);
  EXPECT_NEAR(back.z_m, 0.75, 1e-12);
  EXPECT_NEAR(wrap(back.yaw_rad - 45.0 * kDeg), 0.0, 1e-12);
}

TEST(TransformTest, RoundTripOnRandomTiltedFrames) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(-50.0, 50.0);
  std::uniform_real_distribution<double> tilt(-40.0 * kDeg, 40.0 * kDeg);
  std::uniform_real_distribution<double> yaw(-std::numbers::pi, std::numbers::pi);
  for (int i = 0; i < 200; ++i) {
    const Transform3 t =
        to_transform({pos(rng), pos(rng), pos(rng), tilt(rng), tilt(rng), yaw(rng)});
    const msg::Box3 world{pos(rng), pos(rng), pos(rng), 4.0, 2.0, 1.5, yaw(rng)};
    const msg::Box3 back = box_to_parent(box_to_child(world, t), t);
    EXPECT_NEAR(back.x_m, world.x_m, 1e-9);
    EXPECT_NEAR(back.y_m, world.y_m, 1e-9);
    EXPECT_NEAR(back.z_m, world.z_m, 1e-9);
    EXPECT_NEAR(wrap(back.yaw_rad - world.yaw_rad), 0.0, 1e-9);
  }
}

TEST(TransformTest, ComposeAppliesTheRightFactorFirst) {
  const Transform3 a = to_transform({1.0, 0.0, 0.0, 0.0, 0.0, 90.0 * kDeg});
  const Transform3 b = to_transform({2.0, 0.0, 0.0, 0.0, 0.0, 0.0});
  const Vec3 p = compose(a, b).apply({0.0, 0.0, 0.0});
  // b moves the origin to (2, 0); a turns it to (0, 2) and shifts by (1, 0).
  EXPECT_NEAR(p.x, 1.0, 1e-12);
  EXPECT_NEAR(p.y, 2.0, 1e-12);
  const Vec3 q = a.apply_inverse(a.apply({3.0, -4.0, 5.0}));
  EXPECT_NEAR(q.x, 3.0, 1e-12);
  EXPECT_NEAR(q.y, -4.0, 1e-12);
  EXPECT_NEAR(q.z, 5.0, 1e-12);
}

}  // namespace
}  // namespace cooperrisk::geometry
