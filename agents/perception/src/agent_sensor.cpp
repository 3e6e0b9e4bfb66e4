#include "cooperrisk/agents/agent_sensor.hpp"

#include <cmath>
#include <numbers>
#include <random>

namespace cooperrisk::agents {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

}  // namespace

msg::Pose3 mount_pose(const sim::LidarMount& m) {
  return {
      m.x_m, m.y_m, m.z_m, m.roll_deg * kDegToRad, m.pitch_deg * kDegToRad, m.yaw_deg * kDegToRad};
}

msg::Pose3 sensor_pose_in_world(const msg::Pose3& carrier, const msg::Pose3& mount) {
  const double c = std::cos(carrier.yaw_rad), s = std::sin(carrier.yaw_rad);
  return {carrier.x_m + c * mount.x_m - s * mount.y_m,
          carrier.y_m + s * mount.x_m + c * mount.y_m,
          carrier.z_m + mount.z_m,
          mount.roll_rad,
          mount.pitch_rad,
          std::remainder(carrier.yaw_rad + mount.yaw_rad, 2.0 * std::numbers::pi)};
}

msg::Pose3 AgentSensor::sensor_in_ground() const { return mount_pose(lidar.mount); }

sim::Rigid3 AgentSensor::world_from_sensor() const {
  return sim::sensor_in_world(carrier, lidar.mount);
}

geometry::Transform3 AgentSensor::world_from_sensor_geometry() const {
  return geometry::compose(geometry::to_transform(carrier_pose()),
                           geometry::to_transform(sensor_in_ground()));
}

msg::Pose3 AgentSensor::carrier_pose() const {
  return {carrier.x_m,      carrier.y_m,       carrier.z_m,
          carrier.roll_rad, carrier.pitch_rad, carrier.yaw_rad};
}

msg::Pose3 AgentSensor::sensor_pose() const {
  return sensor_pose_in_world(carrier_pose(), sensor_in_ground());
}

AgentSensor sensor_for(const sim::AgentState& agent, std::uint64_t seed) {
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

sim::ParticipantBox participant_box(sim::ParticipantId id, const msg::Box3& b) {
  return {id, b.x_m, b.y_m, b.z_m, b.length_m, b.width_m, b.height_m, b.yaw_rad};
}

sim::LidarScene scene_of(const sim::WorldSource& world) {
  sim::LidarScene scene;
  for (const msg::GroundTruthObject& o : world.objects()) {
    scene.participants.push_back(participant_box(o.object_id, o.box));
  }
  if (const map::LaneGraph* graph = world.lane_graph()) scene.occluders = graph->occluders();
  return scene;
}

bool is_parked_car(const map::Occluder& o) {
  if (o.polygon.size() != 4 || o.height_m > 2.5) return false;
  const auto& p = o.polygon;
  return std::hypot(p[1].x_m - p[0].x_m, p[1].y_m - p[0].y_m) <= 6.0 &&
         std::hypot(p[2].x_m - p[1].x_m, p[2].y_m - p[1].y_m) <= 6.0;
}

std::vector<geometry::Polygon> static_regions(const sim::LidarScene& scene,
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

sim::LidarScan scan_of(const sim::LidarScene& scene, const AgentSensor& sensor) {
  const sim::LidarSimulator lidar(sensor.lidar);
  std::mt19937_64 rng(sensor.lidar.seed);
  return lidar.scan(scene, sensor.world_from_sensor(), rng, sensor.ignore_id);
}

}  // namespace cooperrisk::agents
