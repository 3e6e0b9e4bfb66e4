#pragma once
// Internal: an object's current state and recent motion in the WORLD frame, as the
// map predictor's mode generators read it.

#include <optional>
#include <vector>

#include "cooperrisk/msg/fused_objects.hpp"
#include "forecast.hpp"

namespace cooperrisk::prediction::detail {

struct ObjectState {
  Vec2 position;
  double heading_rad = 0.0;  ///< velocity direction, or box yaw when slow
  double speed_mps = 0.0;
  double half_length_m = 0.0;
  ClassGroup group = ClassGroup::kVehicle;
  /// Heading change per second over the last ~1 s of history [rad/s], if known.
  std::optional<double> yaw_rate_radps;
  /// Speed change per second over the last ~1 s of history [m/s^2], if known.
  std::optional<double> accel_mps2;
  /// The current position and the history positions of the last ~1 s, world frame.
  std::vector<Vec2> recent_positions;
};

/// Builds the world-frame state of a valid object observed at `stamp_ns`.
[[nodiscard]] ObjectState make_object_state(const msg::TrackedObject& object, std::int64_t stamp_ns,
                                            const EgoFrame& frame,
                                            double min_speed_for_heading_mps);

}  // namespace cooperrisk::prediction::detail
