#pragma once
// Scenes for the detector tests and benchmark: the LiDAR view of each V2X agent of a
// generated world (the library's agent_sensor.hpp), hand-placed sensors, and parked cars
// as boxes.

#include <cmath>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "cooperrisk/agents/agent_sensor.hpp"
#include "cooperrisk/agents/point_cloud.hpp"
#include "cooperrisk/geometry/polygon.hpp"
#include "cooperrisk/geometry/transform.hpp"
#include "cooperrisk/sim/lidar.hpp"
#include "cooperrisk/sim/world_source.hpp"

namespace cooperrisk::agents::test {

constexpr double kDegToRad = 0.017453292519943295;

// The agent's sensor, scene, scan and static regions: the library's (agent_sensor.hpp).
using agents::AgentSensor;
using agents::is_parked_car;
using agents::participant_box;
using agents::scan_of;
using agents::scene_of;
using agents::sensor_for;
using agents::static_regions;

/// A roadside unit at (x, y) facing `yaw_rad`, 5 m mast.
inline AgentSensor roadside_sensor(double x_m, double y_m, double yaw_rad, std::uint64_t seed) {
  AgentSensor s;
  s.agent_id = "rsu";
  s.roadside = true;
  s.lidar = sim::roadside_lidar_config();
  s.lidar.seed = seed;
  s.carrier = {x_m, y_m, 0.0, 0.0, 0.0, yaw_rad};
  return s;
}

/// A CAV roof sensor on a carrier at (x, y) heading `yaw_rad`.
inline AgentSensor cav_sensor(double x_m, double y_m, double yaw_rad, std::uint64_t seed,
                              std::optional<sim::ParticipantId> self = std::nullopt) {
  AgentSensor s;
  s.agent_id = "cav";
  s.lidar.seed = seed;
  s.carrier = {x_m, y_m, 0.0, 0.0, 0.0, yaw_rad};
  s.ignore_id = self;
  return s;
}

/// The parked car as a box (world frame).
inline msg::Box3 parked_car_box(const map::Occluder& o) {
  const auto& p = o.polygon;
  return {0.25 * (p[0].x_m + p[1].x_m + p[2].x_m + p[3].x_m),
          0.25 * (p[0].y_m + p[1].y_m + p[2].y_m + p[3].y_m),
          0.5 * o.height_m,
          std::hypot(p[1].x_m - p[0].x_m, p[1].y_m - p[0].y_m),
          std::hypot(p[2].x_m - p[1].x_m, p[2].y_m - p[1].y_m),
          o.height_m,
          std::atan2(p[1].y_m - p[0].y_m, p[1].x_m - p[0].x_m)};
}

}  // namespace cooperrisk::agents::test
