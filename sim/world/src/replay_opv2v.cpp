// OPV2V / V2X-Real / V2XPnP scenario -> one ground-truth frame per stem -> open-loop replay.
#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "cooperrisk/io/opv2v.hpp"
#include "cooperrisk/sim/replay_source.hpp"
#include "replay_track_source.hpp"

namespace cooperrisk::sim {

std::string opv2v_agent_id(int folder_id) { return std::to_string(folder_id); }

namespace {

constexpr double kPeriodS = io::kOpv2vFramePeriodS;

struct Frame {
  std::vector<msg::GroundTruthObject> objects;  // ascending object_id
  std::vector<AgentState> agents;               // scenario order
};

class Opv2vReplaySource final : public WorldSource {
 public:
  // `shown[k]`: index into `frames` of what time frame k shows, if anything yet.
  Opv2vReplaySource(std::vector<Frame> frames, std::vector<std::optional<std::size_t>> shown)
      : frames_(std::move(frames)), shown_(std::move(shown)) {}

  void advance_to(double t_s) override {
    if (t_s > time_s_) time_s_ = t_s;  // also ignores NaN
  }
  [[nodiscard]] double time_s() const override { return time_s_; }
  [[nodiscard]] std::vector<msg::GroundTruthObject> objects() const override {
    const Frame* f = current();
    return f != nullptr ? f->objects : std::vector<msg::GroundTruthObject>{};
  }
  [[nodiscard]] std::vector<AgentState> agents() const override {
    const Frame* f = current();
    return f != nullptr ? f->agents : std::vector<AgentState>{};
  }
  [[nodiscard]] const map::LaneGraph* lane_graph() const override { return nullptr; }
  bool set_cav_state(const std::string& /*agent_id*/, double /*x_m*/, double /*y_m*/,
                     double /*yaw_rad*/, double /*speed_mps*/) override {
    return false;  // a dataset is replayed as recorded: open loop only
  }
  [[nodiscard]] std::optional<double> end_time_s() const override {
    return static_cast<double>(shown_.size() - 1) * kPeriodS;
  }

 private:
  [[nodiscard]] const Frame* current() const {
    // The tolerance makes 0.3 (= 2.9999999999999996 periods) frame 3.
    const double k = std::floor((time_s_ + detail::kTimeToleranceS) / kPeriodS);
    const auto last = static_cast<double>(shown_.size() - 1);
    const auto& shown = shown_[static_cast<std::size_t>(std::clamp(k, 0.0, last))];
    return shown ? &frames_[*shown] : nullptr;
  }

