#pragma once
// WorldSource: what the world node publishes, whichever world it comes from — generated
// traffic at a built-in junction, a CommonRoad recording, or an OPV2V/V2XPnP dataset.
//
// Frame and units: the world frame (metres, x east, y north, z up; yaw CCW from +x, rad);
// time in seconds since the start of the scenario (t = 0 is the first published frame).
// Threading: not thread-safe; the world node owns one source and calls it from one thread.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "cooperrisk/map/lane_graph.hpp"
#include "cooperrisk/msg/agent_info.hpp"
#include "cooperrisk/msg/geometry.hpp"
#include "cooperrisk/msg/simulation.hpp"

namespace cooperrisk::sim {

/// A CAV or a roadside unit (the wire enum; config names "cav", "rsu").
using AgentKind = msg::AgentKind;

/// A V2X agent of the world: a connected vehicle or a roadside unit.
struct AgentState {
  std::string agent_id;
  AgentKind kind = AgentKind::kCav;
  /// The agent's (clean, true) pose: a CAV's body centre on the ground (z = 0; datasets:
  /// their ego pose), a roadside unit's sensor mount at the top of its mast (z = mast
  /// height; datasets: its LiDAR pose). Sensors are mounted relative to it.
  msg::Pose3 pose;
  double speed_mps = 0.0;
  /// CAVs: the GroundTruthObject that is this vehicle (same object_id); 0 for RSUs.
  std::uint32_t object_id = 0;
};

class WorldSource {
 public:
  virtual ~WorldSource() = default;

  /// Advances the world to `t_s` [s] (>= time_s(); earlier times are ignored).
  virtual void advance_to(double t_s) = 0;
  /// Current world time [s].
  [[nodiscard]] virtual double time_s() const = 0;
  /// Every participant now (CAVs included, with agent_id set), ascending object_id.
  [[nodiscard]] virtual std::vector<msg::GroundTruthObject> objects() const = 0;
  /// Every V2X agent now, in the order the scenario lists them.
  [[nodiscard]] virtual std::vector<AgentState> agents() const = 0;
  /// The lane graph, if the source has a map (datasets may not).
  [[nodiscard]] virtual const map::LaneGraph* lane_graph() const = 0;
  /// Closed loop: places CAV `agent_id` at this pose and speed (the caller integrated its
  /// plan). False if the agent is unknown or the source replays it (open loop only).
  virtual bool set_cav_state(const std::string& agent_id, double x_m, double y_m, double yaw_rad,
                             double speed_mps) = 0;
  /// When the data end (replays); nullopt for generated worlds, which run forever.
  [[nodiscard]] virtual std::optional<double> end_time_s() const = 0;
};

}  // namespace cooperrisk::sim
