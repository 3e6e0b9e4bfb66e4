#pragma once
// Scenes for the detector tests and benchmark: the LiDAR view of each V2X agent of a
// generated world (sim/world), and conversions between the detector's and the world's
// frames.

#include <cmath>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "cooperrisk/agents/point_cloud.hpp"
#include "cooperrisk/geometry/polygon.hpp"
#include "cooperrisk/geometry/transform.hpp"
#include "cooperrisk/sim/lidar.hpp"
#include "cooperrisk/sim/world_source.hpp"

namespace cooperrisk::agents::test {

constexpr double kDegToRad = 0.017453292519943295;

/// The LiDAR of one agent: a CAV's roof sensor (sim::LidarConfig{}, 1.9 m) or a roadside
/// unit's mast sensor (sim::roadside_lidar_config(), pitched 6 deg, at the agent pose's
/// z: the generated world puts an RSU's pose at the top of its mast).
struct AgentSensor {
  std::string agent_id;
  bool roadside = false;
  sim::LidarConfig lidar;
  /// Carrier on the ground (z = 0).
  sim::Pose3 carrier;
  /// The CAV's own box, hidden from its sensor.
  std::optional<sim::ParticipantId> ignore_id;

  /// The mount as the detector wants it: sensor pose in the level carrier frame [rad].
  [[nodiscard]] msg::Pose3 sensor_in_ground() const {
    const sim::LidarMount& m = lidar.mount;
    return {m.x_m,
            m.y_m,
            m.z_m,
            m.roll_deg * kDegToRad,
            m.pitch_deg * kDegToRad,
            m.yaw_deg * kDegToRad};
  }
  [[nodiscard]] sim::Rigid3 world_from_sensor() const {
    return sim::sensor_in_world(carrier, lidar.mount);
  }
  /// world <- sensor as a geometry transform (for geometry::box_to_parent/child).
  [[nodiscard]] geometry::Transform3 world_from_sensor_geometry() const {
    const geometry::Transform3 carrier_t =
        geometry::to_transform({carrier.x_m, carrier.y_m, carrier.z_m, carrier.roll_rad,
                                carrier.pitch_rad, carrier.yaw_rad});
    return geometry::compose(carrier_t, geometry::to_transform(sensor_in_ground()));
  }
};

inline AgentSensor sensor_for(const sim::AgentState& agent, std::uint64_t seed) {
  AgentSensor s;
  s.agent_id = agent.agent_id;
  s.roadside = agent.kind != sim::AgentKind::kCav;
  const msg::Pose3& p = agent.pose;
  s.carrier = {p.x_m, p.y_m, 0.0, p.roll_rad, p.pitch_rad, p.yaw_rad};
  if (s.roadside) {
    s.lidar = sim::roadside_lidar_config();
    s.lidar.mount.z_m = p.z_m;
  } else {
    s.ignore_id = static_cast<sim::ParticipantId>(agent.object_id);
  }
  s.lidar.seed = seed;
  return s;
}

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

inline sim::ParticipantBox participant_box(sim::ParticipantId id, const msg::Box3& b) {
  return {id, b.x_m, b.y_m, b.z_m, b.length_m, b.width_m, b.height_m, b.yaw_rad};
}

/// Every object of the world as a participant box (id = object_id), and the map's
/// buildings and parked cars as occluders.
inline sim::LidarScene scene_of(const sim::WorldSource& world) {
  sim::LidarScene scene;
  for (const msg::GroundTruthObject& o : world.objects()) {
    scene.participants.push_back(participant_box(o.object_id, o.box));
  }
  if (const map::LaneGraph* graph = world.lane_graph()) scene.occluders = graph->occluders();
  return scene;
}

/// A parked car of the layout: a small, low occluder with four corners (sim/scenario
/// places them on the kerbs). Not a map structure and not a world object either.
inline bool is_parked_car(const map::Occluder& o) {
  if (o.polygon.size() != 4 || o.height_m > 2.5) return false;
  const auto& p = o.polygon;
  return std::hypot(p[1].x_m - p[0].x_m, p[1].y_m - p[0].y_m) <= 6.0 &&
         std::hypot(p[2].x_m - p[1].x_m, p[2].y_m - p[1].y_m) <= 6.0;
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

/// The map's static structures (every occluder but the parked cars: buildings, the
/// roundabout island) in the sensor carrier's ground frame, for LidarDetector::detect.
inline std::vector<geometry::Polygon> static_regions(const sim::LidarScene& scene,
                                                     const AgentSensor& sensor) {
  const double c = std::cos(sensor.carrier.yaw_rad);
  const double s = std::sin(sensor.carrier.yaw_rad);
  std::vector<geometry::Polygon> out;
  for (const map::Occluder& o : scene.occluders) {
    if (is_parked_car(o)) continue;
    geometry::Polygon polygon;
    for (const map::Point2& p : o.polygon) {
      const double dx = p.x_m - sensor.carrier.x_m;
      const double dy = p.y_m - sensor.carrier.y_m;
      polygon.push_back({c * dx + s * dy, -s * dx + c * dy});
    }
    out.push_back(std::move(polygon));
  }
  return out;
}

/// One scan of `sensor` in `scene`.
inline sim::LidarScan scan_of(const sim::LidarScene& scene, const AgentSensor& sensor) {
  const sim::LidarSimulator lidar(sensor.lidar);
  std::mt19937_64 rng(sensor.lidar.seed);
  return lidar.scan(scene, sensor.world_from_sensor(), rng, sensor.ignore_id);
}

}  // namespace cooperrisk::agents::test
