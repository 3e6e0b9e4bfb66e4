#pragma once
// Replay world sources: recorded traffic played back through the WorldSource interface.
//
// * CommonRoad scenarios (make_commonroad_replay) and tracks CSV scenes
//   (make_tracks_csv_replay): every recorded obstacle / track is a ground-truth object from
//   its first to its last state; in between, position, heading (the short way round the
//   circle) and speed are interpolated linearly. A CAV takes over one recorded obstacle: it
//   IS that object (agent_id set on it); it follows the recording (open loop) until the
//   caller places it with set_cav_state (closed loop), from then on for good. Roadside units
//   stand at configured poses.
// * OPV2V / V2X-Real / V2XPnP dataset scenarios (make_opv2v_replay): the ground truth of
//   every frame, loaded at once without point clouds; open loop only.
//
// Frame and units: the recording's frame as the world frame (metres, x east, y north,
// z up; yaw CCW from +x in [-pi, pi)); datasets converted to that right-handed convention.
// Time [s] from the start of the recording, see each make_* function for its origin.
// Boxes: full sizes, z at the box centre; recordings give length and width, the height
// comes from the class (replay_box_height_m).
// Errors: the make_* functions never throw; they return an error message naming the
// config field ("agents[1].take_over_obstacle_id: ...") or the data element.
// Threading: a source is not thread-safe (as WorldSource); the make_* functions are free
// functions without shared state.
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cooperrisk/io/commonroad.hpp"
#include "cooperrisk/io/opv2v.hpp"
#include "cooperrisk/io/tracks_csv.hpp"
#include "cooperrisk/map/lane_graph.hpp"
#include "cooperrisk/msg/geometry.hpp"
#include "cooperrisk/sim/world_source.hpp"

namespace cooperrisk::sim {

/// Box height [m] of a replayed object of class `c`: car 1.5, truck 3.5, bus 3.2,
/// pedestrian 1.75, cyclist 1.7, motorcycle 1.5, unknown 1.5 (as a car).
[[nodiscard]] double replay_box_height_m(msg::ObjectClass c);

/// A V2X agent added to a recording.
struct ReplayAgentConfig {
  std::string id;
  AgentKind kind = AgentKind::kCav;
  /// CAV (required): the recorded obstacle (CommonRoad obstacle id, tracks CSV track_id)
  /// this CAV is. Must be empty for a roadside unit.
  std::optional<std::int64_t> take_over_obstacle_id;
  /// RSU: position of the mast [m] and heading [rad] in the world frame. Not used for CAVs (they
  /// have the obstacle's pose).
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
  /// RSU: sensor mast height [m]; AgentState::pose.z_m of the RSU (its sensor mount).
  double mast_height_m = 5.0;

  template <class V>
  void visit_config(V& v) {
    v.required("id", id, "agent id (e.g. cav1, rsu1), unique");
    v("kind", kind, "cav or rsu");
    v("take_over_obstacle_id", take_over_obstacle_id,
      "cav: id of the recorded obstacle / track this CAV is (required for a cav)");
    v("x_m", x_m, "rsu: mast foot x [m]");
    v("y_m", y_m, "rsu: mast foot y [m]");
    v("yaw_rad", yaw_rad, "rsu: heading [rad], CCW from +x");
    v("mast_height_m", mast_height_m, "rsu: sensor mast height [m]");
  }
};

struct CommonRoadReplayConfig {
  std::vector<ReplayAgentConfig> agents;

  template <class V>
  void visit_config(V& v) {
    v("agents", agents, "CAVs (taking over recorded obstacles) and roadside units");
  }
};

struct TracksCsvReplayConfig {
  /// The scene of the CSV to replay (a file may hold several).
  std::string scene_id;
  /// Recording time [s] (timestamp_s) of t = 0; empty = the scene's first timestamp.
  std::optional<double> time_origin_s;
  std::vector<ReplayAgentConfig> agents;

  template <class V>
  void visit_config(V& v) {
    v.required("scene_id", scene_id, "scene_id of the rows to replay");
    v("time_origin_s", time_origin_s, "timestamp_s of t = 0 [s]; null = first timestamp");
    v("agents", agents, "CAVs (taking over recorded tracks) and roadside units");
  }
};

struct Opv2vReplayConfig {
  /// Unit of the files' `speed` values: true km/h (OPV2V / OpenCDA), false m/s.
  bool speed_in_km_per_h = true;
  /// Box of a CAV that no agent lists among its `vehicles` (a CAV's own file never lists
  /// it): full sizes [m], about those of CARLA's Lincoln MKZ 2017.
  double cav_length_m = 4.9;
  double cav_width_m = 2.1;
  double cav_height_m = 1.5;
  /// How many messages of skipped files ReplayLoadReport::problems keeps (counts exact).
  std::size_t max_problems = 20;

