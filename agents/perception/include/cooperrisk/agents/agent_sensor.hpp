#pragma once
// The LiDAR view of one V2X agent of a world (sim/world): its sensor (preset of its kind,
// mount, carrier pose), the scene it scans (every participant box and the map's
// occluders), one scan, the static map regions the detector drops points on, and the
// mount and sensor poses the agent node shares. Used by the agent node, the detector's
// tests and benchmarks, and `cooperrisk bench` (one source for these set-ups).
//
// Frames: carrier = the agent's level ground pose in the world (z = 0); sensor = the
// LiDAR frame (sim/lidar's mount on the carrier). Angles of msg poses in radians.
// Threading: pure functions of their arguments.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "cooperrisk/geometry/polygon.hpp"
#include "cooperrisk/geometry/transform.hpp"
#include "cooperrisk/msg/geometry.hpp"
#include "cooperrisk/sim/lidar.hpp"
#include "cooperrisk/sim/world_source.hpp"

namespace cooperrisk::agents {

/// The mount as the detector wants it: sensor pose in the level carrier frame [rad].
[[nodiscard]] msg::Pose3 mount_pose(const sim::LidarMount& mount);

/// World pose of a sensor mounted at `mount` (mount_pose) on a level carrier (roll =
/// pitch = 0: vehicles and masts in our worlds stand on flat ground).
[[nodiscard]] msg::Pose3 sensor_pose_in_world(const msg::Pose3& carrier, const msg::Pose3& mount);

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

  /// mount_pose(lidar.mount).
  [[nodiscard]] msg::Pose3 sensor_in_ground() const;
  [[nodiscard]] sim::Rigid3 world_from_sensor() const;
  /// world <- sensor as a geometry transform (for geometry::box_to_parent/child).
  [[nodiscard]] geometry::Transform3 world_from_sensor_geometry() const;
  /// The carrier as a msg pose.
  [[nodiscard]] msg::Pose3 carrier_pose() const;
  /// World pose of the sensor (what a DetectionFrame's sensor_pose holds).
  [[nodiscard]] msg::Pose3 sensor_pose() const;
};

/// The sensor of `agent` (its kind's preset, `seed` as the LiDAR seed).
[[nodiscard]] AgentSensor sensor_for(const sim::AgentState& agent, std::uint64_t seed);

[[nodiscard]] sim::ParticipantBox participant_box(sim::ParticipantId id, const msg::Box3& box);

/// Every object of the world as a participant box (id = object_id), and the map's
/// buildings and parked cars as occluders.
[[nodiscard]] sim::LidarScene scene_of(const sim::WorldSource& world);

/// A parked car of the layout: a small, low occluder with four corners (sim/scenario
/// places them on the kerbs). Not a map structure and not a world object either.
[[nodiscard]] bool is_parked_car(const map::Occluder& occluder);

/// The map's static structures (every occluder but the parked cars: buildings, the
/// roundabout island) in the sensor carrier's ground frame, for LidarDetector::detect.
[[nodiscard]] std::vector<geometry::Polygon> static_regions(const sim::LidarScene& scene,
                                                            const AgentSensor& sensor);

/// One scan of `sensor` in `scene` (its own seed).
[[nodiscard]] sim::LidarScan scan_of(const sim::LidarScene& scene, const AgentSensor& sensor);

}  // namespace cooperrisk::agents
