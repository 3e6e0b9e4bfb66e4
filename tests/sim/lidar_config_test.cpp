#include "cooperrisk/sim/lidar_config.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "cooperrisk/core/config.hpp"
#include "cooperrisk/sim/lidar.hpp"

namespace cooperrisk::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

bool same_config(const LidarConfig& a, const LidarConfig& b) {
  return config::to_yaml(a, {false}) == config::to_yaml(b, {false});
}

TEST(LidarConfigTest, DefaultsAreAnHdl64OnACarRoof) {
  const LidarSimulator lidar{LidarConfig{}};
  const LidarConfig& c = lidar.config();
  EXPECT_EQ(c.channels, 64U);
  EXPECT_EQ(c.azimuth_columns, 1024U);
  EXPECT_DOUBLE_EQ(c.mount.z_m, 1.9);
  EXPECT_NEAR(lidar.elevation_rad(0), -24.8 * kDeg, 1e-15);
  EXPECT_NEAR(lidar.elevation_rad(63), 2.0 * kDeg, 1e-15);
  for (std::uint32_t ring = 1; ring < 64; ++ring) {  // uniform, 26.8 / 63 = 0.4254 deg
    EXPECT_NEAR(lidar.elevation_rad(ring) - lidar.elevation_rad(ring - 1), 26.8 / 63.0 * kDeg,
                1e-12);
  }
  EXPECT_DOUBLE_EQ(lidar.azimuth_rad(256), std::numbers::pi / 2.0);
  EXPECT_DOUBLE_EQ(lidar.column_time_offset_s(512), 0.05);  // half a 10 Hz revolution
  const Vec3 left = lidar.ray_direction(0, 256);
  EXPECT_NEAR(left.x, 0.0, 1e-15);
  EXPECT_NEAR(left.y, std::cos(24.8 * kDeg), 1e-15);
  EXPECT_NEAR(left.z, -std::sin(24.8 * kDeg), 1e-15);
  EXPECT_EQ(check_lidar_config(c), std::nullopt);
}

TEST(LidarConfigTest, YamlRoundTripAndOverride) {
  const LidarConfig defaults;
  EXPECT_TRUE(
      same_config(config::load_string<LidarConfig>(config::to_yaml(defaults), "t.yaml"), defaults));
  const auto c = config::load_string<LidarConfig>(
      "channels: 32\nmount: {z_m: 2.1, pitch_deg: 1.5}\nseed: 99\n", "t.yaml");
  EXPECT_EQ(c.channels, 32U);
  EXPECT_DOUBLE_EQ(c.mount.z_m, 2.1);
  EXPECT_DOUBLE_EQ(c.mount.pitch_deg, 1.5);
  EXPECT_DOUBLE_EQ(c.mount.x_m, 0.0);
  EXPECT_EQ(c.seed, 99U);
  EXPECT_DOUBLE_EQ(c.max_range_m, 120.0);
}

TEST(LidarConfigTest, CheckNamesTheBadKey) {
  const auto problem_with = [](auto edit) {
    LidarConfig c;
    edit(c);
    return check_lidar_config(c).value_or("");
  };
  EXPECT_NE(problem_with([](LidarConfig& c) { c.channels = 0; }).find("channels"),
            std::string::npos);
  EXPECT_NE(problem_with([](LidarConfig& c) { c.azimuth_columns = 70000; }).find("azimuth_columns"),
            std::string::npos);
  EXPECT_NE(
      problem_with([](LidarConfig& c) { c.lower_elevation_deg = 5.0; }).find("lower_elevation_deg"),
      std::string::npos);
  EXPECT_NE(problem_with([](LidarConfig& c) {
              c.upper_elevation_deg = 90.0;
            }).find("upper_elevation_deg"),
            std::string::npos);
  EXPECT_NE(problem_with([](LidarConfig& c) { c.max_range_m = 0.5; }).find("max_range_m"),
            std::string::npos);
  EXPECT_NE(
      problem_with([](LidarConfig& c) { c.dropout_probability = 1.5; }).find("dropout_probability"),
      std::string::npos);
  EXPECT_NE(problem_with([](LidarConfig& c) {
              c.range_noise_stddev_m = -0.1;
            }).find("range_noise_stddev_m"),
            std::string::npos);
  EXPECT_NE(
      problem_with([](LidarConfig& c) { c.mount.yaw_deg = std::nan(""); }).find("mount.yaw_deg"),
      std::string::npos);
  EXPECT_NE(problem_with([](LidarConfig& c) { c.rate_hz = 0.0; }).find("rate_hz"),
            std::string::npos);
  EXPECT_NE(
      problem_with([](LidarConfig& c) { c.ground_reflectivity = 2.0; }).find("ground_reflectivity"),
      std::string::npos);
}

