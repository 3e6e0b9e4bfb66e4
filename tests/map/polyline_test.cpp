#include "cooperrisk/map/polyline.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <vector>

namespace cooperrisk::map {
namespace {

constexpr double kPi = std::numbers::pi;

Polyline make(std::vector<Point2> pts) {
  auto line = Polyline::create(std::move(pts));
  EXPECT_TRUE(line.has_value());
  return *line;
}

TEST(Polyline, RejectsDegenerateInput) {
  EXPECT_FALSE(Polyline::create({}).has_value());
  EXPECT_FALSE(Polyline::create({{1.0, 2.0}}).has_value());
  EXPECT_FALSE(Polyline::create({{1.0, 2.0}, {1.0, 2.0}, {1.0, 2.0}}).has_value());
  EXPECT_FALSE(Polyline::create({{0.0, 0.0}, {std::nan(""), 1.0}}).has_value());
  EXPECT_FALSE(
      Polyline::create({{0.0, 0.0}, {std::numeric_limits<double>::infinity(), 1.0}}).has_value());
}

TEST(Polyline, DropsConsecutiveDuplicates) {
  const Polyline line = make({{0, 0}, {0, 0}, {3, 4}, {3, 4}, {3, 10}});
  ASSERT_EQ(line.points().size(), 3U);
  EXPECT_DOUBLE_EQ(line.length_m(), 11.0);
  EXPECT_DOUBLE_EQ(line.vertex_s_m(1), 5.0);
}

TEST(Polyline, PointAndHeadingAtKnownPlaces) {
  // L-shape: 10 m east, then 5 m north.
  const Polyline line = make({{0, 0}, {10, 0}, {10, 5}});
  EXPECT_DOUBLE_EQ(line.length_m(), 15.0);
  EXPECT_EQ(line.point_at(0.0), (Point2{0, 0}));
  EXPECT_EQ(line.point_at(4.0), (Point2{4, 0}));
  EXPECT_EQ(line.point_at(10.0), (Point2{10, 0}));
  EXPECT_EQ(line.point_at(12.5), (Point2{10, 2.5}));
  EXPECT_EQ(line.point_at(15.0), (Point2{10, 5}));
  EXPECT_EQ(line.point_at(-3.0), (Point2{0, 0}));   // clamped
  EXPECT_EQ(line.point_at(99.0), (Point2{10, 5}));  // clamped
  EXPECT_DOUBLE_EQ(line.heading_at(2.0), 0.0);
  EXPECT_DOUBLE_EQ(line.heading_at(10.0), kPi / 2);  // vertex: following segment
  EXPECT_DOUBLE_EQ(line.heading_at(14.0), kPi / 2);
  EXPECT_DOUBLE_EQ(line.heading_at(-1.0), 0.0);
  EXPECT_DOUBLE_EQ(line.heading_at(100.0), kPi / 2);
  const Polyline west = make({{0, 0}, {-1, 0}});
  EXPECT_NEAR(std::abs(west.heading_at(0.5)), kPi, 1e-12);
}

TEST(Polyline, ProjectStraightSegmentLeftAndRight) {
  const Polyline line = make({{0, 0}, {10, 0}});
  const Projection left = line.project({3, 2});
  EXPECT_DOUBLE_EQ(left.s_m, 3.0);
  EXPECT_DOUBLE_EQ(left.l_m, 2.0);
  EXPECT_DOUBLE_EQ(left.distance_m, 2.0);
  const Projection right = line.project({7, -1.5});
  EXPECT_DOUBLE_EQ(right.s_m, 7.0);
  EXPECT_DOUBLE_EQ(right.l_m, -1.5);
  EXPECT_DOUBLE_EQ(right.distance_m, 1.5);
  const Projection on = line.project({5, 0});
  EXPECT_DOUBLE_EQ(on.l_m, 0.0);
  EXPECT_DOUBLE_EQ(on.distance_m, 0.0);
  // Reversed direction flips the side.
  const Polyline back = make({{10, 0}, {0, 0}});
  EXPECT_DOUBLE_EQ(back.project({3, 2}).l_m, -2.0);
  EXPECT_DOUBLE_EQ(back.project({3, 2}).s_m, 7.0);
}

TEST(Polyline, ProjectBeyondBothEndsUsesExtendedSegments) {
  const Polyline line = make({{0, 0}, {10, 0}, {10, 5}});
  const Projection before = line.project({-3, 4});
  EXPECT_DOUBLE_EQ(before.s_m, -3.0);
  EXPECT_DOUBLE_EQ(before.l_m, 4.0);
  EXPECT_DOUBLE_EQ(before.distance_m, 5.0);  // to the first vertex, not the extension
  EXPECT_EQ(before.segment_index, 0U);
  const Projection after = line.project({9, 8});
  EXPECT_DOUBLE_EQ(after.s_m, 18.0);
  EXPECT_DOUBLE_EQ(after.l_m, 1.0);  // west of a north-going segment: left
  EXPECT_NEAR(after.distance_m, std::hypot(1.0, 3.0), 1e-12);
  EXPECT_EQ(after.segment_index, 1U);
}

TEST(Polyline, ProjectAtLShapeCorner) {
  const Polyline line = make({{0, 0}, {10, 0}, {10, 5}});  // left turn
  // Inside of the corner, closer to the second segment.
  const Projection inside = line.project({9, 2});
  EXPECT_DOUBLE_EQ(inside.s_m, 12.0);
  EXPECT_DOUBLE_EQ(inside.l_m, 1.0);
  EXPECT_EQ(inside.segment_index, 1U);
  // Outside of the corner: the vertex is closest; the point is on the right.
  const Projection outside = line.project({11, -1});
  EXPECT_DOUBLE_EQ(outside.s_m, 10.0);
  EXPECT_NEAR(outside.l_m, -std::sqrt(2.0), 1e-12);
  // Collinear with the first segment, beyond the corner: still right (bisector rule).
  const Projection collinear = line.project({12, 0});
  EXPECT_DOUBLE_EQ(collinear.s_m, 10.0);
  EXPECT_DOUBLE_EQ(collinear.l_m, -2.0);
}

// Dense-sampling oracle: the closest of points every <= 1 mm along the polyline.
struct OracleResult {
  double s_m, distance_m;
  double tangent_x, tangent_y, foot_x, foot_y;  // of the closest sample's segment
  // Closest distance on any other segment whose own closest sample is > 5 cm away in s
  // (then the answer could legitimately jump there).
  double runner_up_distance_m;
  // The closest sample is a vertex: its side is ambiguous (checked by hand cases).
  bool at_vertex;
};

OracleResult oracle(const std::vector<Point2>& pts, const Point2& p) {
  struct Sample {
    double s, d, tx, ty, x, y;
    bool end;
  };
  std::vector<Sample> per_segment;  // the closest sample of each segment
  double s0 = 0.0;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const double dx = pts[i + 1].x_m - pts[i].x_m;
    const double dy = pts[i + 1].y_m - pts[i].y_m;
    const double len = std::hypot(dx, dy);
    const auto n = static_cast<int>(std::ceil(len / 0.001));
    Sample best{0, std::numeric_limits<double>::infinity(), 0, 0, 0, 0, false};
    for (int k = 0; k <= n; ++k) {
      const double t = static_cast<double>(k) / n;
      const double x = pts[i].x_m + t * dx;
      const double y = pts[i].y_m + t * dy;
      const double d = std::hypot(p.x_m - x, p.y_m - y);
      if (d < best.d) best = {s0 + t * len, d, dx / len, dy / len, x, y, k == 0 || k == n};
    }
    per_segment.push_back(best);
    s0 += len;
  }
  std::size_t best = 0;
  for (std::size_t i = 1; i < per_segment.size(); ++i) {
    if (per_segment[i].d < per_segment[best].d) best = i;
  }
  double runner_up = std::numeric_limits<double>::infinity();
  for (const Sample& smp : per_segment) {
    if (std::abs(smp.s - per_segment[best].s) > 0.05) runner_up = std::min(runner_up, smp.d);
  }
  const Sample& b = per_segment[best];
  return {b.s, b.d, b.tx, b.ty, b.x, b.y, runner_up, b.end};
}

TEST(Polyline, ProjectionMatchesDenseSamplingOracle) {
  std::mt19937 rng(20261213);
  std::uniform_real_distribution<double> coord(-20.0, 20.0);
  std::uniform_int_distribution<int> n_points(2, 6);
  int compared_s = 0;
  int compared_sign = 0;
  int cases = 0;
  for (int poly = 0; poly < 40; ++poly) {
    std::vector<Point2> pts;
    const int n = n_points(rng);
    for (int i = 0; i < n; ++i) pts.push_back({coord(rng), coord(rng)});
    const Polyline line = make(pts);
    for (int q = 0; q < 8; ++q) {
      const Point2 p{coord(rng) * 1.3, coord(rng) * 1.3};
      const Projection proj = line.project(p);
      const OracleResult o = oracle(pts, p);
      std::ostringstream where;
      where << "polyline " << poly << " point (" << p.x_m << ", " << p.y_m << ")";
      SCOPED_TRACE(where.str());
      ++cases;
      EXPECT_NEAR(proj.distance_m, o.distance_m, 1e-3);
      // The foot point is consistent with the reported distance.
      const Point2 foot = line.point_at(proj.s_m);
      EXPECT_NEAR(std::hypot(p.x_m - foot.x_m, p.y_m - foot.y_m), proj.distance_m, 1e-9);
      // s is unique only when no far-away part of the line is (nearly) as close.
      if (o.runner_up_distance_m - o.distance_m > 1e-2) {
        ++compared_s;
        EXPECT_NEAR(std::clamp(proj.s_m, 0.0, line.length_m()), o.s_m, 2e-3);
        const bool interior = o.s_m > 1e-3 && o.s_m < line.length_m() - 1e-3;
        if (interior) {
          EXPECT_NEAR(std::abs(proj.l_m), o.distance_m, 1e-3);
          // The oracle's side, where it is unambiguous (not collinear with the tangent).
          const double side = o.tangent_x * (p.y_m - o.foot_y) - o.tangent_y * (p.x_m - o.foot_x);
          if (!o.at_vertex && std::abs(side) > 0.2 * o.distance_m && o.distance_m > 1e-2) {
            ++compared_sign;
            EXPECT_EQ(side > 0.0, proj.l_m > 0.0)
                << "s " << proj.s_m << " oracle s " << o.s_m << " l " << proj.l_m << " d "
                << o.distance_m << " side " << side;
          }
        }
      }
    }
  }
  // Guard the guard: most cases must be fully compared.
  EXPECT_GT(compared_s, cases * 9 / 10);
  EXPECT_GT(compared_sign, cases / 2);
}

TEST(Polyline, ProjectOfPointAtRecoversArcLength) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coord(-50.0, 50.0);
  for (int poly = 0; poly < 20; ++poly) {
    std::vector<Point2> pts;
    for (int i = 0; i < 5; ++i) pts.push_back({coord(rng), coord(rng)});
    const Polyline line = make(pts);
    std::uniform_real_distribution<double> s_dist(0.0, line.length_m());
    for (int k = 0; k < 50; ++k) {
      const double s = s_dist(rng);
      const Projection proj = line.project(line.point_at(s));
      EXPECT_NEAR(proj.distance_m, 0.0, 1e-9);
      EXPECT_NEAR(proj.l_m, 0.0, 1e-9);
      // A self-intersecting polyline may pass through the same point twice.
      const Point2 back = line.point_at(proj.s_m);
      const Point2 want = line.point_at(s);
      EXPECT_NEAR(back.x_m, want.x_m, 1e-9);
      EXPECT_NEAR(back.y_m, want.y_m, 1e-9);
    }
  }
  // Without self-intersections s itself is recovered.
  const Polyline zigzag = make({{0, 0}, {5, 3}, {10, 0}, {15, 3}, {20, -1}});
  std::uniform_real_distribution<double> s_dist(0.0, zigzag.length_m());
  for (int k = 0; k < 200; ++k) {
    const double s = s_dist(rng);
    EXPECT_NEAR(zigzag.project(zigzag.point_at(s)).s_m, s, 1e-9);
  }
}

}  // namespace
}  // namespace cooperrisk::map
