#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include "cooperrisk/sim/lidar.hpp"
#include "lidar_test_scenes.hpp"

namespace cooperrisk::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
// Points are floats: about 1e-7 relative, so 1e-4 m up to ~100 m.
constexpr double kFloatTol = 1e-4;

LidarConfig exact_config() {
  LidarConfig c;
  c.range_noise_stddev_m = 0.0;
  c.dropout_probability = 0.0;
  return c;
}

double range_of(const LidarPoint& p) {
  return std::sqrt(p.x_m * p.x_m + p.y_m * p.y_m + p.z_m * p.z_m);
}

const LidarPoint* find_point(const LidarScan& scan, std::uint32_t ring, std::uint32_t column) {
  for (const LidarPoint& p : scan.points) {
    if (p.ring == ring && p.column == column) return &p;
  }
  return nullptr;
}

TEST(LidarScanTest, BoxStraightAheadFirstPointAtCentreMinusHalfLength) {
  LidarConfig cfg = exact_config();
  cfg.channels = 5;  // -2, -1, 0, 1, 2 deg: ring 2 is horizontal
  cfg.upper_elevation_deg = 2.0;
  cfg.lower_elevation_deg = -2.0;
  const LidarSimulator lidar(cfg);
  LidarScene scene;
  scene.has_ground = false;
  scene.participants.push_back({7, 10.0, 0.0, 1.0, 4.0, 2.0, 2.0, 0.0});
  Rigid3 pose;
  pose.translation = {0.0, 0.0, 1.0};
  std::mt19937_64 rng(1);
  const LidarScan scan = lidar.scan(scene, pose, rng);

  const LidarPoint* ahead = find_point(scan, 2, 0);
  ASSERT_NE(ahead, nullptr);
  EXPECT_EQ(ahead->kind, HitKind::kParticipant);
  EXPECT_EQ(ahead->target_id, 7);
  EXPECT_FLOAT_EQ(ahead->x_m, 8.0F);  // 10 - 4 / 2
  EXPECT_FLOAT_EQ(ahead->y_m, 0.0F);
  EXPECT_FLOAT_EQ(ahead->z_m, 0.0F);
  EXPECT_FLOAT_EQ(ahead->intensity, static_cast<float>(cfg.participant_reflectivity));
  // The -2 deg ray meets the same face x = 8 at range 8 / cos(2 deg), z = -8 tan(2 deg).
  const LidarPoint* low = find_point(scan, 0, 0);
  ASSERT_NE(low, nullptr);
  EXPECT_NEAR(range_of(*low), 8.0 / std::cos(2.0 * kDeg), kFloatTol);
  EXPECT_NEAR(low->z_m, -8.0 * std::tan(2.0 * kDeg), kFloatTol);
  // The box spans +-atan(1 / 8) = +-7.1 deg of azimuth: 2 x 20 + 1 columns of 0.35 deg,
  // each hit by all 5 rings (the top of the box at +1 m is above the +2 deg ray).
  EXPECT_EQ(scan.participant_points[0], 41U * 5U);
  EXPECT_EQ(scan.points.size(), 41U * 5U);
}

TEST(LidarScanTest, GroundHitAtHeightOverTanElevation) {
  LidarConfig cfg = exact_config();
  cfg.channels = 1;
  cfg.upper_elevation_deg = -10.0;
  cfg.lower_elevation_deg = -10.0;
  const LidarSimulator lidar(cfg);
  // The default CAV mount: 1.9 m above the carrier's ground point.
  const Rigid3 pose = sensor_in_world(Pose3{}, cfg.mount);
  std::mt19937_64 rng(1);
  const LidarScan scan = lidar.scan(LidarScene{}, pose, rng);
  ASSERT_EQ(scan.points.size(), cfg.azimuth_columns);
  EXPECT_EQ(scan.ground_points, cfg.azimuth_columns);
  const LidarPoint& p = scan.points[0];
  EXPECT_EQ(p.column, 0);
  EXPECT_EQ(p.kind, HitKind::kGround);
  EXPECT_EQ(p.target_id, -1);
  EXPECT_NEAR(p.x_m, 1.9 / std::tan(10.0 * kDeg), kFloatTol);  // 10.7753 m
  EXPECT_NEAR(p.z_m, -1.9, kFloatTol);
  EXPECT_NEAR(range_of(p), 1.9 / std::sin(10.0 * kDeg), kFloatTol);
  EXPECT_NEAR(p.intensity, cfg.ground_reflectivity * std::sin(10.0 * kDeg), 1e-6);
}

