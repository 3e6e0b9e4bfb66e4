#include "cooperrisk/geometry/bev_iou.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

namespace cooperrisk::geometry {
namespace {

constexpr double kPi = std::numbers::pi;

msg::Box3 box(double x, double y, double length, double width, double yaw) {
  return {x, y, 0.0, length, width, 1.5, yaw};
}

TEST(BevIouTest, IdenticalBoxesGiveOne) {
  const msg::Box3 a = box(3.0, -2.0, 4.5, 1.8, 0.7);
  EXPECT_NEAR(bev_iou(a, a), 1.0, 1e-12);
  // A heading flipped by pi is the same footprint.
  EXPECT_NEAR(bev_iou(a, box(3.0, -2.0, 4.5, 1.8, 0.7 + kPi)), 1.0, 1e-12);
  // Height and z do not matter in BEV.
  msg::Box3 b = a;
  b.z_m = 10.0;
  b.height_m = 0.1;
  EXPECT_NEAR(bev_iou(a, b), 1.0, 1e-12);
}

TEST(BevIouTest, HalfShiftedGivesOneThird) {
  // 2 x 2 squares, one shifted by half its side: 2 / (4 + 4 - 2).
  EXPECT_NEAR(bev_iou(box(0.0, 0.0, 2.0, 2.0, 0.0), box(1.0, 0.0, 2.0, 2.0, 0.0)), 1.0 / 3.0,
              1e-12);
  // The same along the heading of a rotated pair.
  const double c = std::cos(0.4);
  const double s = std::sin(0.4);
  EXPECT_NEAR(bev_iou(box(0.0, 0.0, 4.0, 1.0, 0.4), box(2.0 * c, 2.0 * s, 4.0, 1.0, 0.4)),
              1.0 / 3.0, 1e-12);
}

TEST(BevIouTest, CrossedRectanglesGiveOneThird) {
  // 4 x 2 and the same turned by 90 deg: the 2 x 2 middle over 8 + 8 - 4.
  EXPECT_NEAR(bev_iou(box(0.0, 0.0, 4.0, 2.0, 0.0), box(0.0, 0.0, 4.0, 2.0, kPi / 2.0)), 1.0 / 3.0,
              1e-12);
}

TEST(BevIouTest, SquareTurned45DegreesInASquare) {
  // Same 2 x 2 square turned by 45 deg about the same centre: the octagon is the square
  // minus four corner triangles with legs 2 - sqrt 2, area 8 sqrt 2 - 8; IoU = 1/sqrt 2.
  const double octagon = 8.0 * std::sqrt(2.0) - 8.0;
  const msg::Box3 a = box(0.0, 0.0, 2.0, 2.0, 0.0);
  const msg::Box3 b = box(0.0, 0.0, 2.0, 2.0, kPi / 4.0);
  EXPECT_NEAR(bev_intersection_area(a, b), octagon, 1e-12);
  EXPECT_NEAR(bev_iou(a, b), 1.0 / std::sqrt(2.0), 1e-12);
  // A 2 x 2 square turned by 45 deg (diagonal 2 sqrt 2 < 4) inside a 4 x 4 square.
  EXPECT_NEAR(bev_iou(box(0.0, 0.0, 4.0, 4.0, 0.0), b), 4.0 / 16.0, 1e-12);
}

TEST(BevIouTest, DisjointAndTouchingGiveZero) {
  EXPECT_DOUBLE_EQ(bev_iou(box(0.0, 0.0, 2.0, 2.0, 0.0), box(10.0, 0.0, 2.0, 2.0, 0.3)), 0.0);
  // Bounding circles overlap (centres 2.51 m apart, radii sqrt 2), footprints do not:
  // 2 x 2 at the origin and a 45 deg square at (d, d), the diamond |x - d| + |y - d| <=
  // sqrt 2, whose facing edge passes 0.1 m beyond the corner (1, 1).
  const double d = 1.0 + 1.1 / std::sqrt(2.0);
  EXPECT_DOUBLE_EQ(bev_iou(box(0.0, 0.0, 2.0, 2.0, 0.0), box(d, d, 2.0, 2.0, kPi / 4.0)), 0.0);
  // Sharing an edge.
  EXPECT_DOUBLE_EQ(bev_iou(box(0.0, 0.0, 2.0, 2.0, 0.0), box(2.0, 0.0, 2.0, 2.0, 0.0)), 0.0);
}

TEST(BevIouTest, DegenerateAndInvalidBoxesGiveZero) {
  const msg::Box3 a = box(0.0, 0.0, 2.0, 2.0, 0.0);
  EXPECT_DOUBLE_EQ(bev_iou(a, box(0.0, 0.0, 2.0, 0.0, 0.0)), 0.0);
  EXPECT_DOUBLE_EQ(bev_iou(box(0.0, 0.0, 0.0, 0.0, 0.0), box(0.0, 0.0, 0.0, 0.0, 0.0)), 0.0);
  EXPECT_DOUBLE_EQ(bev_iou(a, box(0.0, 0.0, -2.0, 2.0, 0.0)), 0.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_DOUBLE_EQ(bev_iou(a, box(nan, 0.0, 2.0, 2.0, 0.0)), 0.0);
  EXPECT_DOUBLE_EQ(bev_iou(a, box(0.0, 0.0, 2.0, 2.0, nan)), 0.0);
  EXPECT_DOUBLE_EQ(bev_iou(a, box(0.0, 0.0, std::numeric_limits<double>::infinity(), 2.0, 0.0)),
                   0.0);
  EXPECT_DOUBLE_EQ(bev_intersection_area(a, box(0.0, 0.0, 2.0, nan, 0.0)), 0.0);
}

TEST(BevIouTest, FarFromTheOriginKeepsPrecision) {
  const double o = 5e5;
  EXPECT_NEAR(bev_iou(box(o, o, 2.0, 2.0, 0.0), box(o + 1.0, o, 2.0, 2.0, 0.0)), 1.0 / 3.0, 1e-9);
}

// Monte Carlo oracle: uniform samples over a square holding both footprints, each
// tested against the boxes in their own frames (no polygon code involved).
bool inside(const msg::Box3& b, double x, double y) {
  const double dx = x - b.x_m;
  const double dy = y - b.y_m;
  const double c = std::cos(b.yaw_rad);
  const double s = std::sin(b.yaw_rad);
  return std::abs(c * dx + s * dy) <= 0.5 * b.length_m &&
         std::abs(-s * dx + c * dy) <= 0.5 * b.width_m;
}

double monte_carlo_iou(const msg::Box3& a, const msg::Box3& b, int samples, std::mt19937_64& rng) {
  const double ra = 0.5 * std::hypot(a.length_m, a.width_m);
  const double rb = 0.5 * std::hypot(b.length_m, b.width_m);
  const double x0 = std::min(a.x_m - ra, b.x_m - rb);
  const double x1 = std::max(a.x_m + ra, b.x_m + rb);
  const double y0 = std::min(a.y_m - ra, b.y_m - rb);
  const double y1 = std::max(a.y_m + ra, b.y_m + rb);
  std::uniform_real_distribution<double> ux(x0, x1);
  std::uniform_real_distribution<double> uy(y0, y1);
  int in_a = 0;
  int in_b = 0;
  int both = 0;
  for (int i = 0; i < samples; ++i) {
    const double x = ux(rng);
    const double y = uy(rng);
    const bool ia = inside(a, x, y);
    const bool ib = inside(b, x, y);
    in_a += ia ? 1 : 0;
    in_b += ib ? 1 : 0;
    both += (ia && ib) ? 1 : 0;
  }
  const int uni = in_a + in_b - both;
  return uni == 0 ? 0.0 : static_cast<double>(both) / uni;
}

TEST(BevIouTest, MatchesMonteCarloOnRandomBoxes) {
  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> centre(-1.5, 1.5);
  std::uniform_real_distribution<double> size(0.4, 6.0);
  std::uniform_real_distribution<double> yaw(-kPi, kPi);
  int overlapping = 0;
  for (int trial = 0; trial < 25; ++trial) {
    const msg::Box3 a = box(centre(rng), centre(rng), size(rng), size(rng), yaw(rng));
    const msg::Box3 b = box(centre(rng), centre(rng), size(rng), size(rng), yaw(rng));
    const double exact = bev_iou(a, b);
    const double mc = monte_carlo_iou(a, b, 200000, rng);
    overlapping += exact > 0.05 ? 1 : 0;
    EXPECT_NEAR(exact, mc, 0.01) << "a = (" << a.x_m << ", " << a.y_m << ", " << a.length_m << " x "
                                 << a.width_m << ", yaw " << a.yaw_rad << "), b = (" << b.x_m
                                 << ", " << b.y_m << ", " << b.length_m << " x " << b.width_m
                                 << ", yaw " << b.yaw_rad << ")";
    EXPECT_NEAR(exact, bev_iou(b, a), 1e-12);
  }
  EXPECT_GE(overlapping, 18);  // the oracle was exercised on real overlaps
}

}  // namespace
}  // namespace cooperrisk::geometry
