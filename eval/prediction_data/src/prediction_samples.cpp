#include "cooperrisk/eval/prediction_samples.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <unordered_set>

#include "cooperrisk/fusion/state_history.hpp"
#include "cooperrisk/geometry/transform.hpp"
#include "cooperrisk/io/tracks_csv.hpp"

namespace cooperrisk::eval {
namespace {

constexpr double kMaxRateHz = 1000.0;
// Time slack at the ends of a recorded life: ticks are computed as t0 + k / rate, so
// a state meant for exactly t may be stamped a few ns off.
constexpr std::int64_t kToleranceNs = 1'000'000;

std::int64_t to_ns(double seconds) { return std::llround(seconds * 1e9); }

std::string check_config(const SampleConfig& c) {
  const auto positive = [](double x) { return std::isfinite(x) && x > 0.0; };
  if (!(c.world_rate_hz > 0.0 && c.world_rate_hz <= kMaxRateHz))
    return "world_rate_hz = " + std::to_string(c.world_rate_hz) + ", expected in (0, 1000]";
  if (!positive(c.sample_period_s)) return "sample_period_s: expected a number > 0";
  if (!positive(c.history_period_s)) return "history_period_s: expected a number > 0";
  if (!(std::isfinite(c.history_length_s) && c.history_length_s >= 0.0))
    return "history_length_s: expected a number >= 0";
  if (!positive(c.future_period_s)) return "future_period_s: expected a number > 0";
  if (c.future_steps == 0) return "future_steps: expected >= 1";
  if (!positive(c.range_x_m) || !positive(c.range_y_m))
    return "range_x_m, range_y_m: expected numbers > 0";
  return {};
}

// The state at `stamp` by linear interpolation between the records around it; an end
// record stands for times up to kToleranceNs beyond it.
std::optional<msg::TrackState> state_at(const std::vector<msg::TrackState>& states,
                                        std::int64_t stamp) {
  if (states.empty()) return std::nullopt;
  if (stamp < states.front().stamp_ns - kToleranceNs) return std::nullopt;
  if (stamp > states.back().stamp_ns + kToleranceNs) return std::nullopt;
  const auto after =
      std::lower_bound(states.begin(), states.end(), stamp,
                       [](const msg::TrackState& s, std::int64_t t) { return s.stamp_ns < t; });
  msg::TrackState out;
  if (after == states.begin()) {
    out = states.front();
  } else if (after == states.end()) {
    out = states.back();
  } else {
    const msg::TrackState& a = *std::prev(after);
    const double w =
        static_cast<double>(stamp - a.stamp_ns) / static_cast<double>(after->stamp_ns - a.stamp_ns);
    out = fusion::interpolate(a, *after, w);
  }
  out.stamp_ns = stamp;
  return out;
}

// True when the states cover [from, to] without a gap longer than `max_gap`.
bool covers(const std::vector<msg::TrackState>& states, std::int64_t from, std::int64_t to,
            std::int64_t max_gap) {
  if (states.empty() || states.front().stamp_ns > from + kToleranceNs ||
      states.back().stamp_ns < to - kToleranceNs) {
    return false;
  }
  for (std::size_t i = 1; i < states.size(); ++i) {
    if (states[i].stamp_ns < from) continue;
    if (states[i - 1].stamp_ns > to) break;
    if (states[i].stamp_ns - states[i - 1].stamp_ns > max_gap) return false;
  }
  return true;
}

msg::Pose3 scene_frame(const WorldRecording& recording) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double min_x = kInf;
  double max_x = -kInf;
  double min_y = kInf;
  double max_y = -kInf;
  for (const ObjectTrack& o : recording.objects) {
    for (const msg::TrackState& s : o.states) {
      min_x = std::min(min_x, s.x_m);
      max_x = std::max(max_x, s.x_m);
      min_y = std::min(min_y, s.y_m);
      max_y = std::max(max_y, s.y_m);
    }
  }
  if (!std::isfinite(min_x)) return {};
  return {0.5 * (min_x + max_x), 0.5 * (min_y + max_y), 0.0, 0.0, 0.0, 0.0};
}

struct EgoFrame {
  std::string id;
  msg::Pose3 pose;
  std::optional<std::uint32_t> object_id;
};

EgoFrame ego_at(const WorldRecording& recording, const SampleConfig& config,
                const msg::Pose3& scene, std::int64_t stamp) {
  for (const CavTrack& cav : recording.cavs) {
    if (!config.ego_id.empty() && cav.agent_id != config.ego_id) continue;
    if (const auto p = state_at(cav.poses, stamp)) {
      return {cav.agent_id, {p->x_m, p->y_m, 0.0, 0.0, 0.0, p->yaw_rad}, cav.object_id};
    }
  }
  return {std::string(kSceneFrameId), scene, std::nullopt};
}

// World -> ego frame of one state (level frames: a planar rigid transform).
class EgoTransform {
 public:
  explicit EgoTransform(const msg::Pose3& ego)
      : ego_(geometry::to_transform(ego)), yaw_(ego.yaw_rad) {}
  [[nodiscard]] msg::TrackState state(const msg::TrackState& w) const {
    const geometry::Vec3 p = ego_.apply_inverse({w.x_m, w.y_m, 0.0});
    const geometry::Vec3 v = ego_.rotate_inverse({w.vx_mps, w.vy_mps, 0.0});
    return {w.stamp_ns, p.x, p.y, fusion::wrap_angle(w.yaw_rad - yaw_), v.x, v.y};
  }

