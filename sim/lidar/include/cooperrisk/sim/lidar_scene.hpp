#pragma once
// What the simulated LiDAR sees: road users as upright oriented boxes, static
// occluders (buildings, parked trucks) as extruded polygons, and the ground plane.
// Plain structs, world frame (lidar_geometry.hpp), metres and radians.

#include <cstdint>
#include <vector>

#include "cooperrisk/map/map_elements.hpp"

namespace cooperrisk::sim {

using ParticipantId = std::int64_t;

/// A road user as an upright box (no roll or pitch). All values finite; sizes >= 0.
struct ParticipantBox {
  ParticipantId id{0};
  /// Centre of the box [m, world]; a car on the road has z_m = height_m / 2.
  double x_m{0.0};
  double y_m{0.0};
  double z_m{0.0};
  /// Full (not half) extents along the box's own x (heading), y and z [m].
  double length_m{0.0};
  double width_m{0.0};
  double height_m{0.0};
  /// Heading about +z, counter-clockwise from the world +x [rad].
  double yaw_rad{0.0};
};

/// One instant of the world. Each occluder is its polygon extruded from z = 0 to
/// height_m: rays hit its walls and, from above, its roof. The polygon may be
/// non-convex but must be simple. A sensor inside a box or an occluder does not see
/// that object (that is how a carrier's own body is ignored when it contains the
/// sensor); a box may also be excluded by id in LidarSimulator::scan.
struct LidarScene {
  std::vector<ParticipantBox> participants;
  std::vector<map::Occluder> occluders;
  /// The infinite plane z = 0 (rays from a sensor above it that point down hit it).
  bool has_ground = true;
};

}  // namespace cooperrisk::sim
