#include "cooperrisk/sim/lidar_config.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

namespace cooperrisk::sim {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// Written so that NaN fails every check.
bool in_range(double x, double lo, double hi) { return x >= lo && x <= hi; }

std::string problem(const char* key, double value, const char* expected) {
  std::ostringstream s;
  s << "lidar config: " << key << " = " << value << ", expected " << expected;
  return s.str();
}

}  // namespace

LidarConfig roadside_lidar_config() {
  LidarConfig c;
  c.mount.z_m = 5.0;
  c.mount.pitch_deg = 6.0;
  return c;
}

std::optional<std::string> check_lidar_config(const LidarConfig& c) {
  constexpr double kMaxIndex = 65535.0;
  if (c.channels < 1 || c.channels > kMaxIndex) {
    return problem("channels", c.channels, "1-65535");
  }
  if (c.azimuth_columns < 1 || c.azimuth_columns > kMaxIndex) {
    return problem("azimuth_columns", c.azimuth_columns, "1-65535");
  }
  if (!(c.upper_elevation_deg > -90.0 && c.upper_elevation_deg < 90.0)) {
    return problem("upper_elevation_deg", c.upper_elevation_deg, "in (-90, 90)");
  }
  if (!(c.lower_elevation_deg > -90.0 && c.lower_elevation_deg <= c.upper_elevation_deg)) {
    return problem("lower_elevation_deg", c.lower_elevation_deg, "in (-90, upper_elevation_deg]");
  }
  if (!(c.min_range_m >= 0.0 && std::isfinite(c.min_range_m))) {
    return problem("min_range_m", c.min_range_m, ">= 0");
  }
  if (!(c.max_range_m > c.min_range_m && std::isfinite(c.max_range_m))) {
    return problem("max_range_m", c.max_range_m, "finite and > min_range_m");
  }
  const LidarMount& m = c.mount;
  for (const auto& [key, value] :
       {std::pair{"mount.x_m", m.x_m}, std::pair{"mount.y_m", m.y_m}, std::pair{"mount.z_m", m.z_m},
        std::pair{"mount.roll_deg", m.roll_deg}, std::pair{"mount.pitch_deg", m.pitch_deg},
        std::pair{"mount.yaw_deg", m.yaw_deg}}) {
    if (!std::isfinite(value)) return problem(key, value, "a finite number");
  }
  if (!(c.rate_hz > 0.0 && std::isfinite(c.rate_hz))) {
    return problem("rate_hz", c.rate_hz, "finite and > 0");
  }
  if (!(c.range_noise_stddev_m >= 0.0 && std::isfinite(c.range_noise_stddev_m))) {
    return problem("range_noise_stddev_m", c.range_noise_stddev_m, "finite and >= 0");
  }
  if (!in_range(c.dropout_probability, 0.0, 1.0)) {
    return problem("dropout_probability", c.dropout_probability, "in [0, 1]");
  }
  for (const auto& [key, value] :
       {std::pair{"ground_reflectivity", c.ground_reflectivity},
        std::pair{"participant_reflectivity", c.participant_reflectivity},
        std::pair{"occluder_reflectivity", c.occluder_reflectivity}}) {
    if (!in_range(value, 0.0, 1.0)) return problem(key, value, "in [0, 1]");
  }
  return std::nullopt;
}

Rigid3 mount_transform(const LidarMount& m) {
  return to_rigid(Pose3{m.x_m, m.y_m, m.z_m, m.roll_deg * kDegToRad, m.pitch_deg * kDegToRad,
                        m.yaw_deg * kDegToRad});
}

Rigid3 sensor_in_world(const Pose3& carrier_in_world, const LidarMount& mount) {
  return compose(to_rigid(carrier_in_world), mount_transform(mount));
}

}  // namespace cooperrisk::sim
