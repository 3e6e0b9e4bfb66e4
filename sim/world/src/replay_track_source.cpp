// Interpolation of recorded tracks and the WorldSource that replays them (shared by the
// CommonRoad and tracks CSV replays).
#include "replay_track_source.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

namespace cooperrisk::sim {

double replay_box_height_m(msg::ObjectClass c) {
  switch (c) {
    case msg::ObjectClass::kCar:
      return 1.5;
    case msg::ObjectClass::kTruck:
      return 3.5;
    case msg::ObjectClass::kBus:
      return 3.2;
    case msg::ObjectClass::kPedestrian:
      return 1.75;
    case msg::ObjectClass::kCyclist:
      return 1.7;
    case msg::ObjectClass::kMotorcycle:
      return 1.5;
    case msg::ObjectClass::kUnknown:
      break;
  }
  return 1.5;
}

namespace detail {

double wrap_angle(double a) {
  constexpr double kPi = std::numbers::pi;
  if (a >= -kPi && a < kPi) return a;
  double w = std::remainder(a, 2.0 * kPi);  // [-pi, pi]
  if (w >= kPi) w -= 2.0 * kPi;
  return w;
}

std::optional<TrackSample> state_at(const ReplayTrack& track, double t_s) {
  const auto& s = track.samples;
  if (s.empty() || !(t_s >= s.front().t_s - kTimeToleranceS) ||
      !(t_s <= s.back().t_s + kTimeToleranceS)) {
    return std::nullopt;
  }
  // The last sample at or before t (within the tolerance); equal times: the later one.
  auto after = std::upper_bound(s.begin(), s.end(), t_s + kTimeToleranceS,
                                [](double t, const TrackSample& x) { return t < x.t_s; });
  const std::size_t i = after == s.begin() ? 0 : static_cast<std::size_t>(after - s.begin()) - 1;
  TrackSample out = s[i];
  out.t_s = t_s;
  if (i + 1 == s.size() || std::abs(t_s - s[i].t_s) <= kTimeToleranceS) {
    // A recorded instant is returned as recorded, not as a + 0 * (b - a).
    out.yaw_rad = wrap_angle(out.yaw_rad);
    return out;
  }
  // Here t > t_i + tolerance and t_{i+1} > t + tolerance, so the division is safe and
  // alpha lies in (0, 1).
  const TrackSample& b = s[i + 1];
  const double alpha = (t_s - s[i].t_s) / (b.t_s - s[i].t_s);
  out.x_m = s[i].x_m + alpha * (b.x_m - s[i].x_m);
  out.y_m = s[i].y_m + alpha * (b.y_m - s[i].y_m);
  out.speed_mps = s[i].speed_mps + alpha * (b.speed_mps - s[i].speed_mps);
  out.yaw_rad = wrap_angle(s[i].yaw_rad + alpha * wrap_angle(b.yaw_rad - s[i].yaw_rad));
  return out;
}

std::optional<std::uint32_t> to_object_id(std::int64_t id) {
  if (id < 0 || id > static_cast<std::int64_t>(std::numeric_limits<std::uint32_t>::max())) {
    return std::nullopt;
  }
  return static_cast<std::uint32_t>(id);
}

namespace {

msg::GroundTruthObject to_object(const ReplayTrack& track, const TrackSample& state) {
  msg::GroundTruthObject o;
  o.object_id = track.object_id;
  o.object_class = track.object_class;
  o.box.length_m = track.length_m;
  o.box.width_m = track.width_m;
  o.box.height_m = replay_box_height_m(track.object_class);
  o.box.x_m = state.x_m;
  o.box.y_m = state.y_m;
  o.box.z_m = 0.5 * o.box.height_m;
  o.box.yaw_rad = state.yaw_rad;
  o.vx_mps = state.speed_mps * std::cos(state.yaw_rad);
  o.vy_mps = state.speed_mps * std::sin(state.yaw_rad);
  return o;
}

struct ReplayAgent {
  std::string id;
  AgentKind kind = AgentKind::kCav;
  /// CAV: index of its track.
  std::size_t track = 0;
  /// RSU: the mast foot.
  msg::Pose3 rsu_pose;
  /// CAV in closed loop: the last state set_cav_state gave.
  std::optional<TrackSample> commanded;
};

class TrackReplaySource final : public WorldSource {
 public:
  // `tracks` sorted by object_id; `agent_of_track[i]` is the index of the CAV that is
  // track i, if any.
  TrackReplaySource(std::vector<ReplayTrack> tracks, std::optional<map::LaneGraph> lane_graph,
                    std::vector<ReplayAgent> agents,
                    std::vector<std::optional<std::size_t>> agent_of_track)
      : tracks_(std::move(tracks)),
        lane_graph_(std::move(lane_graph)),
        agents_(std::move(agents)),
        agent_of_track_(std::move(agent_of_track)) {
    for (const auto& t : tracks_) end_time_s_ = std::max(end_time_s_, t.samples.back().t_s);
  }

