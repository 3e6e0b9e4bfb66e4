#pragma once
// Late fusion for one ego at one fusion tick: the newest detection frame of every agent
// goes to the world and the ego frame, is moved to the tick (latency compensation),
// filtered, and merged across agents by class-agnostic rotated-BEV NMS.
//
// Order of operations per detection (each dropped detection is counted once, under
// the first check it fails):
//   1. agent in communication range of the ego (else the whole frame is skipped);
//   2. score >= score_threshold                                   (below_score);
//   3. length, width, height within the oversize limits            (oversize);
//   4. box sensor -> world (box_to_parent), velocity to the world;
//   5. when the frame is older than the tick: centre += v * min(age, max_propagation_s)
//      with v = the detection's own velocity, else the motion lookup's, else none;
//   6. world -> ego (box_to_child); centre inside the evaluation range (out_of_range);
//      centre outside the ego's own body grown by its margin, EgoFootprint (ego_self);
//   7. NMS over all agents' survivors: descending score, ties by source order then
//      detection order; IoU > nms_iou_threshold suppresses            (suppressed).
// The cheap checks come before the transforms so that the motion lookup is only asked
// about detections that can still be kept.
//
// Frames: the world is ENU (msg::Pose3); the ego frame is LEVEL (the ego pose's roll and
// pitch are ignored), x forward. Units: metres, radians, seconds, nanosecond stamps.
// Threading: pure functions; the lookup is called on the caller's thread, in order.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "cooperrisk/fusion/fusion_config.hpp"
#include "cooperrisk/fusion/source_frame.hpp"
#include "cooperrisk/msg/agent_info.hpp"

namespace cooperrisk::fusion {

/// A horizontal velocity in the world frame [m/s].
struct Velocity2 {
  double vx_mps = 0.0;
  double vy_mps = 0.0;
  bool operator==(const Velocity2&) const = default;
};

/// Velocity of the object a world box describes at a stamp, when the caller knows it
/// (the tracker: the confirmed track nearest the box at that stamp); nullopt = unknown.
/// Asked only for detections of stale frames without a velocity of their own.
using MotionLookup = std::function<std::optional<Velocity2>(const msg::Box3& world_box,
                                                            std::int64_t capture_stamp_ns)>;

/// Where a fused detection's velocity came from.
enum class VelocitySource : std::uint8_t {
  kNone,    ///< no velocity: not moved
  kOwn,     ///< the detection's own (has_velocity), rotated to the world
  kLookup,  ///< the motion lookup
};

/// One detection kept by fuse().
struct FusedDetection {
  msg::ObjectClass object_class = msg::ObjectClass::kUnknown;
  float score = 0.0F;
  /// Ego frame, at the fusion tick (after propagation).
  msg::Box3 box_ego;
  /// World frame, at the fusion tick (after propagation).
  msg::Box3 box_world;
  /// World frame; set when velocity_source != kNone.
  std::optional<Velocity2> velocity_world;
  VelocitySource velocity_source = VelocitySource::kNone;
  /// Index of the frame in fuse()'s `frames` and of the detection in that frame.
  std::size_t source_index = 0;
  std::size_t detection_index = 0;
  /// Capture stamp of the source frame [ns].
  std::int64_t capture_stamp_ns = 0;
  /// How far in time the centre was moved [s]; 0 when not moved.
  double propagated_s = 0.0;
};

/// What one fuse() call did. Detections: in = below_score + oversize + out_of_range +
/// suppressed + kept, counting the frames of used agents only.
struct FusionCounts {
  std::size_t in = 0;
  std::size_t below_score = 0;
  std::size_t oversize = 0;
  std::size_t out_of_range = 0;
  std::size_t ego_self = 0;  ///< boxes of the ego itself (EgoFootprint)
  std::size_t suppressed = 0;
  std::size_t kept = 0;
  /// Frames fused / skipped because the agent was beyond communication_range_m.
  std::size_t agents_used = 0;
  std::size_t agents_out_of_range = 0;
  /// Detections (that passed score and size) moved to the tick, and those of stale
  /// frames that could not be moved because no velocity was known.
  std::size_t propagated = 0;
  std::size_t stale_without_velocity = 0;
  bool operator==(const FusionCounts&) const = default;
};

struct FusionResult {
  /// Kept detections in NMS order: descending score, ties by source then detection.
  std::vector<FusedDetection> detections;
  FusionCounts counts;
};

/// Fuses `frames` (one per agent, any order; the order breaks score ties) for the ego
/// whose level pose in the world is `ego_pose`, at `tick_ns`. `config` should pass
/// validate(); non-finite inputs never produce output (NaN fails every check). A frame
/// captured after `tick_ns` is used as it is, not moved back.
[[nodiscard]] FusionResult fuse(const FusionConfig& config, const msg::Pose3& ego_pose,
                                std::span<const SourceFrame> frames, std::int64_t tick_ns,
                                const MotionLookup& motion = {});

/// The horizontal world velocity whose components in the sensor's xy plane are
/// (vx_mps, vy_mps): exact for a tilted sensor (the velocity analogue of
/// geometry::box_to_parent's heading rule), a plain rotation by yaw for a level one.
[[nodiscard]] Velocity2 velocity_to_world(double vx_mps, double vy_mps,
                                          const msg::Pose3& sensor_pose);

}  // namespace cooperrisk::fusion