TEST(LidarScanTest, BoxBehindBuildingGetsNoPoints) {
  const LidarSimulator lidar(exact_config());
  LidarScene scene;
  scene.participants.push_back({3, 30.0, 0.0, 0.75, 4.5, 1.8, 1.5, 0.3});
  const Rigid3 pose = sensor_in_world(Pose3{}, LidarMount{});
  std::mt19937_64 rng(1);
  const LidarScan open = lidar.scan(scene, pose, rng);
  EXPECT_GT(open.participant_points[0], 20U);  // visible without the building

  scene.occluders.push_back({42, {{10.0, -10.0}, {20.0, -10.0}, {20.0, 10.0}, {10.0, 10.0}}, 10.0});
  const LidarScan hidden = lidar.scan(scene, pose, rng);
  EXPECT_EQ(hidden.participant_points[0], 0U);
  EXPECT_GT(hidden.occluder_points[0], 100U);
  for (const LidarPoint& p : hidden.points) {
    if (p.kind == HitKind::kOccluder) {
      EXPECT_EQ(p.target_id, 42);
      EXPECT_GE(p.x_m, 10.0F - 1e-4F);  // on the wall facing the sensor: x = 10
    }
  }
}

TEST(LidarScanTest, RoofHitFromRoadsideUnit) {
  LidarConfig cfg = roadside_lidar_config();
  ASSERT_GE(cfg.mount.z_m, 4.0);
  cfg.range_noise_stddev_m = 0.0;
  cfg.dropout_probability = 0.0;
  cfg.channels = 1;  // -4 deg in the sensor frame, -4 - 6 = -10 deg towards +x in the world
  cfg.upper_elevation_deg = -4.0;
  cfg.lower_elevation_deg = -4.0;
  const LidarSimulator lidar(cfg);
  LidarScene scene;
  // A 3 m garage 5-15 m in front of the 5 m pole. At x = 5 the ray is at 5 - 5 tan(10)
  // = 4.12 m, above the wall; it meets the roof z = 3 at x = 2 / tan(10) = 11.34 m.
  scene.occluders.push_back({9, {{5.0, -5.0}, {15.0, -5.0}, {15.0, 5.0}, {5.0, 5.0}}, 3.0});
  std::mt19937_64 rng(1);
  const LidarScan scan = lidar.scan(scene, sensor_in_world(Pose3{}, cfg.mount), rng);
  const LidarPoint* p = find_point(scan, 0, 0);
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->kind, HitKind::kOccluder);
  EXPECT_EQ(p->target_id, 9);
  const double range = 2.0 / std::sin(10.0 * kDeg);  // 11.5175 m
  EXPECT_NEAR(range_of(*p), range, kFloatTol);
  EXPECT_NEAR(p->x_m, range * std::cos(4.0 * kDeg), kFloatTol);
  EXPECT_NEAR(p->z_m, -range * std::sin(4.0 * kDeg), kFloatTol);
  EXPECT_NEAR(p->intensity, cfg.occluder_reflectivity * std::sin(10.0 * kDeg), 1e-6);
}

TEST(LidarScanTest, PointsAreInTheSensorFrame) {
  LidarConfig cfg = exact_config();
  cfg.channels = 1;
  cfg.upper_elevation_deg = 0.0;
  cfg.lower_elevation_deg = 0.0;
  const LidarSimulator lidar(cfg);
  LidarScene scene;
  scene.participants.push_back({5, 3.0, 12.0, 1.0, 2.0, 1.0, 3.0, 0.0});  // north of the car
  // Carrier at (3, 2) heading north; sensor 1 m ahead of the carrier origin, 1.9 m up.
  LidarMount mount;
  mount.x_m = 1.0;
  const Rigid3 pose =
      sensor_in_world(Pose3{3.0, 2.0, 0.0, 0.0, 0.0, std::numbers::pi / 2.0}, mount);
  std::mt19937_64 rng(1);
  const LidarScan scan = lidar.scan(scene, pose, rng);
  const LidarPoint* p = find_point(scan, 0, 0);
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->target_id, 5);
  // The box's side faces the sensor at y = 12 - 0.5 = 11.5, i.e. 11.5 - 3 = 8.5 m ahead.
  EXPECT_NEAR(p->x_m, 8.5, kFloatTol);
  EXPECT_NEAR(p->y_m, 0.0, kFloatTol);
}

