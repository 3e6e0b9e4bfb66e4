#pragma once
// v2x/clock and v2x/ground_truth: published by the world node in simulation only.

#include <cstdint>
#include <string>
#include <vector>

#include "cooperrisk/msg/geometry.hpp"

namespace cooperrisk::msg {

/// Simulation time; nodes in sim time advance their SimClock from it.
struct Clock {
  std::int64_t sim_time_ns = 0;
  std::uint64_t tick = 0;
  bool operator==(const Clock&) const = default;
};

struct GroundTruthObject {
  std::uint32_t object_id = 0;
  std::string agent_id;  ///< empty unless the object is a V2X agent
  ObjectClass object_class = ObjectClass::kUnknown;
  Box3 box;              ///< world frame
  double vx_mps = 0.0;
  double vy_mps = 0.0;
  bool operator==(const GroundTruthObject&) const = default;
};

struct GroundTruth {
  std::int64_t stamp_ns = 0;
  std::uint64_t frame = 0;
  std::vector<GroundTruthObject> objects;
  bool operator==(const GroundTruth&) const = default;
};

}  // namespace cooperrisk::msg
