// ReferencePath: resampling, heading and curvature, projection and the straight
// extensions, against closed forms (a straight line and a circular arc).
#include "cooperrisk/planner/reference_path.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace cooperrisk::planner {
namespace {

std::vector<map::Point2> arc(double radius, double from_rad, double to_rad, int n) {
  std::vector<map::Point2> p;
  for (int i = 0; i <= n; ++i) {
    const double a = from_rad + (to_rad - from_rad) * i / n;
    p.push_back({radius * std::cos(a), radius * std::sin(a)});
  }
  return p;
}

TEST(ReferencePath, StraightLineRoundTripsAndExtends) {
  std::string error;
  const auto path = ReferencePath::create({{0, 0}, {10, 10}}, &error);
  ASSERT_TRUE(path) << error;
  EXPECT_NEAR(path->length_m(), std::sqrt(200.0), 1e-9);
  const PathPoint mid = path->at(5.0);
  EXPECT_NEAR(mid.heading_rad, std::numbers::pi / 4, 1e-9);
  EXPECT_NEAR(mid.curvature_1pm, 0.0, 1e-9);
  const map::Point2 w = path->to_world(3.0, 2.0);
  const PathCoordinates c = path->project(w.x_m, w.y_m);
  EXPECT_NEAR(c.s_m, 3.0, 1e-9);
  EXPECT_NEAR(c.l_m, 2.0, 1e-9);  // left of the direction of travel
  const PathPoint beyond = path->at(path->length_m() + 5.0);
  EXPECT_NEAR(beyond.x_m, 10 + 5 / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(beyond.y_m, 10 + 5 / std::sqrt(2.0), 1e-9);
  const PathPoint before = path->at(-2.0);
  EXPECT_NEAR(before.x_m, -2 / std::sqrt(2.0), 1e-9);
}

TEST(ReferencePath, ArcHasCurvatureOneOverRadius) {
  std::string error;
  const double r = 15.0;  // a left turn of a junction
  const auto path = ReferencePath::create(arc(r, -std::numbers::pi / 2, 0.0, 40), &error);
  ASSERT_TRUE(path) << error;
  EXPECT_NEAR(path->length_m(), r * std::numbers::pi / 2, 0.05);
  // Away from the ends (the smoothing window is cut there) the curvature is 1/r.
  for (double s = 4.0; s < path->length_m() - 4.0; s += 1.0) {
    EXPECT_NEAR(path->at(s).curvature_1pm, 1.0 / r, 0.01 / r) << "s = " << s;
    const PathPoint p = path->at(s);
    const double angle = std::atan2(p.y_m, p.x_m);
    EXPECT_NEAR(p.heading_rad, angle + std::numbers::pi / 2, 0.01) << "s = " << s;
  }
  // A point 1 m inside the turn has l = +1 (left).
  const PathPoint p = path->at(10.0);
  const PathCoordinates c = path->project(p.x_m * (r - 1) / r, p.y_m * (r - 1) / r);
  EXPECT_NEAR(c.l_m, 1.0, 0.01);
  EXPECT_NEAR(c.s_m, 10.0, 0.05);
}

TEST(ReferencePath, RejectsDegenerateInput) {
  std::string error;
  EXPECT_FALSE(ReferencePath::create({{1, 1}, {1, 1}}, &error));
  EXPECT_NE(error.find("two distinct"), std::string::npos) << error;
  EXPECT_FALSE(ReferencePath::create({{0, 0}, {std::nan(""), 1}}, &error));
  EXPECT_FALSE(ReferencePath::create({{0, 0}, {1, 1}}, ReferencePathOptions{0.0, 2.0}, &error));
  EXPECT_NE(error.find("spacing_m"), std::string::npos) << error;
}

}  // namespace
}  // namespace cooperrisk::planner
