#include "cooperrisk/geometry/polygon.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace cooperrisk::geometry {
namespace {

TEST(PolygonTest, ShoelaceSignFollowsOrientation) {
  const Polygon ccw{{0.0, 0.0}, {3.0, 0.0}, {3.0, 2.0}, {0.0, 2.0}};
  const Polygon cw{{0.0, 0.0}, {0.0, 2.0}, {3.0, 2.0}, {3.0, 0.0}};
  EXPECT_DOUBLE_EQ(signed_area(ccw), 6.0);
  EXPECT_DOUBLE_EQ(signed_area(cw), -6.0);
  EXPECT_DOUBLE_EQ(polygon_area(cw), 6.0);
  EXPECT_DOUBLE_EQ(signed_area({{0.0, 0.0}, {1.0, 1.0}}), 0.0);
  // Non-convex L: a 2 x 2 square without its 1 x 1 top-right quarter.
  const Polygon l{{0.0, 0.0}, {2.0, 0.0}, {2.0, 1.0}, {1.0, 1.0}, {1.0, 2.0}, {0.0, 2.0}};
  EXPECT_DOUBLE_EQ(signed_area(l), 3.0);
}

TEST(PolygonTest, ShoelaceKeepsDigitsFarFromTheOrigin) {
  const double o = 1e7;
  const Polygon p{{o, o}, {o + 0.1, o}, {o + 0.1, o + 0.1}, {o, o + 0.1}};
  EXPECT_NEAR(signed_area(p), 0.01, 1e-9);
}

TEST(PolygonTest, ClipTriangleBySquare) {
  const Polygon square{{0.0, 0.0}, {2.0, 0.0}, {2.0, 2.0}, {0.0, 2.0}};
  // Triangle (1,1) (3,1) (1,3) below x + y = 4: inside the square it is the unit
  // square [1, 2]^2, which lies wholly below that line.
  const Polygon tri{{1.0, 1.0}, {3.0, 1.0}, {1.0, 3.0}};
  EXPECT_DOUBLE_EQ(polygon_area(clip_convex(tri, square)), 1.0);
  // Triangle (1,0) (3,0) (1,2) below x + y = 3: inside x <= 2 the trapezoid
  // integral over x in [1, 2] of (3 - x) = 1.5.
  const Polygon tri2{{1.0, 0.0}, {3.0, 0.0}, {1.0, 2.0}};
  EXPECT_DOUBLE_EQ(polygon_area(clip_convex(tri2, square)), 1.5);
}

TEST(PolygonTest, ClipNonConvexSubjectKeepsArea) {
  const Polygon l{{0.0, 0.0}, {2.0, 0.0}, {2.0, 1.0}, {1.0, 1.0}, {1.0, 2.0}, {0.0, 2.0}};
  const Polygon clip{{0.5, -1.0}, {3.0, -1.0}, {3.0, 3.0}, {0.5, 3.0}};  // x >= 0.5
  // L minus the strip x < 0.5 (area 1): 2.
  EXPECT_DOUBLE_EQ(polygon_area(clip_convex(l, clip)), 2.0);
}

TEST(PolygonTest, ClipDisjointAndDegenerate) {
  const Polygon square{{0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}, {0.0, 1.0}};
  const Polygon far{{5.0, 5.0}, {6.0, 5.0}, {6.0, 6.0}, {5.0, 6.0}};
  EXPECT_TRUE(clip_convex(far, square).empty());
  EXPECT_TRUE(clip_convex(square, {{0.0, 0.0}, {1.0, 1.0}}).empty());
  // Sharing only an edge: zero area.
  const Polygon touching{{1.0, 0.0}, {2.0, 0.0}, {2.0, 1.0}, {1.0, 1.0}};
  EXPECT_DOUBLE_EQ(polygon_area(clip_convex(touching, square)), 0.0);
}

TEST(PolygonTest, ContainmentAndBoundaryDistance) {
  // Non-convex L: a 2 x 2 square without its top-right quarter, clockwise.
  const Polygon l{{0.0, 0.0}, {0.0, 2.0}, {1.0, 2.0}, {1.0, 1.0}, {2.0, 1.0}, {2.0, 0.0}};
  EXPECT_TRUE(contains(l, {0.5, 0.5}));
  EXPECT_TRUE(contains(l, {0.5, 1.5}));
  EXPECT_FALSE(contains(l, {1.5, 1.5}));  // the missing quarter
  EXPECT_FALSE(contains(l, {-0.1, 0.5}));
  EXPECT_FALSE(contains({}, {0.0, 0.0}));
  EXPECT_NEAR(distance_to_boundary(l, {0.5, 0.5}), 0.5, 1e-12);
  EXPECT_NEAR(distance_to_boundary(l, {1.5, 1.5}), 0.5, 1e-12);  // to the inner edges
  EXPECT_NEAR(distance_to_boundary(l, {3.0, 4.0}), std::hypot(2.0, 2.0), 1e-12);  // to (1, 2)
  EXPECT_NEAR(distance_to_boundary(l, {1.0, 0.0}), 0.0, 1e-12);
  EXPECT_TRUE(std::isinf(distance_to_boundary({}, {0.0, 0.0})));
  EXPECT_NEAR(distance_to_boundary({{1.0, 1.0}}, {4.0, 5.0}), 5.0, 1e-12);
}

TEST(PolygonTest, BoxCornersCounterClockwiseFromFrontRight) {
  const msg::Box3 box{10.0, 5.0, 0.0, 4.0, 2.0, 1.5, std::numbers::pi / 2.0};
  const auto c = box_corners(box);
  // Heading +y: front-right is (10 + 1, 5 + 2).
  EXPECT_NEAR(c[0].x, 11.0, 1e-12);
  EXPECT_NEAR(c[0].y, 7.0, 1e-12);
  EXPECT_NEAR(c[1].x, 9.0, 1e-12);
  EXPECT_NEAR(c[1].y, 7.0, 1e-12);
  EXPECT_NEAR(c[2].x, 9.0, 1e-12);
  EXPECT_NEAR(c[2].y, 3.0, 1e-12);
  EXPECT_NEAR(signed_area(box_polygon(box)), 8.0, 1e-12);
}

}  // namespace
}  // namespace cooperrisk::geometry