TEST(LidarConfigTest, RoadsidePresetIsHighAndTiltedDown) {
  const LidarConfig rsu = roadside_lidar_config();
  EXPECT_GE(rsu.mount.z_m, 4.0);
  EXPECT_GT(rsu.mount.pitch_deg, 0.0);
  EXPECT_EQ(check_lidar_config(rsu), std::nullopt);
  // The documented numbers: in front the rings span -4 to -30.8 deg, so the ground is
  // seen from 5 / tan(30.8) = 8.4 m; behind from 5 / tan(18.8) = 14.7 m.
  const LidarSimulator lidar(rsu);
  const Rigid3 pose = sensor_in_world(Pose3{}, rsu.mount);
  const Vec3 front_low = pose.rotate(lidar.ray_direction(0, 0));
  const Vec3 front_high = pose.rotate(lidar.ray_direction(63, 0));
  const Vec3 back_low = pose.rotate(lidar.ray_direction(0, 512));
  EXPECT_NEAR(std::asin(front_low.z) / kDeg, -30.8, 1e-9);
  EXPECT_NEAR(std::asin(front_high.z) / kDeg, -4.0, 1e-9);
  EXPECT_NEAR(std::asin(back_low.z) / kDeg, -18.8, 1e-9);
  EXPECT_NEAR(5.0 / std::tan(30.8 * kDeg), 8.4, 0.05);
  EXPECT_NEAR((5.0 - 1.5) / std::tan(4.0 * kDeg), 50.0, 0.1);
  EXPECT_NEAR(5.0 / std::tan(18.8 * kDeg), 14.7, 0.05);
}

TEST(LidarConfigTest, PoseCompositionByHand) {
  // Carrier at (10, 5) heading north (yaw 90 deg); sensor 1 m ahead, 1.9 m up.
  LidarMount mount;
  mount.x_m = 1.0;
  const Rigid3 t = sensor_in_world(Pose3{10.0, 5.0, 0.0, 0.0, 0.0, std::numbers::pi / 2.0}, mount);
  EXPECT_NEAR(t.translation.x, 10.0, 1e-12);
  EXPECT_NEAR(t.translation.y, 6.0, 1e-12);
  EXPECT_NEAR(t.translation.z, 1.9, 1e-12);
  const Vec3 forward = t.rotate({1.0, 0.0, 0.0});
  EXPECT_NEAR(forward.x, 0.0, 1e-12);
  EXPECT_NEAR(forward.y, 1.0, 1e-12);
  // Positive pitch tilts +x down; roll 90 deg maps +y to +z.
  const Vec3 pitched = to_rigid(Pose3{0.0, 0.0, 0.0, 0.0, 0.3, 0.0}).rotate({1.0, 0.0, 0.0});
  EXPECT_NEAR(pitched.z, -std::sin(0.3), 1e-12);
  const Vec3 rolled =
      to_rigid(Pose3{0.0, 0.0, 0.0, std::numbers::pi / 2.0, 0.0, 0.0}).rotate({0.0, 1.0, 0.0});
  EXPECT_NEAR(rolled.z, 1.0, 1e-12);
  // apply_inverse undoes apply.
  const Rigid3 r = to_rigid(Pose3{1.0, -2.0, 3.0, 0.2, -0.4, 2.5});
  const Vec3 p = r.apply_inverse(r.apply({0.3, 0.7, -1.1}));
  EXPECT_NEAR(p.x, 0.3, 1e-12);
  EXPECT_NEAR(p.y, 0.7, 1e-12);
  EXPECT_NEAR(p.z, -1.1, 1e-12);
}

}  // namespace
}  // namespace cooperrisk::sim
