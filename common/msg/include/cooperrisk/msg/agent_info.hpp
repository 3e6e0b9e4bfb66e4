#pragma once
// v2x/agent_info and v2x/detections: what each CAV and roadside unit shares.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cooperrisk/msg/geometry.hpp"

namespace cooperrisk::msg {

enum class AgentKind : std::uint32_t { kCav, kRsu };
/// Config names of AgentKind (config files say `kind: cav` / `kind: rsu`).
constexpr auto enum_names(AgentKind) {
  return std::array{std::pair{AgentKind::kCav, std::string_view("cav")},
                    std::pair{AgentKind::kRsu, std::string_view("rsu")}};
}

/// Pose and sensor metadata of one agent, as shared over its V2X link.
/// Keyed by `agent_id`.
struct AgentInfo {
  std::string agent_id;  ///< e.g. "cav1", "rsu2"; the DDS key
  AgentKind kind = AgentKind::kCav;
  std::int64_t stamp_ns = 0;  ///< time the shared pose refers to
  Pose3 shared_pose;          ///< world frame; may carry the link's pose noise
  Pose3 sensor_extrinsics;    ///< sensor frame expressed in the agent body frame
  double sensor_range_m = 0.0;
  bool operator==(const AgentInfo&) const = default;
};

/// One detected object.
struct Detection {
  ObjectClass object_class = ObjectClass::kUnknown;
  float score = 0.0F;         ///< confidence in [0, 1]
  Box3 box;                   ///< sensor frame of the enclosing frame's `sensor_pose`
  bool has_velocity = false;  ///< vx/vy are meaningful only when set
  double vx_mps = 0.0;
  double vy_mps = 0.0;
  bool operator==(const Detection&) const = default;
};

/// All detections of one sensor sweep of one agent. Keyed by `agent_id`.
struct DetectionFrame {
  std::string agent_id;
  std::uint32_t sequence_number = 0;
  std::int64_t capture_stamp_ns = 0;  ///< sensor capture time of the data
  std::int64_t publish_stamp_ns = 0;  ///< time the agent published it (after link delay)
  Pose3 sensor_pose;                  ///< world pose of the sensor, as shared (may be noisy)
  std::vector<Detection> detections;
  bool operator==(const DetectionFrame&) const = default;
};

}  // namespace cooperrisk::msg
