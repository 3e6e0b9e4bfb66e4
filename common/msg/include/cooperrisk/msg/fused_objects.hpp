#pragma once
// v2x/fused_objects: the fusion server's tracked view of the scene for one ego.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "cooperrisk/msg/geometry.hpp"

namespace cooperrisk::msg {

/// One past state of a track, ego frame.
struct TrackState {
  std::int64_t stamp_ns = 0;
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
  double vx_mps = 0.0;
  double vy_mps = 0.0;
  bool operator==(const TrackState&) const = default;
};

/// A tracked object in the ego frame with its state history.
struct TrackedObject {
  std::uint32_t track_id = 0;         ///< stable over the track's life
  ObjectClass object_class = ObjectClass::kUnknown;
  float score = 0.0F;                 ///< track confidence [0, 1]
  Box3 box;                           ///< ego frame
  double vx_mps = 0.0;
  double vy_mps = 0.0;
  double ax_mps2 = 0.0;               ///< acceleration estimate, ego frame
  double ay_mps2 = 0.0;
  double yaw_rate_radps = 0.0;
  std::array<double, 16> covariance{};  ///< 4x4 row-major over (x, y, vx, vy)
  std::vector<TrackState> history;    ///< oldest first
  bool operator==(const TrackedObject&) const = default;
};

/// The fused, tracked objects for one ego CAV. Keyed by `ego_id`.
struct FusedObjects {
  std::string ego_id;
  std::int64_t stamp_ns = 0;          ///< fusion tick
  std::int64_t capture_stamp_ns = 0;  ///< oldest capture stamp that contributed
  Pose3 ego_pose;                     ///< world pose of the ego frame
  std::string perception_mode;        ///< v2x, single or gt
  std::uint32_t agents_fused = 0;     ///< agents whose frames contributed (the ego included)
  std::vector<TrackedObject> objects;
  bool operator==(const FusedObjects&) const = default;
};

}  // namespace cooperrisk::msg