 private:
  geometry::Transform3 ego_;
  double yaw_;
};

// The history of `track` sampled at `stamp` (world frame), or nullopt if incomplete.
std::optional<std::vector<msg::TrackState>> history_at(const ObjectTrack& track,
                                                       const SampleConfig& config,
                                                       std::int64_t stamp,
                                                       const msg::TrackState& now) {
  fusion::StateHistory history(config.history_period_s, config.history_length_s,
                               static_cast<double>(kToleranceNs) * 1e-9);
  const std::int64_t from = stamp - to_ns(config.history_length_s + config.history_period_s);
  for (const msg::TrackState& s : track.states) {
    if (s.stamp_ns >= stamp) break;
    if (s.stamp_ns >= from) (void)history.record(s);
  }
  (void)history.record(now);
  std::vector<msg::TrackState> states = history.sample(stamp);
  if (states.size() != history.max_samples()) return std::nullopt;
  return states;
}

struct SampledObject {
  msg::TrackedObject object;
  GroundTruthFuture future;
};

SampledObject sample_object(const ObjectTrack& track, const SampleConfig& config,
                            std::int64_t stamp, const msg::TrackState& now,
                            const std::vector<msg::TrackState>& history, const EgoTransform& ego) {
  const msg::TrackState local = ego.state(now);
  SampledObject out;
  msg::TrackedObject& o = out.object;
  o.track_id = track.object_id;
  o.object_class = track.object_class;
  o.score = 1.0F;
  o.box = {local.x_m,     local.y_m,      0.5 * track.height_m, track.length_m,
           track.width_m, track.height_m, local.yaw_rad};
  o.vx_mps = local.vx_mps;
  o.vy_mps = local.vy_mps;
  o.history.reserve(history.size());
  for (const msg::TrackState& h : history) o.history.push_back(ego.state(h));
  GroundTruthFuture& f = out.future;
  f.object_id = track.object_id;
  f.object_class = track.object_class;
  f.box = o.box;
  for (std::size_t k = 1; k <= config.future_steps; ++k) {
    const double dt = static_cast<double>(k) * config.future_period_s;
    // covers() checked the span, so every future state exists.
    const msg::TrackState g = ego.state(*state_at(track.states, stamp + to_ns(dt)));
    f.steps.push_back({dt, g.x_m, g.y_m, g.yaw_rad, true});
  }
  return out;
}

PredictionSample make_sample(const WorldRecording& recording, const SampleConfig& config,
                             const msg::Pose3& scene, std::int64_t stamp, SampleSet& counts) {
  const EgoFrame frame = ego_at(recording, config, scene, stamp);
  const EgoTransform ego(frame.pose);
  PredictionSample sample;
  sample.stamp_ns = stamp;
  sample.t_s = static_cast<double>(stamp) * 1e-9;
  sample.ego_id = frame.id;
  sample.ego_pose = frame.pose;
  const std::int64_t from = stamp - to_ns(config.history_length_s);
  const std::int64_t to =
      stamp + to_ns(static_cast<double>(config.future_steps) * config.future_period_s);
  // Two missing ticks in a row make a gap: the object left the data for a while.
  const std::int64_t max_gap = to_ns(1.5 / config.world_rate_hz);
  for (const ObjectTrack& track : recording.objects) {
    if (frame.object_id == track.object_id) continue;
    if (track.states.front().stamp_ns > to || track.states.back().stamp_ns < from) continue;
    const auto now = state_at(track.states, stamp);
    auto history = now && covers(track.states, from, to, max_gap)
                       ? history_at(track, config, stamp, *now)
                       : std::nullopt;
    if (!history) {
      ++counts.excluded_short;
      continue;
    }
    const msg::TrackState local = ego.state(*now);
    if (std::abs(local.x_m) > config.range_x_m || std::abs(local.y_m) > config.range_y_m) {
      ++counts.excluded_out_of_range;
      continue;
    }
    SampledObject s = sample_object(track, config, stamp, *now, *history, ego);
    sample.objects.push_back(std::move(s.object));
    sample.futures.push_back(std::move(s.future));
  }
  return sample;
}

}  // namespace

