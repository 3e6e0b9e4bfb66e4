#pragma once
// The ground truth of a world run, kept whole: every object's states and every CAV's
// pose at every tick. Built by stepping a sim::WorldSource at a fixed rate; the raw
// material of prediction samples (prediction_samples.hpp).
//
// Frame and units: the world frame (metres, radians, yaw CCW from +x); stamps [ns] of
// world time (WorldSource::time_s, t = 0 is the start of the scenario).
// Threading: plain values; record_world() drives the source from the calling thread.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "cooperrisk/msg/fused_objects.hpp"
#include "cooperrisk/msg/geometry.hpp"
#include "cooperrisk/sim/world_source.hpp"

namespace cooperrisk::eval {

/// The recorded life of one object.
struct ObjectTrack {
  std::uint32_t object_id = 0;
  msg::ObjectClass object_class = msg::ObjectClass::kUnknown;
  /// Box sizes [m] at the first tick the object was seen (recordings keep them fixed).
  double length_m = 0.0;
  double width_m = 0.0;
  double height_m = 0.0;
  /// World frame, one per tick the object was present, increasing stamps. x, y = box
  /// centre; yaw = box yaw; vx, vy = ground-truth velocity.
  std::vector<msg::TrackState> states;
};

/// The recorded poses of one CAV (as TrackStates: x, y, yaw of its true pose; vx, vy 0).
struct CavTrack {
  std::string agent_id;
  /// The ground-truth object that is this CAV (excluded from its own samples).
  std::uint32_t object_id = 0;
  std::vector<msg::TrackState> poses;
};

struct WorldRecording {
  /// Every tick's stamp, increasing.
  std::vector<std::int64_t> tick_stamps_ns;
  /// Ascending object_id.
  std::vector<ObjectTrack> objects;
  /// In the scenario's agent order (first seen order for CAVs that appear later).
  std::vector<CavTrack> cavs;
};

/// Called after each tick with the fraction of the run done, in (0, 1].
using ProgressCallback = std::function<void(double fraction)>;

/// What record_world produced, or why not (`error` non-empty, recording empty).
struct RecordingResult {
  WorldRecording recording;
  std::string error;
  [[nodiscard]] bool ok() const { return error.empty(); }
};

/// Steps `world` from its current time t0 at `rate_hz` (ticks t0 + k / rate_hz) to
/// min(t0 + duration_s, world.end_time_s()) inclusive and records every tick. Errors:
/// rate_hz not in (0, 1000], duration_s not > 0 (infinity is allowed only when the world
/// has an end time: "duration_s: a generated world runs forever; give a duration").
[[nodiscard]] RecordingResult record_world(sim::WorldSource& world, double duration_s,
                                           double rate_hz = 10.0,
                                           const ProgressCallback& progress = {});

}  // namespace cooperrisk::eval
