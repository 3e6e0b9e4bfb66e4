#pragma once
// Prediction samples from ground truth: at each sample time t, one ego view of the
// objects that have the full history and future in the data, as a predictor sees them
// (msg::TrackedObject, ego frame, 2 s of 2 Hz history) and as the metrics score them
// (eval::GroundTruthFuture, 3 s at 2 Hz).
//
// Rules (SampleConfig's defaults, REFERENCE.md section 1):
//  * Sample times t = t_first + history_length_s + n * sample_period_s (n = 0, 1, ...)
//    with t + future_steps * future_period_s <= t_last; t_first / t_last = the first and
//    last tick of the recording.
//  * Ego frame: the CAV named by `ego_id`, or when it is empty the first CAV (scenario
//    order) present at t. Its frame is its true pose at t (level: x forward, y left).
//    Without a CAV at t (or with `ego_id` set and that CAV absent) the sample uses the
//    SCENE frame: origin at the centre of the axis-aligned bounds of every recorded
//    object position, axes of the world (yaw 0), ego_id = kSceneFrameId. A CAV's own
//    object is never one of its samples' objects.
//  * An object is in a sample when its recorded states cover [t - history_length_s,
//    t + future_steps * future_period_s] (1 ms tolerance at either end) and its
//    position at t lies in the evaluation range |x| <= range_x_m, |y| <= range_y_m of
//    the ego frame (the paper's 70.4 m x 40 m).
//  * History: fusion::StateHistory (the tracker's, so the predictor sees what fusion's gt
//    mode gives it): the states at t - k * history_period_s, k = K..0, oldest first,
//    linearly interpolated between ticks; with the defaults 5 states 0.5 s apart, the
//    last at t. Velocities are ground truth; acceleration, yaw rate and covariance are 0
//    (as in fusion's gt mode); score 1; track_id = object_id.
//  * Future: the interpolated states at t + k * future_period_s, k = 1..future_steps
//    (0.5 ... 3.0 s), position and heading, all valid.
//
// Frame: every sample is in its own ego frame; ego_pose is that frame's world pose.
// Units: metres, radians, seconds; stamps [ns] of world time.
// Threading: pure functions of their arguments.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "cooperrisk/eval/prediction_metrics.hpp"
#include "cooperrisk/eval/world_recording.hpp"
#include "cooperrisk/msg/fused_objects.hpp"
#include "cooperrisk/msg/geometry.hpp"
#include "cooperrisk/sim/scenario.hpp"

namespace cooperrisk::eval {

/// ego_id of a sample in the scene frame (no CAV at that time).
inline constexpr std::string_view kSceneFrameId = "scene";

struct SampleConfig {
  /// Rate the world is stepped at [Hz] (the world node's default tick rate).
  double world_rate_hz = 10.0;
  double sample_period_s = 0.5;
  double history_length_s = 2.0;
  double history_period_s = 0.5;
  std::size_t future_steps = 6;
  double future_period_s = 0.5;
  /// Evaluation range of the ego frame [m] (half-widths).
  double range_x_m = 70.4;
  double range_y_m = 40.0;
  /// The ego CAV; empty = the first CAV present at each sample time.
  std::string ego_id;

  template <class V>
  void visit_config(V& v) {
    v("world_rate_hz", world_rate_hz, "rate the world is stepped at [Hz]");
    v("sample_period_s", sample_period_s, "time between sample times [s]");
    v("history_length_s", history_length_s, "history every object must have [s]");
    v("history_period_s", history_period_s, "history sampling period [s]");
    v("future_steps", future_steps, "future steps every object must have");
    v("future_period_s", future_period_s, "future sampling period [s]");
    v("range_x_m", range_x_m, "evaluation range, ego x half-width [m]");
    v("range_y_m", range_y_m, "evaluation range, ego y half-width [m]");
    v("ego_id", ego_id, "ego CAV; empty = first CAV present");
  }
};

/// One ego view at one time.
struct PredictionSample {
  double t_s = 0.0;
  std::int64_t stamp_ns = 0;
  /// The ego CAV's agent id, or kSceneFrameId.
  std::string ego_id;
  /// World pose of the ego frame (roll = pitch = 0).
  msg::Pose3 ego_pose;
  /// The predictor's input, ascending track_id.
  std::vector<msg::TrackedObject> objects;
  /// objects[i]'s ground truth: same index, object_id = track_id.
  std::vector<GroundTruthFuture> futures;
};

struct SampleSet {
  std::vector<PredictionSample> samples;
  /// Object-times left out for too little history or future (in range or not).
  std::size_t excluded_short = 0;
  /// Object-times with enough data but outside the evaluation range.
  std::size_t excluded_out_of_range = 0;
  std::string error;
  [[nodiscard]] bool ok() const { return error.empty(); }
};

/// The samples of a recording (rules above). Error (no samples) when a config value is
/// out of range: periods and range not > 0 or not finite, world_rate_hz not in (0, 1000].
[[nodiscard]] SampleSet make_samples(const WorldRecording& recording,
                                     const SampleConfig& config = {});

/// record_world(world, duration_s, config.world_rate_hz, progress), then make_samples.
[[nodiscard]] SampleSet extract_samples(sim::WorldSource& world, double duration_s,
                                        const SampleConfig& config = {},
                                        const ProgressCallback& progress = {});

/// A scenario replaying a recording without V2X agents (so samples use the scene frame):
/// world = kind (kCommonRoad or kTracksCsv), replay.path = `path`, replay.scene =
/// `scene` (the tracks CSV scene_id), name = the file name. Build it with
/// sim::make_world(config, path, &error).
[[nodiscard]] sim::ScenarioConfig replay_scenario(sim::WorldKind kind, const std::string& path,
                                                  const std::string& scene = {});

/// The scene_ids of a tracks CSV file in order of first appearance; empty and `error` set
/// (naming the file, line and column) when it does not read.
[[nodiscard]] std::vector<std::string> tracks_csv_scenes(const std::string& path,
                                                         std::string* error);

}  // namespace cooperrisk::eval