SampleSet make_samples(const WorldRecording& recording, const SampleConfig& config) {
  SampleSet set;
  set.error = check_config(config);
  if (!set.ok() || recording.tick_stamps_ns.empty()) return set;
  const std::int64_t first = recording.tick_stamps_ns.front();
  const std::int64_t last = recording.tick_stamps_ns.back();
  const std::int64_t horizon =
      to_ns(static_cast<double>(config.future_steps) * config.future_period_s);
  const msg::Pose3 scene = scene_frame(recording);
  const std::int64_t start = first + to_ns(config.history_length_s);
  for (std::size_t n = 0;; ++n) {
    const std::int64_t stamp = start + to_ns(static_cast<double>(n) * config.sample_period_s);
    if (stamp + horizon > last + kToleranceNs) break;
    set.samples.push_back(make_sample(recording, config, scene, stamp, set));
  }
  return set;
}

SampleSet extract_samples(sim::WorldSource& world, double duration_s, const SampleConfig& config,
                          const ProgressCallback& progress) {
  SampleSet set;
  set.error = check_config(config);
  if (!set.ok()) return set;
  RecordingResult run = record_world(world, duration_s, config.world_rate_hz, progress);
  if (!run.ok()) {
    set.error = std::move(run.error);
    return set;
  }
  return make_samples(run.recording, config);
}

sim::ScenarioConfig replay_scenario(sim::WorldKind kind, const std::string& path,
                                    const std::string& scene) {
  sim::ScenarioConfig config;
  const std::filesystem::path file(path);
  config.name = file.filename().string();
  config.description = "replay of " + path;
  config.world = kind;
  // Absolute, so make_world's "relative to the scenario file" rule cannot apply twice.
  config.replay.path = std::filesystem::absolute(file).lexically_normal().string();
  config.replay.scene = scene;
  return config;
}

std::vector<std::string> tracks_csv_scenes(const std::string& path, std::string* error) {
  const auto csv = io::read_tracks_csv_file(path);
  if (!csv.ok()) {
    if (error != nullptr) *error = csv.error;
    return {};
  }
  std::vector<std::string> scenes;
  std::unordered_set<std::string> seen;
  for (const io::TrackRow& row : csv.value->rows) {
    if (seen.insert(row.scene_id).second) scenes.push_back(row.scene_id);
  }
  if (scenes.empty() && error != nullptr) *error = path + ": no rows (no scenes to replay)";
  return scenes;
}

}  // namespace cooperrisk::eval
