#pragma once
// The input of late fusion: the newest detection frame of one agent, after the input
// gate (input_gate.hpp) has vetted it.

#include <cstdint>
#include <string>
#include <vector>

#include "cooperrisk/msg/agent_info.hpp"

namespace cooperrisk::fusion {

/// One agent's newest accepted frame.
struct SourceFrame {
  std::string agent_id;
  /// The fusing ego's own sensor: fused whatever the communication range, and its
  /// `sensor_pose` is the clean one.
  bool ego_own = false;
  /// World pose of the sensor as shared by the agent (noisy for other agents). May be
  /// tilted (a roadside unit pitched down); boxes follow geometry/transform.hpp's
  /// convention for tilted frames.
  msg::Pose3 sensor_pose;
  /// Sensor capture time of the detections [ns], the clock of the whole system.
  std::int64_t capture_stamp_ns = 0;
  /// Boxes and velocities in the sensor frame of `sensor_pose`.
  std::vector<msg::Detection> detections;
};

}  // namespace cooperrisk::fusion