  template <class V>
  void visit_config(V& v) {
    v("speed_in_km_per_h", speed_in_km_per_h, "speed values in km/h (OPV2V); false: m/s");
    v("cav_length_m", cav_length_m, "length of a CAV box no agent lists [m]");
    v("cav_width_m", cav_width_m, "width of a CAV box no agent lists [m]");
    v("cav_height_m", cav_height_m, "height of a CAV box no agent lists [m]");
    v("max_problems", max_problems, "skipped-file messages kept in the load report");
  }
};

/// What building a replay read and dropped.
struct ReplayLoadReport {
  /// Time frames of the recording (datasets: the frame index; others: 0).
  std::size_t frames = 0;
  /// Datasets: time frames not shown because a file of theirs was bad (the source holds
  /// the last good frame over them).
  std::size_t skipped_frames = 0;
  /// Datasets: agent files (<agent>/<stem>.yaml) that did not load or had a bad object.
  std::size_t skipped_files = 0;
  /// The first Opv2vReplayConfig::max_problems messages of skipped files.
  std::vector<std::string> problems;
};

/// A replay source, or an error message (empty on success).
struct ReplayResult {
  std::unique_ptr<WorldSource> source;
  std::string error;
  ReplayLoadReport report;
  [[nodiscard]] bool ok() const { return source != nullptr; }
};

/// CommonRoad replay. Time origin: time step 0, t = time_step * scenario.time_step_s.
/// Objects: object_id = obstacle id; class from the obstacle type as
/// io::track_type_from_commonroad maps it ("bicycle" -> cyclist, "taxi" -> car, unknown
/// types -> unknown); length and width from the rectangle; velocity = speed along the
/// heading. end_time_s() = the last recorded state. lane_graph() = `lane_graph`.
/// Errors: time_step_s <= 0, an obstacle id outside [0, 2^32) or repeated, an obstacle
/// without states, and in the agents: an empty or duplicate id, a CAV without
/// take_over_obstacle_id or taking over an unknown obstacle or one another CAV has, an
/// RSU with take_over_obstacle_id. agents(): RSUs always; a CAV while its obstacle is
/// recorded, or from its first set_cav_state on. set_cav_state: false for an RSU, an
/// unknown id or a non-finite value.
[[nodiscard]] ReplayResult make_commonroad_replay(const io::CommonRoadScenario& scenario,
                                                  map::LaneGraph lane_graph,
                                                  const CommonRoadReplayConfig& config);

/// Tracks CSV replay of the rows of scene config.scene_id (io::group_tracks). Time:
/// t = timestamp_s - time origin (config.time_origin_s, else the scene's first
/// timestamp). object_id = track_id; class (io::to_object_class), length and width from
/// the track's first row. lane_graph() = `lane_graph` or nullptr. Errors: as
/// make_commonroad_replay for ids and agents; an unknown scene_id lists the scenes there
/// are.
[[nodiscard]] ReplayResult make_tracks_csv_replay(const std::vector<io::TrackRow>& rows,
                                                  std::optional<map::LaneGraph> lane_graph,
                                                  const TracksCsvReplayConfig& config);

/// Agent id of dataset agent folder `folder_id` in an OPV2V replay: the folder name
/// itself ("641", "-1"), so a CAV's agent id is also its object id in decimal.
[[nodiscard]] std::string opv2v_agent_id(int folder_id);

/// OPV2V / V2X-Real / V2XPnP replay of one indexed scenario. Every frame's ground truth is
/// loaded at construction (no point clouds; O(frames x agents x objects) memory).
/// Time: the frames of all agents are aligned by stem; frame k of the sorted stems is at
/// t = k * io::kOpv2vFramePeriodS (the stems are frame counters: 000068, 000070, ... are
/// t = 0, 0.1, ...). advance_to shows frame floor(t / 0.1), clamped to the last one;
/// end_time_s() = the last frame's time.
/// A frame is shown only if every agent file with its stem loaded; otherwise it is skipped
/// (counted) and the source holds the last good frame (before the first good one: no
/// objects, no agents). An agent without a file for a stem is absent from that frame.
/// Objects: the union of all agents' `vehicles`, deduplicated by id (the first agent in
/// folder-id order wins, so RSUs before CAVs); object_id = vehicle id (a file id outside
/// [0, 2^32) makes the file bad); velocity = speed along the heading. A CAV (folder id >= 0)
/// is the object with its folder id, listed by another agent (OPV2V lists CAVs by their
/// CARLA actor id, which is the folder id); if no agent lists it, its box is built from its
/// pose with the config's CAV sizes. Its agent_id is opv2v_agent_id(folder id).
/// Agents (those with a file in the frame, in scenario order: RSUs first): CAVs (folder id
/// >= 0) and RSUs (< 0); pose = true_ego_pose if the file has it, else lidar_pose (an
/// RSU's pose is its LiDAR, as the datasets give no mast foot). A CAV's speed is that of
/// its listed object, else from the displacement to its neighbouring shown frames.
/// lane_graph() = nullptr; set_cav_state() = false. Errors: no frames at all, or none
/// loaded (the message names the first problem).
[[nodiscard]] ReplayResult make_opv2v_replay(const io::Opv2vScenario& scenario,
                                             const Opv2vReplayConfig& config = {});

}  // namespace cooperrisk::sim