  void advance_to(double t_s) override {
    if (t_s > time_s_) time_s_ = t_s;  // also ignores NaN
  }
  [[nodiscard]] double time_s() const override { return time_s_; }

  [[nodiscard]] std::vector<msg::GroundTruthObject> objects() const override {
    std::vector<msg::GroundTruthObject> out;
    for (std::size_t i = 0; i < tracks_.size(); ++i) {
      const auto state = state_of_track(i);
      if (!state) continue;
      out.push_back(to_object(tracks_[i], *state));
      if (agent_of_track_[i]) out.back().agent_id = agents_[*agent_of_track_[i]].id;
    }
    return out;
  }

  [[nodiscard]] std::vector<AgentState> agents() const override {
    std::vector<AgentState> out;
    for (const auto& a : agents_) {
      AgentState s;
      s.agent_id = a.id;
      s.kind = a.kind;
      if (a.kind == AgentKind::kRsu) {
        s.pose = a.rsu_pose;
      } else {
        const auto state = state_of_track(a.track);
        if (!state) continue;  // not (yet, or any more) in the recording
        s.pose.x_m = state->x_m;
        s.pose.y_m = state->y_m;
        s.pose.yaw_rad = state->yaw_rad;
        s.speed_mps = state->speed_mps;
        s.object_id = tracks_[a.track].object_id;
      }
      out.push_back(std::move(s));
    }
    return out;
  }

  [[nodiscard]] const map::LaneGraph* lane_graph() const override {
    return lane_graph_ ? &*lane_graph_ : nullptr;
  }

  bool set_cav_state(const std::string& agent_id, double x_m, double y_m, double yaw_rad,
                     double speed_mps) override {
    if (!std::isfinite(x_m) || !std::isfinite(y_m) || !std::isfinite(yaw_rad) ||
        !std::isfinite(speed_mps)) {
      return false;
    }
    for (auto& a : agents_) {
      if (a.id != agent_id) continue;
      if (a.kind != AgentKind::kCav) return false;
      a.commanded = TrackSample{time_s_, x_m, y_m, wrap_angle(yaw_rad), speed_mps};
      return true;
    }
    return false;
  }

  [[nodiscard]] std::optional<double> end_time_s() const override { return end_time_s_; }

 private:
  // A closed-loop CAV's commanded state (present from then on), else the recording's.
  [[nodiscard]] std::optional<TrackSample> state_of_track(std::size_t i) const {
    if (agent_of_track_[i]) {
      const auto& commanded = agents_[*agent_of_track_[i]].commanded;
      if (commanded) return commanded;
    }
    return state_at(tracks_[i], time_s_);
  }