TEST(LidarScanTest, IgnoredParticipantIsInvisible) {
  const LidarSimulator lidar(exact_config());
  const LidarScene scene = test::make_intersection_scene(20, 7);
  const Rigid3 pose = sensor_in_world(test::kEgoPose, LidarMount{});
  std::mt19937_64 rng(1);
  const LidarScan with_self = lidar.scan(scene, pose, rng);
  const LidarScan without_self = lidar.scan(scene, pose, rng, test::kEgoId);
  // Its roof is 0.4 m below the sensor: the steepest rays hit it within the 1 m min
  // range (no point), shallower ones hit it at 1-2.5 m; ignored, all reach the ground.
  EXPECT_GT(with_self.participant_points[0], 100U);
  EXPECT_EQ(without_self.participant_points[0], 0U);
  EXPECT_GT(without_self.ground_points, with_self.ground_points + 1000U);
}

TEST(LidarScanTest, RangeLimits) {
  const LidarSimulator lidar(exact_config());
  LidarScene scene;
  scene.has_ground = false;
  scene.participants.push_back({1, 130.0, 0.0, 1.9, 4.0, 10.0, 4.0, 0.0});  // beyond 120 m
  scene.participants.push_back({2, 0.0, 20.0, 1.9, 4.0, 2.0, 4.0, 0.0});    // visible, left
  scene.participants.push_back({3, 0.0, 40.0, 1.9, 4.0, 2.0, 4.0, 0.0});    // behind box 4
  scene.participants.push_back({4, 0.0, 0.5, 1.9, 0.6, 0.2, 0.8, 0.0});     // all within 1 m
  Rigid3 pose;
  pose.translation = {0.0, -0.2, 1.9};
  std::mt19937_64 rng(1);
  const LidarScan scan = lidar.scan(scene, pose, rng);
  EXPECT_EQ(scan.participant_points[0], 0U);
  EXPECT_EQ(scan.participant_points[3], 0U);  // within min range: no return...
  EXPECT_EQ(scan.participant_points[1], 0U);  // ...but it still blocks what is behind it
  EXPECT_EQ(scan.participant_points[2], 0U);
  for (const LidarPoint& p : scan.points) EXPECT_LE(range_of(p), 120.0 + kFloatTol);
  scene.participants.pop_back();
  const LidarScan unblocked = lidar.scan(scene, pose, rng);
  EXPECT_GT(unblocked.participant_points[1], 0U);
}

TEST(LidarScanTest, CountsMatchThePoints) {
  const LidarSimulator lidar{LidarConfig{}};
  const LidarScene scene = test::make_intersection_scene(100, 3);
  std::mt19937_64 rng(5);
  const LidarScan scan =
      lidar.scan(scene, sensor_in_world(test::kEgoPose, LidarMount{}), rng, test::kEgoId);
  std::vector<std::uint32_t> per_participant(scene.participants.size(), 0U);
  std::uint32_t ground = 0;
  std::uint32_t occluder = 0;
  for (const LidarPoint& p : scan.points) {
    if (p.kind == HitKind::kParticipant) ++per_participant[static_cast<std::size_t>(p.target_id)];
    if (p.kind == HitKind::kGround) ++ground;
    if (p.kind == HitKind::kOccluder) ++occluder;
  }
  EXPECT_EQ(per_participant, scan.participant_points);
  EXPECT_EQ(ground, scan.ground_points);
  std::uint32_t occluder_sum = 0;
  for (const auto n : scan.occluder_points) occluder_sum += n;
  EXPECT_EQ(occluder, occluder_sum);
  EXPECT_GT(occluder, 0U);
  std::uint32_t visible = 0;
  for (const auto n : scan.participant_points) visible += n > 0 ? 1U : 0U;
  EXPECT_GT(visible, 10U);
}

TEST(LidarScanTest, FastScanEqualsBruteForceOnRandomScenes) {
  LidarConfig cfg;
  cfg.channels = 32;
  cfg.upper_elevation_deg = 30.0;  // wide, so rays reach roofs and floating boxes
  cfg.lower_elevation_deg = -40.0;
  cfg.azimuth_columns = 360;
  cfg.min_range_m = 0.5;
  cfg.max_range_m = 80.0;
  cfg.dropout_probability = 0.05;
  const LidarSimulator lidar(cfg);
  std::mt19937_64 scene_rng(2024);
  LidarScan fast;
  LidarScan brute;
  for (int trial = 0; trial < 25; ++trial) {
    const test::RandomCase c = test::make_random_case(scene_rng);
    std::mt19937_64 rng_fast(trial);
    std::mt19937_64 rng_brute(trial);
    lidar.scan(c.scene, c.world_from_sensor, rng_fast, fast, 1003);
    lidar.scan_brute_force(c.scene, c.world_from_sensor, rng_brute, brute, 1003);
    ASSERT_EQ(test::scan_difference(fast, brute), "") << "trial " << trial;
    EXPECT_EQ(rng_fast(), rng_brute());  // the same number of draws
    EXPECT_GT(fast.points.size(), 1000U);
  }
}

