#pragma once
// The common core of the CommonRoad and tracks CSV replays: recorded tracks (time-stamped
// samples of one object each), their interpolation, and the WorldSource over them.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "cooperrisk/map/lane_graph.hpp"
#include "cooperrisk/msg/geometry.hpp"
#include "cooperrisk/sim/replay_source.hpp"

namespace cooperrisk::sim::detail {

/// Two times closer than this [s] are the same instant: a source advanced to
/// 3 * 0.1 shows the state recorded at 0.30000000000000004 exactly, and an object is
/// present at its last recorded time however that time was computed.
inline constexpr double kTimeToleranceS = 1e-6;

/// `a` [rad] wrapped into [-pi, pi); values already there are returned unchanged.
[[nodiscard]] double wrap_angle(double a);

struct TrackSample {
  double t_s = 0.0;
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
  double speed_mps = 0.0;
};

struct ReplayTrack {
  std::uint32_t object_id = 0;
  msg::ObjectClass object_class = msg::ObjectClass::kUnknown;
  double length_m = 0.0;
  double width_m = 0.0;
  /// Non-empty, sorted by t_s (equal times allowed: the later sample wins).
  std::vector<TrackSample> samples;
};

/// The track's state at `t_s`: the sample itself at a recorded time (yaw wrapped), the
/// linear interpolation in between (yaw the short way), nullopt outside
/// [first, last] (each end widened by kTimeToleranceS).
[[nodiscard]] std::optional<TrackSample> state_at(const ReplayTrack& track, double t_s);

/// What the make_* functions say in error messages: "obstacle" / "track" and where the
/// ids come from ("the scenario", "scene \"a\"").
struct TrackNaming {
  std::string noun;
  std::string container;
};

/// A replay source over `tracks` (any order, unique ids) with `agents` validated
/// against them; the result's error names the agent field on failure.
[[nodiscard]] ReplayResult make_track_replay(std::vector<ReplayTrack> tracks,
                                             std::optional<map::LaneGraph> lane_graph,
                                             const std::vector<ReplayAgentConfig>& agents,
                                             const TrackNaming& naming);

/// The object id of recorded id `id`, or nullopt if it does not fit a uint32.
[[nodiscard]] std::optional<std::uint32_t> to_object_id(std::int64_t id);

}  // namespace cooperrisk::sim::detail
