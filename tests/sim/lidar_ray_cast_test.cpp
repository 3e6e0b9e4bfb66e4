// The intersection kernels against an independent oracle: march along the ray in
// small steps and test whether each sample lies strictly inside the solid.
#include "cooperrisk/sim/lidar_ray_cast.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <random>

#include "lidar_test_scenes.hpp"

namespace cooperrisk::sim {
namespace {

using test::uniform;

constexpr double kStep = 0.01;  // oracle sampling step [m]

Vec3 at(const Ray& r, double t) {
  return {r.origin.x + t * r.direction.x, r.origin.y + t * r.direction.y,
          r.origin.z + t * r.direction.z};
}

Vec3 random_unit(std::mt19937_64& rng) {
  const double z = uniform(rng, -1.0, 1.0);
  const double a = uniform(rng, -std::numbers::pi, std::numbers::pi);
  const double r = std::sqrt(1.0 - z * z);
  return {r * std::cos(a), r * std::sin(a), z};
}

Vec3 unit_towards(const Vec3& from, const Vec3& to) {
  const Vec3 d{to.x - from.x, to.y - from.y, to.z - from.z};
  const double n = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
  return {d.x / n, d.y / n, d.z / n};
}

// Box coordinates of a world point.
Vec3 box_local(const ParticipantBox& b, const Vec3& p) {
  const double c = std::cos(b.yaw_rad);
  const double s = std::sin(b.yaw_rad);
  const double dx = p.x - b.x_m;
  const double dy = p.y - b.y_m;
  return {c * dx + s * dy, -s * dx + c * dy, p.z - b.z_m};
}

bool strictly_inside(const ParticipantBox& b, const Vec3& p, double margin) {
  const Vec3 q = box_local(b, p);
  return std::abs(q.x) < 0.5 * b.length_m - margin && std::abs(q.y) < 0.5 * b.width_m - margin &&
         std::abs(q.z) < 0.5 * b.height_m - margin;
}

// Winding number: a different algorithm from the kernel's crossing test.
bool inside_polygon(const std::vector<map::Point2>& v, double x, double y) {
  double winding = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const map::Point2& a = v[i];
    const map::Point2& b = v[(i + 1) % v.size()];
    winding += std::atan2((a.x_m - x) * (b.y_m - y) - (a.y_m - y) * (b.x_m - x),
                          (a.x_m - x) * (b.x_m - x) + (a.y_m - y) * (b.y_m - y));
  }
  return std::abs(winding) > std::numbers::pi;
}

bool strictly_inside(const map::Occluder& o, const Vec3& p, double margin) {
  if (!(p.z > margin && p.z < o.height_m - margin)) return false;
  double r2 = 0.0;  // cheap reject before the winding number: the vertices' circle
  for (const map::Point2& v : o.polygon) r2 = std::max(r2, v.x_m * v.x_m + v.y_m * v.y_m);
  if (p.x * p.x + p.y * p.y > r2) return false;
  return inside_polygon(o.polygon, p.x, p.y);
}

// First sample strictly inside along the ray, or a negative value.
template <class Solid>
double first_inside_sample(const Ray& ray, const Solid& solid, double max_t) {
  for (double t = kStep; t <= max_t; t += kStep) {
    if (strictly_inside(solid, at(ray, t), 1e-9)) return t;
  }
  return -1.0;
}

TEST(LidarRayCastTest, BoxFaceHitByHand) {
  const ParticipantBox box{1, 10.0, 0.0, 1.0, 4.0, 2.0, 2.0, 0.0};
  const auto hit = intersect_box({{0.0, 0.0, 1.0}, {1.0, 0.0, 0.0}}, box, 100.0);
  ASSERT_TRUE(hit.has_value());
  EXPECT_DOUBLE_EQ(hit->distance_m, 8.0);
  EXPECT_DOUBLE_EQ(hit->cos_incidence, 1.0);
  EXPECT_FALSE(intersect_box({{0.0, 0.0, 1.0}, {1.0, 0.0, 0.0}}, box, 7.9).has_value());
  EXPECT_FALSE(intersect_box({{0.0, 0.0, 1.0}, {-1.0, 0.0, 0.0}}, box, 100.0).has_value());
  // From inside: invisible.
  EXPECT_FALSE(intersect_box({{10.0, 0.0, 1.0}, {1.0, 0.0, 0.0}}, box, 100.0).has_value());
  // Yawed 90 deg: the 2 m width now faces the ray, so the face is at 10 - 1 = 9.
  ParticipantBox turned = box;
  turned.yaw_rad = std::numbers::pi / 2.0;
  EXPECT_NEAR(intersect_box({{0.0, 0.0, 1.0}, {1.0, 0.0, 0.0}}, turned, 100.0)->distance_m, 9.0,
              1e-12);
  // From straight above onto the roof (z = 2).
  const auto roof = intersect_box({{10.0, 0.5, 7.0}, {0.0, 0.0, -1.0}}, box, 100.0);
  ASSERT_TRUE(roof.has_value());
  EXPECT_DOUBLE_EQ(roof->distance_m, 5.0);
}

TEST(LidarRayCastTest, OccluderWallAndRoofByHand) {
  const map::Occluder garage{4, {{5.0, -5.0}, {15.0, -5.0}, {15.0, 5.0}, {5.0, 5.0}}, 3.0};
  const auto wall = intersect_occluder({{0.0, 0.0, 1.0}, {1.0, 0.0, 0.0}}, garage, 100.0);
  ASSERT_TRUE(wall.has_value());
  EXPECT_DOUBLE_EQ(wall->distance_m, 5.0);
  EXPECT_DOUBLE_EQ(wall->cos_incidence, 1.0);
  // 45 deg onto the wall x = 5 (in the xy plane): range 5 sqrt 2, cos 1/sqrt 2.
  const double h = std::sqrt(0.5);
  const auto oblique = intersect_occluder({{0.0, -5.0, 1.0}, {h, h, 0.0}}, garage, 100.0);
  ASSERT_TRUE(oblique.has_value());
  EXPECT_NEAR(oblique->distance_m, 5.0 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(oblique->cos_incidence, h, 1e-12);
  // Over the wall onto the roof: from (0, 0, 5) at -10 deg.
  const double e = 10.0 * std::numbers::pi / 180.0;
  const auto roof =
      intersect_occluder({{0.0, 0.0, 5.0}, {std::cos(e), 0.0, -std::sin(e)}}, garage, 100.0);
  ASSERT_TRUE(roof.has_value());
  EXPECT_NEAR(roof->distance_m, 2.0 / std::sin(e), 1e-12);
  EXPECT_NEAR(roof->cos_incidence, std::sin(e), 1e-12);
  // Above the roof height, level: misses. Inside: invisible.
  EXPECT_FALSE(intersect_occluder({{0.0, 0.0, 3.5}, {1.0, 0.0, 0.0}}, garage, 100.0));
  EXPECT_FALSE(intersect_occluder({{10.0, 0.0, 1.0}, {1.0, 0.0, 0.0}}, garage, 100.0));
}

TEST(LidarRayCastTest, GroundByHand) {
  const double e = 10.0 * std::numbers::pi / 180.0;
  const auto g = intersect_ground({{0.0, 0.0, 1.9}, {std::cos(e), 0.0, -std::sin(e)}}, 100.0);
  ASSERT_TRUE(g.has_value());
  EXPECT_NEAR(g->distance_m * std::cos(e), 1.9 / std::tan(e), 1e-12);
  EXPECT_FALSE(intersect_ground({{0.0, 0.0, 1.9}, {std::cos(e), 0.0, std::sin(e)}}, 100.0));
  EXPECT_FALSE(intersect_ground({{0.0, 0.0, 1.9}, {std::cos(e), 0.0, -std::sin(e)}}, 10.0));
}

// For random boxes and rays (half of them aimed at a point inside the box): a hit lies
// on the surface with no interior sample before it; a miss has no interior sample.
TEST(LidarRayCastTest, BoxAgreesWithMarchingOracle) {
  std::mt19937_64 rng(11);
  int hits = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const ParticipantBox box{0,
                             uniform(rng, -5.0, 5.0),
                             uniform(rng, -5.0, 5.0),
                             uniform(rng, -2.0, 3.0),
                             uniform(rng, 0.3, 8.0),
                             uniform(rng, 0.3, 3.0),
                             uniform(rng, 0.3, 4.0),
                             uniform(rng, -3.2, 3.2)};
    Ray ray{{uniform(rng, -15.0, 15.0), uniform(rng, -15.0, 15.0), uniform(rng, -3.0, 6.0)}, {}};
    if (strictly_inside(box, ray.origin, 0.0)) continue;
    ray.direction =
        trial % 2 == 0 ? random_unit(rng) : unit_towards(ray.origin, {box.x_m, box.y_m, box.z_m});
    const auto hit = intersect_box(ray, box, 40.0);
    const double inside_t = first_inside_sample(ray, box, 40.0);
    if (!hit) {
      EXPECT_LT(inside_t, 0.0) << "missed a box at t = " << inside_t << ", trial " << trial;
      continue;
    }
    ++hits;
    const Vec3 q = box_local(box, at(ray, hit->distance_m));
    const std::array<double, 3> rel{std::abs(q.x) / (0.5 * box.length_m),
                                    std::abs(q.y) / (0.5 * box.width_m),
                                    std::abs(q.z) / (0.5 * box.height_m)};
    EXPECT_NEAR(std::max({rel[0], rel[1], rel[2]}), 1.0, 1e-9) << "not on the surface";
    if (inside_t > 0.0) {
      EXPECT_GE(inside_t, hit->distance_m - 1e-9);
    }
    EXPECT_GE(hit->cos_incidence, 0.0);
    EXPECT_LE(hit->cos_incidence, 1.0 + 1e-12);
  }
  EXPECT_GT(hits, 200);
}

TEST(LidarRayCastTest, OccluderAgreesWithMarchingOracle) {
  std::mt19937_64 rng(12);
  int walls = 0;
  int roofs = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const map::Occluder occ = test::random_occluder(rng, 1, 0.0, 0.0);
    Ray ray{{uniform(rng, -25.0, 25.0), uniform(rng, -25.0, 25.0), uniform(rng, 0.1, 30.0)}, {}};
    if (ray.origin.z < occ.height_m && inside_polygon(occ.polygon, ray.origin.x, ray.origin.y)) {
      continue;
    }
    const map::Point2& v = occ.polygon[0];
    ray.direction =
        trial % 2 == 0
            ? random_unit(rng)
            : unit_towards(ray.origin, {0.5 * v.x_m, 0.5 * v.y_m, uniform(rng, 0.0, occ.height_m)});
    const auto hit = intersect_occluder(ray, occ, 60.0);
    const double inside_t = first_inside_sample(ray, occ, 60.0);
    if (!hit) {
      EXPECT_LT(inside_t, 0.0) << "missed an occluder at t = " << inside_t << ", trial " << trial;
      continue;
    }
    const Vec3 p = at(ray, hit->distance_m);
    EXPECT_GE(p.z, -1e-9);
    EXPECT_LE(p.z, occ.height_m + 1e-9);
    if (std::abs(p.z - occ.height_m) < 1e-9) {
      ++roofs;
      EXPECT_TRUE(inside_polygon(occ.polygon, p.x, p.y));
    } else {
      ++walls;
    }
    if (inside_t > 0.0) {
      EXPECT_GE(inside_t, hit->distance_m - 1e-9);
    }
    // Just past the hit the ray is inside (it entered), unless it only grazed.
    const Vec3 after = at(ray, hit->distance_m + 1e-4);
    if (!strictly_inside(occ, after, 0.0)) {
      EXPECT_LT(hit->cos_incidence, 0.05) << "trial " << trial;
    }
  }
  EXPECT_GT(walls, 100);
  EXPECT_GT(roofs, 20);
}

}  // namespace
}  // namespace cooperrisk::sim