TEST(LidarScanTest, FastScanEqualsBruteForceOnIntersection) {
  const LidarSimulator lidar{LidarConfig{}};
  const LidarScene scene = test::make_intersection_scene(100, 11);
  for (const Rigid3& pose :
       {sensor_in_world(test::kEgoPose, LidarMount{}),
        sensor_in_world(Pose3{-12.0, -12.0, 0.0, 0.0, 0.0, 0.8}, roadside_lidar_config().mount)}) {
    std::mt19937_64 rng_fast(9);
    std::mt19937_64 rng_brute(9);
    LidarScan fast;
    LidarScan brute;
    lidar.scan(scene, pose, rng_fast, fast, test::kEgoId);
    lidar.scan_brute_force(scene, pose, rng_brute, brute, test::kEgoId);
    EXPECT_EQ(test::scan_difference(fast, brute), "");
  }
}

TEST(LidarScanTest, SameSeedGivesBitIdenticalScan) {
  const LidarSimulator lidar{LidarConfig{}};
  const LidarScene scene = test::make_intersection_scene(100, 4);
  const Rigid3 pose = sensor_in_world(test::kEgoPose, LidarMount{});
  std::mt19937_64 a(LidarConfig{}.seed);
  std::mt19937_64 b(LidarConfig{}.seed);
  const LidarScan first = lidar.scan(scene, pose, a, test::kEgoId);
  const LidarScan second = lidar.scan(scene, pose, b, test::kEgoId);
  EXPECT_EQ(test::scan_difference(first, second), "");
  std::mt19937_64 other(LidarConfig{}.seed + 1);
  const LidarScan third = lidar.scan(scene, pose, other, test::kEgoId);
  EXPECT_NE(test::scan_difference(first, third), "");
}

// Level sensor over bare ground: every point's true range is h / sin(-elevation).
TEST(LidarScanTest, RangeNoiseHasTheConfiguredSpread) {
  LidarConfig cfg;
  cfg.dropout_probability = 0.0;
  const LidarSimulator lidar(cfg);
  std::mt19937_64 rng(77);
  const LidarScan scan = lidar.scan(LidarScene{}, sensor_in_world(Pose3{}, cfg.mount), rng);
  double sum = 0.0;
  double sum_sq = 0.0;
  std::size_t n = 0;
  for (const LidarPoint& p : scan.points) {
    const double truth = cfg.mount.z_m / std::sin(-lidar.elevation_rad(p.ring));
    if (truth > 110.0) continue;  // noisy ranges near 120 m are cut, which would bias
    const double e = range_of(p) - truth;
    sum += e;
    sum_sq += e * e;
    ++n;
  }
  ASSERT_GT(n, 40000U);
  const double mean = sum / static_cast<double>(n);
  const double sd = std::sqrt(sum_sq / static_cast<double>(n) - mean * mean);
  const double sigma = cfg.range_noise_stddev_m;
  EXPECT_LT(std::abs(mean), 5.0 * sigma / std::sqrt(static_cast<double>(n)));
  EXPECT_NEAR(sd, sigma, 0.03 * sigma);
}

TEST(LidarScanTest, DropoutRemovesTheConfiguredFraction) {
  LidarConfig cfg = exact_config();
  cfg.dropout_probability = 0.05;
  const LidarSimulator lidar(cfg);
  std::mt19937_64 rng(78);
  const LidarScan scan = lidar.scan(LidarScene{}, sensor_in_world(Pose3{}, cfg.mount), rng);
  const auto returns = static_cast<double>(scan.points.size() + scan.dropped_returns);
  ASSERT_GT(returns, 40000.0);
  const double p = cfg.dropout_probability;
  EXPECT_NEAR(scan.dropped_returns / returns, p, 5.0 * std::sqrt(p * (1.0 - p) / returns));
}

TEST(LidarScanTest, BadConfigThrowsAtConstruction) {
  LidarConfig cfg;
  cfg.channels = 0;
  EXPECT_THROW(LidarSimulator{cfg}, std::invalid_argument);
}

}  // namespace
}  // namespace cooperrisk::sim