  std::vector<Frame> frames_;
  std::vector<std::optional<std::size_t>> shown_;
  double time_s_ = 0.0;
};

// Where a CAV appears in the shown frames, to give an unlisted one a speed afterwards.
struct CavVisit {
  std::size_t k = 0;           // time frame
  std::size_t frame = 0;       // index into the built frames
  std::size_t agent_slot = 0;  // index into Frame::agents
  bool listed = false;         // its box (and speed) came from some agent's `vehicles`
};

std::string file_name(const io::Opv2vScenario& scenario, const io::Opv2vFrame& f) {
  return scenario.name + "/" + std::to_string(f.agent_id) + "/" + f.stem + ".yaml";
}

// The first bad vehicle id of `f` as a message, or empty.
std::string bad_object_id(const io::Opv2vScenario& scenario, const io::Opv2vFrame& f) {
  for (const auto& o : f.objects) {
    if (!detail::to_object_id(o.id)) {
      return file_name(scenario, f) + ": vehicles/" + std::to_string(o.id) +
             ": id does not fit an object id [0, 4294967295]";
    }
  }
  return {};
}

msg::GroundTruthObject to_object(const io::Opv2vObject& o) {
  msg::GroundTruthObject g;
  g.object_id = static_cast<std::uint32_t>(o.id);  // checked by bad_object_id
  g.object_class = o.object_class;
  g.box = o.box;
  g.vx_mps = o.speed_mps * std::cos(o.box.yaw_rad);
  g.vy_mps = o.speed_mps * std::sin(o.box.yaw_rad);
  return g;
}

// A CAV nobody lists: a box of the configured size on its pose (speed filled in later).
msg::GroundTruthObject cav_box(const io::Opv2vFrame& f, const Opv2vReplayConfig& config) {
  msg::GroundTruthObject g;
  g.object_id = static_cast<std::uint32_t>(f.agent_id);
  g.object_class = msg::ObjectClass::kCar;
  const msg::Pose3 pose = f.true_ego_pose.value_or(f.lidar_pose);
  g.box = {pose.x_m,
           pose.y_m,
           0.0,
           config.cav_length_m,
           config.cav_width_m,
           config.cav_height_m,
           detail::wrap_angle(pose.yaw_rad)};
  // true_ego_pose is the vehicle origin, on the ground; a roof LiDAR is about at the top.
  g.box.z_m =
      f.true_ego_pose ? pose.z_m + 0.5 * config.cav_height_m : pose.z_m - 0.5 * config.cav_height_m;
  return g;
}

// The frame of one stem from its agent files (all loaded, in folder-id order).
Frame build_frame(const std::vector<io::Opv2vFrame>& files, const Opv2vReplayConfig& config,
                  std::size_t k, std::size_t frame_index,
                  std::map<std::uint32_t, std::vector<CavVisit>>& visits) {
  std::map<std::uint32_t, std::pair<msg::GroundTruthObject, double>> objects;  // with speed
  for (const auto& f : files) {
    for (const auto& o : f.objects) {
      objects.try_emplace(static_cast<std::uint32_t>(o.id), to_object(o), o.speed_mps);
    }
  }
  Frame frame;
  for (const auto& f : files) {
    AgentState& a = frame.agents.emplace_back();
    a.agent_id = opv2v_agent_id(f.agent_id);
    a.kind = f.is_infrastructure ? AgentKind::kRsu : AgentKind::kCav;
    a.pose = f.true_ego_pose.value_or(f.lidar_pose);
    if (f.is_infrastructure) continue;
    a.object_id = static_cast<std::uint32_t>(f.agent_id);
    auto [it, inserted] = objects.try_emplace(a.object_id, cav_box(f, config), 0.0);
    it->second.first.agent_id = a.agent_id;
    a.speed_mps = it->second.second;
    visits[a.object_id].push_back({k, frame_index, frame.agents.size() - 1, !inserted});
  }
  frame.objects.reserve(objects.size());
  for (auto& [id, object] : objects) frame.objects.push_back(std::move(object.first));
  return frame;
}

// Speed of the CAVs no agent lists: displacement to the neighbouring shown frames in which
// the CAV appears (central where both exist), along the box heading.
void fill_unlisted_cav_speeds(const std::map<std::uint32_t, std::vector<CavVisit>>& visits,
                              std::vector<Frame>& frames) {
  for (const auto& entry : visits) {
    // Not a structured binding: clang < 16 cannot capture those in the lambda.
    const std::uint32_t id = entry.first;
    const std::vector<CavVisit>& v = entry.second;
    const auto position = [&](std::size_t j) -> const msg::Pose3& {
      return frames[v[j].frame].agents[v[j].agent_slot].pose;
    };
    for (std::size_t j = 0; j < v.size(); ++j) {
      if (v[j].listed) continue;
      const std::size_t a = j > 0 ? j - 1 : j;
      const std::size_t b = j + 1 < v.size() ? j + 1 : j;
      double speed = 0.0;
      if (a != b) {
        const double dt = static_cast<double>(v[b].k - v[a].k) * kPeriodS;
        speed =
            std::hypot(position(b).x_m - position(a).x_m, position(b).y_m - position(a).y_m) / dt;
      }
      Frame& f = frames[v[j].frame];
      f.agents[v[j].agent_slot].speed_mps = speed;
      auto o = std::lower_bound(
          f.objects.begin(), f.objects.end(), id,
          [](const msg::GroundTruthObject& x, std::uint32_t want) { return x.object_id < want; });
      o->vx_mps = speed * std::cos(o->box.yaw_rad);
      o->vy_mps = speed * std::sin(o->box.yaw_rad);
    }
  }
}

}  // namespace

ReplayResult make_opv2v_replay(const io::Opv2vScenario& scenario, const Opv2vReplayConfig& config) {
  if (!(config.cav_length_m > 0.0) || !(config.cav_width_m > 0.0) || !(config.cav_height_m > 0.0)) {
    return {nullptr, "cav_length_m, cav_width_m, cav_height_m: must be > 0", {}};
  }
  // The frame index: every stem of every agent (six digits, so text order is time order).
  std::map<std::string, std::size_t> files_per_stem;
  for (const auto& agent : scenario.agents) {
    for (const auto& f : agent.frames) ++files_per_stem[f.stem];
  }
  std::vector<std::string> stems;
  std::vector<std::size_t> expected;  // agent files per stem
  for (const auto& [stem, files] : files_per_stem) {
    stems.push_back(stem);
    expected.push_back(files);
  }
  if (stems.empty()) {
    return {nullptr,
            "scenario " + scenario.name + ": no frames (no agent folder has a <stem>.yaml)",
            {}};
  }

  io::Opv2vLoadOptions options;
  options.convention = io::AxisConvention::kRightHanded;
  options.load_point_cloud = false;
  options.speed_unit = config.speed_in_km_per_h ? io::SpeedUnit::kKilometresPerHour
                                                : io::SpeedUnit::kMetresPerSecond;
  options.max_problems = config.max_problems;
  std::vector<std::vector<io::Opv2vFrame>> by_stem(stems.size());
  const io::Opv2vLoadReport loaded =
      io::visit_opv2v_scenario_frames(scenario, options, [&](io::Opv2vFrame&& f) {
        const auto k = std::lower_bound(stems.begin(), stems.end(), f.stem) - stems.begin();
        by_stem[static_cast<std::size_t>(k)].push_back(std::move(f));
      });

  ReplayResult result;
  ReplayLoadReport& report = result.report;
  report.frames = stems.size();
  report.skipped_files = loaded.skipped_frames;
  report.problems = loaded.problems;
  std::vector<Frame> frames;
  std::vector<std::optional<std::size_t>> shown(stems.size());
  std::map<std::uint32_t, std::vector<CavVisit>> visits;
  for (std::size_t k = 0; k < stems.size(); ++k) {
    bool good = by_stem[k].size() == expected[k];
    for (const auto& f : by_stem[k]) {
      if (auto problem = bad_object_id(scenario, f); !problem.empty()) {
        good = false;
        ++report.skipped_files;
        if (report.problems.size() < config.max_problems) report.problems.push_back(problem);
      }
    }
    if (good) {
      frames.push_back(build_frame(by_stem[k], config, k, frames.size(), visits));
      shown[k] = frames.size() - 1;
    } else {
      ++report.skipped_frames;
      if (k > 0) shown[k] = shown[k - 1];
    }
  }
  if (frames.empty()) {
    result.error = "scenario " + scenario.name + ": no frame loaded (" +
                   std::to_string(report.skipped_files) + " agent files skipped" +
                   (report.problems.empty() ? std::string() : "; first: " + report.problems[0]) +
                   ")";
    return result;
  }
  fill_unlisted_cav_speeds(visits, frames);
  result.source = std::make_unique<Opv2vReplaySource>(std::move(frames), std::move(shown));
  return result;
}

}  // namespace cooperrisk::sim