  std::vector<ReplayTrack> tracks_;
  std::optional<map::LaneGraph> lane_graph_;
  std::vector<ReplayAgent> agents_;
  std::vector<std::optional<std::size_t>> agent_of_track_;
  double time_s_ = 0.0;
  double end_time_s_ = 0.0;
};

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

// Checks agents[i] and adds it; an error message naming the field, or empty.
std::string add_agent(const std::vector<ReplayAgentConfig>& configs, std::size_t i,
                      const std::vector<ReplayTrack>& tracks, const TrackNaming& naming,
                      std::vector<ReplayAgent>& agents,
                      std::vector<std::optional<std::size_t>>& agent_of_track) {
  const ReplayAgentConfig& c = configs[i];
  const std::string at = "agents[" + std::to_string(i) + "]";
  if (c.id.empty()) return at + ".id: empty (every agent needs an id)";
  for (std::size_t j = 0; j < i; ++j) {
    if (configs[j].id == c.id) {
      return at + ".id: duplicate agent id " + quoted(c.id) + " (also agents[" + std::to_string(j) +
             "])";
    }
  }
  ReplayAgent agent;
  agent.id = c.id;
  if (c.kind == AgentKind::kRsu) {
    if (c.take_over_obstacle_id) {
      return at + ".take_over_obstacle_id: only a cav takes over a recorded " + naming.noun + " (" +
             quoted(c.id) + " is an rsu)";
    }
    if (!std::isfinite(c.x_m) || !std::isfinite(c.y_m) || !std::isfinite(c.yaw_rad)) {
      return at + ": rsu " + quoted(c.id) + " has a non-finite x_m, y_m or yaw_rad";
    }
    agent.kind = AgentKind::kRsu;
    agent.rsu_pose.x_m = c.x_m;
    agent.rsu_pose.y_m = c.y_m;
    agent.rsu_pose.yaw_rad = wrap_angle(c.yaw_rad);
    agent.rsu_pose.z_m = c.mast_height_m;
    agents.push_back(std::move(agent));
    return {};
  }
  if (!c.take_over_obstacle_id) {
    return at + ".take_over_obstacle_id: cav " + quoted(c.id) + " needs the id of a recorded " +
           naming.noun + " to take over";
  }
  const std::int64_t wanted = *c.take_over_obstacle_id;
  const auto id = to_object_id(wanted);
  const auto it = std::find_if(tracks.begin(), tracks.end(),
                               [&](const ReplayTrack& t) { return id && t.object_id == *id; });
  if (it == tracks.end()) {
    return at + ".take_over_obstacle_id: no " + naming.noun + " " + std::to_string(wanted) +
           " in " + naming.container;
  }
  const auto track = static_cast<std::size_t>(it - tracks.begin());
  if (agent_of_track[track]) {
    return at + ".take_over_obstacle_id: " + naming.noun + " " + std::to_string(wanted) +
           " is already taken over by agents[" + std::to_string(*agent_of_track[track]) + "] (" +
           quoted(agents[*agent_of_track[track]].id) + ")";
  }
  agent.kind = AgentKind::kCav;
  agent.track = track;
  agent_of_track[track] = agents.size();
  agents.push_back(std::move(agent));
  return {};
}

}  // namespace

ReplayResult make_track_replay(std::vector<ReplayTrack> tracks,
                               std::optional<map::LaneGraph> lane_graph,
                               const std::vector<ReplayAgentConfig>& agents,
                               const TrackNaming& naming) {
  std::sort(tracks.begin(), tracks.end(),
            [](const ReplayTrack& a, const ReplayTrack& b) { return a.object_id < b.object_id; });
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    if (tracks[i].samples.empty()) {
      return {nullptr, naming.noun + " " + std::to_string(tracks[i].object_id) + ": no states", {}};
    }
    if (i > 0 && tracks[i].object_id == tracks[i - 1].object_id) {
      return {nullptr,
              naming.noun + " " + std::to_string(tracks[i].object_id) + ": duplicate id in " +
                  naming.container,
              {}};
    }
  }
  std::vector<ReplayAgent> replay_agents;
  std::vector<std::optional<std::size_t>> agent_of_track(tracks.size());
  for (std::size_t i = 0; i < agents.size(); ++i) {
    if (auto error = add_agent(agents, i, tracks, naming, replay_agents, agent_of_track);
        !error.empty()) {
      return {nullptr, std::move(error), {}};
    }
  }
  return {std::make_unique<TrackReplaySource>(std::move(tracks), std::move(lane_graph),
                                              std::move(replay_agents), std::move(agent_of_track)),
          {},
          {}};
}

}  // namespace detail
}  // namespace cooperrisk::sim
