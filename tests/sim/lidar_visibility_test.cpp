// participant_visibility(): the occlusion flag of the detector error model, checked on
// hand-built scenes (open road, behind a building, half behind a corner, behind another
// car, out of view, the carrier) and against the brute force on random scenes.
#include "cooperrisk/sim/lidar_visibility.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "cooperrisk/sim/lidar.hpp"
#include "lidar_test_scenes.hpp"

namespace cooperrisk::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A car (4.5 x 1.8 x 1.5 m) standing on the ground.
ParticipantBox car(ParticipantId id, double x, double y, double yaw = 0.0) {
  return {id, x, y, 0.75, 4.5, 1.8, 1.5, yaw};
}

// A rectangular building [x0, x1] x [y0, y1], `height` tall.
map::Occluder building(map::OccluderId id, double x0, double y0, double x1, double y1,
                       double height = 10.0) {
  return {id, {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, height};
}

// A roof sensor at the origin looking along +x (1.9 m above the ground).
Rigid3 roof_sensor() { return sensor_in_world({}, LidarConfig{}.mount); }

std::uint32_t points_on(const LidarScene& scene, const Rigid3& pose, std::size_t i,
                        const LidarConfig& cfg = {}) {
  std::mt19937_64 rng(7);
  return LidarSimulator(cfg).scan(scene, pose, rng).participant_points[i];
}

TEST(LidarVisibilityTest, SamplesAreTheCentreAndAnInsetFootprintAtTwoHeights) {
  const ParticipantBox b{1, 10.0, 5.0, 1.0, 4.0, 2.0, 2.0, kPi / 2.0};
  const auto s = visibility_samples(b);
  EXPECT_EQ(s[0], (Vec3{10.0, 5.0, 1.0}));
  // Yaw 90 deg: the box's +x (length) is the world +y. Half extents x 0.8: 1.6 and 0.8.
  EXPECT_NEAR(s[1].x, 10.0 - 0.8, 1e-12);
  EXPECT_NEAR(s[1].y, 5.0 + 1.6, 1e-12);
  EXPECT_NEAR(s[1].z, 0.5, 1e-12);  // a quarter of the height above the bottom
  EXPECT_NEAR(s[5].z, 1.5, 1e-12);  // a quarter below the top
  for (std::size_t k = 1; k < kVisibilitySamples; ++k) {
    EXPECT_NEAR(std::hypot(s[k].x - 10.0, s[k].y - 5.0), std::hypot(1.6, 0.8), 1e-12) << k;
  }
}

TEST(LidarVisibilityTest, ACarInTheOpenIsNotOccluded) {
  LidarScene scene;
  scene.participants = {car(1, 20.0, 0.0), car(2, -15.0, 8.0, 1.0)};
  scene.occluders = {building(10, 10.0, 20.0, 30.0, 40.0)};  // off to the side
  const auto v = participant_visibility(scene, roof_sensor(), LidarConfig{});
  ASSERT_EQ(v.size(), 2U);
  for (const ParticipantVisibility& p : v) {
    EXPECT_EQ(p.samples_in_view, kVisibilitySamples);
    EXPECT_EQ(p.samples_blocked, 0U);
    EXPECT_FALSE(p.occluded());
  }
}

TEST(LidarVisibilityTest, ACarBehindABuildingIsOccludedAndGetsNoPoints) {
  LidarScene scene;
  scene.occluders = {building(10, 10.0, -10.0, 20.0, 10.0)};
  scene.participants = {car(1, 30.0, 0.0)};
  const Rigid3 pose = roof_sensor();
  const auto v = participant_visibility(scene, pose, LidarConfig{});
  EXPECT_EQ(v[0].samples_in_view, kVisibilitySamples);
  EXPECT_EQ(v[0].samples_blocked, kVisibilitySamples);
  EXPECT_TRUE(v[0].occluded());
  EXPECT_TRUE(v[0].hidden());
  EXPECT_EQ(points_on(scene, pose, 0), 0U);
}

TEST(LidarVisibilityTest, ACarHalfBehindACornerIsOccludedButSeen) {
  // The building's edge y = -0.1 runs just right of the line of sight to the car's
  // centre: the car's right half (y < 0) is behind the wall, its left half in the open.
  LidarScene scene;
  scene.occluders = {building(10, 10.0, -20.0, 20.0, -0.1)};
  scene.participants = {car(1, 30.0, 0.0)};
  const Rigid3 pose = roof_sensor();
  const auto v = participant_visibility(scene, pose, LidarConfig{});
  EXPECT_EQ(v[0].samples_in_view, kVisibilitySamples);
  EXPECT_TRUE(v[0].occluded());
  EXPECT_FALSE(v[0].hidden());
  // The four samples with y < 0 are blocked; the centre (y = 0, on the wall's plane)
  // and the four with y > 0 are not.
  EXPECT_EQ(v[0].samples_blocked, 4U);
  EXPECT_GT(points_on(scene, pose, 0), 20U);
}

TEST(LidarVisibilityTest, ACarBehindAnotherCarIsOccludedAndTheFrontOneIsNot) {
  LidarScene scene;
  // A truck 12 m ahead, taller (3.5 m) than the sensor, hides the car 25 m ahead.
  scene.participants = {{1, 12.0, 0.0, 1.75, 10.0, 2.5, 3.5, 0.0}, car(2, 25.0, 0.0)};
  const Rigid3 pose = roof_sensor();
  const auto v = participant_visibility(scene, pose, LidarConfig{});
  EXPECT_FALSE(v[0].occluded());
  EXPECT_TRUE(v[1].hidden());
  // A car in front, shifted 1 m to the left, hides the left half of the car behind it
  // (the four samples with y > 0; the centre and the right half are in the open).
  scene.participants = {car(1, 10.0, 1.0), car(2, 20.0, 0.0)};
  const auto w = participant_visibility(scene, pose, LidarConfig{});
  EXPECT_FALSE(w[0].occluded());
  EXPECT_EQ(w[1].samples_blocked, 4U);
  EXPECT_FALSE(w[1].hidden());
  EXPECT_GT(points_on(scene, pose, 1), 0U);
}

TEST(LidarVisibilityTest, SamplesOutOfRangeOrOutsideTheRingsAreNotCast) {
  LidarScene scene;
  scene.participants = {car(1, 130.0, 0.0),                 // beyond 120 m
                        {2, 10.0, 0.0, 12.0, 1.0, 1.0, 0.0},  // 11.5-12.5 m up: above +2 deg
                        car(3, 60.0, 0.0)};
  const auto v = participant_visibility(scene, roof_sensor(), LidarConfig{});
  EXPECT_EQ(v[0], ParticipantVisibility{});
  EXPECT_EQ(v[1], ParticipantVisibility{});
  EXPECT_FALSE(v[0].occluded());
  EXPECT_EQ(v[2].samples_in_view, kVisibilitySamples);
  // A roadside unit (5 m mast, pitched 6 deg down, rings to -30.8 deg in front) cannot
  // see a car 3 m in front of the pole: -53 deg and steeper.
  LidarConfig rsu = roadside_lidar_config();
  scene.participants = {car(1, 3.0, 0.0), car(2, 25.0, 0.0)};
  const auto r = participant_visibility(scene, sensor_in_world({}, rsu.mount), rsu);
  EXPECT_EQ(r[0].samples_in_view, 0U);
  EXPECT_EQ(r[1].samples_in_view, kVisibilitySamples);
  // Out of view itself, the car under the pole still blocks rays, but it is too low to
  // hide the one behind it.
  EXPECT_FALSE(r[1].occluded());
}

TEST(LidarVisibilityTest, TheCarrierIsIgnoredAndABoxAroundTheSensorIsTransparent) {
  LidarScene scene;
  scene.participants = {{0, 0.0, 0.0, 0.75, 4.6, 1.9, 1.5, 0.0}, car(1, 15.0, 0.0)};
  // The sensor (1.9 m) is above the carrier's roof (1.5 m): only ignore_id hides it.
  const Rigid3 pose = roof_sensor();
  const auto v = participant_visibility(scene, pose, LidarConfig{}, ParticipantId{0});
  EXPECT_EQ(v[0], ParticipantVisibility{});
  EXPECT_FALSE(v[1].occluded());
  // A box that contains the sensor does not block (as in the scan).
  scene.participants[0].height_m = 4.0;
  scene.participants[0].z_m = 2.0;
  const auto w = participant_visibility(scene, pose, LidarConfig{});
  EXPECT_FALSE(w[1].occluded());
  EXPECT_EQ(w[1].samples_in_view, kVisibilitySamples);
}

TEST(LidarVisibilityTest, CulledEqualsBruteForceOnRandomScenes) {
  std::mt19937_64 rng(2024);
  std::size_t occluded = 0;
  std::size_t total = 0;
  for (int k = 0; k < 300; ++k) {
    const test::RandomCase c = test::make_random_case(rng);
    LidarConfig cfg;
    cfg.max_range_m = test::uniform(rng, 20.0, 120.0);
    const std::optional<ParticipantId> ignore =
        k % 3 == 0 ? std::optional<ParticipantId>{1003} : std::nullopt;
    std::vector<ParticipantVisibility> fast;
    std::vector<ParticipantVisibility> brute;
    participant_visibility(c.scene, c.world_from_sensor, cfg, fast, ignore);
    participant_visibility_brute_force(c.scene, c.world_from_sensor, cfg, brute, ignore);
    ASSERT_EQ(fast.size(), c.scene.participants.size());
    for (std::size_t i = 0; i < fast.size(); ++i) {
      ASSERT_EQ(fast[i], brute[i]) << "case " << k << " participant " << i << ": "
                                   << int{fast[i].samples_blocked} << " vs "
                                   << int{brute[i].samples_blocked};
      occluded += fast[i].occluded() ? 1U : 0U;
      total += 1;
    }
  }
  // Cluttered scenes: both outcomes occur often, so the comparison means something.
  EXPECT_GT(occluded, total / 5);
  EXPECT_LT(occluded, total * 4 / 5);
}

TEST(LidarVisibilityTest, IntersectionSceneFromTheEgoCar) {
  const LidarScene scene = test::make_intersection_scene(100, 1);
  const Rigid3 pose = sensor_in_world(test::kEgoPose, LidarConfig{}.mount);
  std::vector<ParticipantVisibility> fast;
  std::vector<ParticipantVisibility> brute;
  participant_visibility(scene, pose, LidarConfig{}, fast, test::kEgoId);
  participant_visibility_brute_force(scene, pose, LidarConfig{}, brute, test::kEgoId);
  EXPECT_EQ(fast, brute);
  // Unoccluded participants in view within 50 m get points.
  std::mt19937_64 rng(3);
  const LidarScan scan = LidarSimulator(LidarConfig{}).scan(scene, pose, rng, test::kEgoId);
  for (std::size_t i = 1; i < fast.size(); ++i) {
    const double range = std::hypot(scene.participants[i].x_m - pose.translation.x,
                                    scene.participants[i].y_m - pose.translation.y);
    if (range < 50.0 && fast[i].samples_in_view == kVisibilitySamples && !fast[i].occluded()) {
      EXPECT_GT(scan.participant_points[i], 0U) << i;
    }
  }
}

}  // namespace
}  // namespace cooperrisk::sim
