#include "cooperrisk/fusion/fusion_node.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cooperrisk/geometry/transform.hpp"
#include "cooperrisk/sim/world_node.hpp"

namespace cooperrisk::fusion {
namespace {

// The level ego frame under a sensor: its horizontal position and heading, z = 0.
msg::Pose3 level_frame_under(const msg::Pose3& sensor_pose) {
  return {sensor_pose.x_m, sensor_pose.y_m, 0.0, 0.0, 0.0, sensor_pose.yaw_rad};
}

// (x, y) of a world vector in a frame turned by `yaw` [rad].
std::pair<double, double> rotate_into(double x, double y, double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {c * x + s * y, -s * x + c * y};
}

std::optional<std::uint64_t> counter(const msg::Status& status, std::string_view name) {
  for (const msg::Counter& c : status.counters) {
    if (c.name == name) return c.value;
  }
  return std::nullopt;
}

std::string mode_name(PerceptionMode mode) {
  for (const auto& [value, name] : enum_names(mode)) {
    if (value == mode) return std::string(name);
  }
  return "unknown";
}

bool in_range(const EvaluationRange& r, const msg::Box3& b) {
  return b.x_m >= r.min_x_m && b.x_m <= r.max_x_m && b.y_m >= r.min_y_m && b.y_m <= r.max_y_m;
}

// The agents' frame streams: transient-local (their newest frame reaches us even when
// our reader matched after it was published) and room for a burst of every agent.
bus::QoS frame_qos() { return bus::QoS::latched(8); }

// The views: the newest one per ego is kept for late joiners (transient-local), so a risk
// service whose reader matched after the view was published (DDS discovery at start-up)
// still gets it instead of waiting for the next tick.
bus::QoS views_qos() { return bus::QoS::latched(1); }

std::string prefixed(std::string_view prefix, const std::optional<std::string>& error) {
  return std::string(prefix) + "." + *error;
}

}  // namespace

std::optional<std::string> validate(const FusionNodeConfig& config) {
  if (config.node_name.empty()) return "node_name: must not be empty";
  if (config.fused_objects_topic.empty()) return "fused_objects_topic: must not be empty";
  if (config.fused_detections_topic.empty()) return "fused_detections_topic: must not be empty";
  if (!(config.wait_timeout_s > 0.0) || !std::isfinite(config.wait_timeout_s)) {
    return "wait_timeout_s = " + std::to_string(config.wait_timeout_s) +
           ", expected a finite number > 0";
  }
  if (!(config.clock_slack_s >= 0.0 && config.clock_slack_s <= 10.0)) {
    return "clock_slack_s = " + std::to_string(config.clock_slack_s) + ", expected in [0, 10] s";
  }
  if (auto e = validate(config.fusion)) return prefixed("fusion", e);
  if (auto e = validate(config.gate)) return prefixed("gate", e);
  if (auto e = validate(config.tracker)) return prefixed("tracker", e);
  if (auto e = validate(config.plausibility)) return e;  // already "plausibility.<key>"
  return std::nullopt;
}

msg::Box3 to_ego_frame(const msg::Box3& world_box, const msg::Pose3& frame_pose) {
  return geometry::box_to_child(world_box, geometry::to_transform(frame_pose));
}

msg::TrackedObject to_tracked_object(const Track& track, const msg::Pose3& ego_pose) {
  msg::TrackedObject o;
  o.track_id = track.id;
  o.object_class = track.object_class;
  o.score = track.score;
  o.box = to_ego_frame(track.box, ego_pose);
  const double yaw = ego_pose.yaw_rad;
  std::tie(o.vx_mps, o.vy_mps) = rotate_into(track.vx_mps, track.vy_mps, yaw);
  std::tie(o.ax_mps2, o.ay_mps2) = rotate_into(track.ax_mps2, track.ay_mps2, yaw);
  o.yaw_rate_radps = track.yaw_rate_radps;
  // C' = R C R^T with R = blockdiag(r, r), r the 2x2 rotation into the ego frame.
  const double c = std::cos(yaw), s = std::sin(yaw);
  const std::array<double, 16> r{c, s, 0, 0, -s, c, 0, 0, 0, 0, c, s, 0, 0, -s, c};
  std::array<double, 16> rc{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) rc[i * 4 + j] += r[i * 4 + k] * track.covariance[k * 4 + j];
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      double v = 0.0;
      for (int k = 0; k < 4; ++k) v += rc[i * 4 + k] * r[j * 4 + k];
      o.covariance[i * 4 + j] = v;
    }
  const geometry::Transform3 ego_t = geometry::to_transform(ego_pose);
  o.history.reserve(track.history.size());
  for (const msg::TrackState& w : track.history) {
    const geometry::Vec3 p = ego_t.apply_inverse({w.x_m, w.y_m, 0.0});
    msg::TrackState e{w.stamp_ns, p.x, p.y, wrap_angle(w.yaw_rad - yaw), 0.0, 0.0};
    std::tie(e.vx_mps, e.vy_mps) = rotate_into(w.vx_mps, w.vy_mps, yaw);
    o.history.push_back(e);
  }
  return o;
}

FusionNode::FusionNode(bus::Bus& bus, const FusionNodeConfig& config,
                       std::vector<geometry::Polygon> view_blockers)
    : bus_(bus),
      config_(config),
      shared_gate_(
          (validate(config) ? throw std::invalid_argument(*validate(config)) : 0, config.gate)),
      ego_gate_(config.gate),
      view_blockers_(std::move(view_blockers)),
      objects_pub_(bus.advertise<msg::FusedObjects>(config.fused_objects_topic, views_qos())),
      detections_pub_(
          bus.advertise<msg::DetectionFrame>(config.fused_detections_topic, bus::QoS::reliable())),
      status_pub_(bus.advertise<msg::Status>("v2x/status", bus::QoS::reliable())),
      info_sub_(
          bus.subscribe<msg::AgentInfo>("v2x/agent_info",
                                        bus::QoS::latched().in_partition(bus::kAnyPartition),
                                        [this](const msg::AgentInfo& info, const bus::SampleInfo&) {
                                          shared_gate_.on_agent_info(info, now_ns_);
                                          ego_gate_.on_agent_info(info, now_ns_);
                                        })),
      shared_sub_(bus.subscribe<msg::DetectionFrame>(
          "v2x/detections", frame_qos().in_partition(bus::kAnyPartition),
          [this](const msg::DetectionFrame& f, const bus::SampleInfo&) { on_frame(f, false); })),
      ego_sub_(bus.subscribe<msg::DetectionFrame>(
          "v2x/ego_detections", frame_qos().in_partition(bus::kAnyPartition),
          [this](const msg::DetectionFrame& f, const bus::SampleInfo&) { on_frame(f, true); })),
      truth_sub_(bus.subscribe<msg::GroundTruth>(
          "v2x/ground_truth", bus::QoS::reliable(),
          [this](const msg::GroundTruth& g, const bus::SampleInfo&) { on_ground_truth(g); })),
      status_sub_(bus.subscribe<msg::Status>(
          "v2x/status", bus::QoS::reliable(),
          [this](const msg::Status& s, const bus::SampleInfo&) { on_status(s); })) {}

std::int64_t FusionNode::arrival_now_ns() const {
  return now_ns_ + static_cast<std::int64_t>(std::llround(config_.clock_slack_s * 1e9));
}

const Tracker* FusionNode::tracker(std::string_view ego_id) const {
  const auto it = views_.find(ego_id);
  return it == views_.end() || !it->second.tracker ? nullptr : &*it->second.tracker;
}

FusionNode::EgoView& FusionNode::view_of(const std::string& ego_id) {
  EgoView& view = views_[ego_id];
  if (!view.tracker && config_.mode != PerceptionMode::kGroundTruth) {
    view.tracker.emplace(config_.tracker);
  }
  return view;
}

void FusionNode::on_frame(const msg::DetectionFrame& frame, bool ego_stream) {
  ++counters_.frames_received;
  std::uint64_t& newest = (ego_stream ? ego_received_ : shared_received_)[frame.agent_id];
  newest = std::max(newest, std::uint64_t{frame.sequence_number} + 1);
  const FrameVerdict verdict =
      (ego_stream ? ego_gate_ : shared_gate_).on_frame(frame, arrival_now_ns());
  if (!verdict.accepted()) ++counters_.frames_rejected;
  if (!verdict.problem.empty() && tick_problem_.empty()) tick_problem_ = verdict.problem;
  fuse_pending_if_ready();
}

void FusionNode::on_status(const msg::Status& status) {
  if (status.node_name == config_.node_name) return;
  const auto tick = sim::reported_tick(status);
  if (!tick) return;
  AgentReport& r = reports_[status.node_name];
  r.tick = std::max(r.tick, *tick);
  r.last_shared_sequence =
      std::max(r.last_shared_sequence, counter(status, "last_shared_sequence").value_or(0));
  r.last_ego_sequence =
      std::max(r.last_ego_sequence, counter(status, "last_ego_sequence").value_or(0));
  fuse_pending_if_ready();
}

void FusionNode::on_ground_truth(const msg::GroundTruth& truth) {
  if (last_tick_ && truth.frame <= *last_tick_) {
    status_pub_.publish(last_status_);  // a re-sent tick: answer the lock-step again
    return;
  }
  if (pending_ && truth.frame <= pending_->frame) return;  // re-sent while we wait
  if (pending_) {  // a newer tick overtook the one we waited for: fuse that one now
    ++counters_.wait_timeouts;
    fuse_tick(*pending_);
  }
  now_ns_ = std::max(now_ns_, truth.stamp_ns);
  pending_ = truth;
  pending_since_ = std::chrono::steady_clock::now();
  fuse_pending_if_ready();
}

bool FusionNode::awaited_reports_in(std::uint64_t tick) const {
  for (const std::string& agent : config_.wait_for) {
    const auto r = reports_.find(agent);
    if (r == reports_.end() || r->second.tick < tick) return false;
    const auto shared = shared_received_.find(agent);
    const auto ego = ego_received_.find(agent);
    const std::uint64_t got_shared = shared == shared_received_.end() ? 0 : shared->second;
    const std::uint64_t got_ego = ego == ego_received_.end() ? 0 : ego->second;
    if (got_shared < r->second.last_shared_sequence || got_ego < r->second.last_ego_sequence)
      return false;
  }
  return true;
}

void FusionNode::fuse_pending_if_ready() {
  if (pending_ && awaited_reports_in(pending_->frame)) {
    const msg::GroundTruth truth = std::move(*pending_);
    pending_.reset();
    fuse_tick(truth);
  }
}

void FusionNode::poll() {
  if (!pending_) return;
  const auto waited = std::chrono::steady_clock::now() - pending_since_;
  if (waited < std::chrono::duration<double>(config_.wait_timeout_s)) return;
  ++counters_.wait_timeouts;
  const msg::GroundTruth truth = std::move(*pending_);
  pending_.reset();
  fuse_tick(truth);
}

std::vector<std::string> FusionNode::egos_of(const msg::GroundTruth& truth) const {
  if (!config_.egos.empty()) return config_.egos;
  std::vector<std::string> egos;
  if (config_.mode == PerceptionMode::kGroundTruth) {
    for (const msg::GroundTruthObject& o : truth.objects) {
      if (!o.agent_id.empty()) egos.push_back(o.agent_id);
    }
    std::sort(egos.begin(), egos.end());
  } else {
    // Every agent that has sent its own clean frames (the gate also knows the roadside
    // units, from their AgentInfo).
    for (const AgentGateStatus* a : ego_gate_.agents()) {
      if (a->counters.frames_received > 0) egos.push_back(a->agent_id);
    }
  }
  return egos;
}

void FusionNode::fuse_tick(const msg::GroundTruth& truth) {
  const auto started = std::chrono::steady_clock::now();
  ++counters_.ticks;
  last_tick_ = truth.frame;
  if (config_.mode == PerceptionMode::kV2x) check_shared_frames();
  for (const std::string& ego_id : egos_of(truth)) {
    EgoView& view = view_of(ego_id);
    const bool published = config_.mode == PerceptionMode::kGroundTruth
                               ? fuse_truth_view(ego_id, truth, view)
                               : fuse_detected_view(ego_id, truth, view);
    if (published) {
      ++view.views;
      ++counters_.views;
    } else {
      ++counters_.ego_frame_missing;
    }
  }
  const double fuse_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  publish_status(truth.stamp_ns, truth.frame, fuse_s);
}

bool FusionNode::fuse_detected_view(const std::string& ego_id, const msg::GroundTruth& truth,
                                    EgoView& view) {
  const std::int64_t tick_ns = truth.stamp_ns;
  std::vector<SourceFrame> sources;
  for (SourceFrame& own : ego_gate_.active_frames(now_ns_)) {
    if (own.agent_id != ego_id) continue;
    own.ego_own = true;
    sources.push_back(std::move(own));
  }
  if (sources.empty()) return false;  // no fresh own frame: no pose to fuse around
  const msg::Pose3 ego_pose = level_frame_under(sources.front().sensor_pose);
  if (config_.mode == PerceptionMode::kV2x) {
    for (SourceFrame& other : shared_gate_.active_frames(now_ns_)) {
      // The ego's own shared stream is a delayed, noisy copy of its clean frame.
      if (other.agent_id == ego_id) continue;
      if (const auto it = implausible_.find(other.agent_id); it != implausible_.end()) {
        for (std::size_t i = 0; i < other.detections.size() && i < it->second.size(); ++i) {
          if (it->second[i]) {
            other.detections[i].score *= static_cast<float>(config_.plausibility.flagged_score_factor);
          }
        }
      }
      sources.push_back(std::move(other));
    }
  }
  Tracker& tracker = *view.tracker;
  const MotionLookup lookup = [&tracker](const msg::Box3& box,
                                         std::int64_t stamp_ns) -> std::optional<Velocity2> {
    const std::optional<TrackVelocity> v = tracker.velocity_at(box, stamp_ns);
    if (!v) return std::nullopt;
    return Velocity2{v->vx_mps, v->vy_mps};
  };
  const FusionResult fused = fuse(config_.fusion, ego_pose, sources, tick_ns, lookup);

  std::vector<TrackInput> inputs;
  inputs.reserve(fused.detections.size());
  msg::DetectionFrame out_detections;
  out_detections.agent_id = ego_id;
  out_detections.sequence_number = static_cast<std::uint32_t>(truth.frame);
  out_detections.capture_stamp_ns = sources.front().capture_stamp_ns;
  out_detections.publish_stamp_ns = tick_ns;
  out_detections.sensor_pose = ego_pose;
  for (const FusedDetection& d : fused.detections) {
    const bool own_velocity = d.velocity_source == VelocitySource::kOwn && d.velocity_world;
    inputs.push_back({d.object_class, d.score, d.box_world, own_velocity,
                      own_velocity ? d.velocity_world->vx_mps : 0.0,
                      own_velocity ? d.velocity_world->vy_mps : 0.0});
    msg::Detection e{d.object_class, d.score, d.box_ego, false, 0.0, 0.0};
    if (d.velocity_world) {
      e.has_velocity = true;
      std::tie(e.vx_mps, e.vy_mps) =
          rotate_into(d.velocity_world->vx_mps, d.velocity_world->vy_mps, ego_pose.yaw_rad);
    }
    out_detections.detections.push_back(e);
    out_detections.capture_stamp_ns = std::min(out_detections.capture_stamp_ns, d.capture_stamp_ns);
  }
  tracker.update(tick_ns, inputs);

  msg::FusedObjects view_msg;
  view_msg.ego_id = ego_id;
  view_msg.stamp_ns = tick_ns;
  view_msg.capture_stamp_ns = out_detections.capture_stamp_ns;
  view_msg.ego_pose = ego_pose;
  view_msg.perception_mode = mode_name(config_.mode);
  view_msg.agents_fused = static_cast<std::uint32_t>(fused.counts.agents_used);
  for (const Track& t : tracker.confirmed_tracks()) {
    view_msg.objects.push_back(to_tracked_object(t, ego_pose));
  }
  detections_pub_.publish(out_detections);
  objects_pub_.publish(view_msg);
  return true;
}

bool FusionNode::fuse_truth_view(const std::string& ego_id, const msg::GroundTruth& truth,
                                 EgoView& view) {
  const msg::GroundTruthObject* ego = nullptr;
  for (const msg::GroundTruthObject& o : truth.objects) {
    if (o.agent_id == ego_id) ego = &o;
  }
  if (ego == nullptr) return false;
  const msg::Pose3 ego_pose{ego->box.x_m, ego->box.y_m, 0.0, 0.0, 0.0, ego->box.yaw_rad};
  msg::FusedObjects view_msg;
  view_msg.ego_id = ego_id;
  view_msg.stamp_ns = truth.stamp_ns;
  view_msg.capture_stamp_ns = truth.stamp_ns;
  view_msg.ego_pose = ego_pose;
  view_msg.perception_mode = mode_name(config_.mode);
  view_msg.agents_fused = 0;
  const TrackerConfig& h = config_.tracker;
  std::map<std::uint32_t, StateHistory> alive;
  for (const msg::GroundTruthObject& o : truth.objects) {
    if (&o == ego) continue;
    auto it = view.truth_histories.find(o.object_id);
    StateHistory history =
        it != view.truth_histories.end()
            ? std::move(it->second)
            : StateHistory(h.history_period_s, h.history_length_s, h.history_tolerance_s);
    history.record({truth.stamp_ns, o.box.x_m, o.box.y_m, o.box.yaw_rad, o.vx_mps, o.vy_mps});
    const msg::Box3 local = to_ego_frame(o.box, ego_pose);
    if (in_range(config_.fusion.evaluation_range, local)) {
      Track t;
      t.id = o.object_id;
      t.object_class = o.object_class;
      t.score = 1.0F;
      t.confirmed = true;
      t.stamp_ns = truth.stamp_ns;
      t.box = o.box;
      t.vx_mps = o.vx_mps;
      t.vy_mps = o.vy_mps;
      t.history = history.sample(truth.stamp_ns);
      view_msg.objects.push_back(to_tracked_object(t, ego_pose));
    }
    alive.emplace(o.object_id, std::move(history));
  }
  view.truth_histories = std::move(alive);  // objects that left the world are forgotten
  objects_pub_.publish(view_msg);
  return true;
}

void FusionNode::check_shared_frames() {
  implausible_.clear();
  if (!config_.plausibility.enabled) return;
  const std::vector<SourceFrame> frames = shared_gate_.active_frames(now_ns_);
  std::map<std::string_view, double> ranges;
  for (const AgentGateStatus* a : shared_gate_.agents()) {
    if (a->sensor_range_m) ranges[a->agent_id] = *a->sensor_range_m;
  }
  std::vector<PlausibilitySource> sources;
  for (const SourceFrame& f : frames) {
    const auto range = ranges.find(f.agent_id);
    // Without a sensor range (no AgentInfo yet) the agent is no witness (range 0).
    sources.push_back({&f, range == ranges.end() ? 0.0 : range->second});
  }
  const PlausibilityVerdict verdict =
      check_plausibility(config_.plausibility, sources, view_blockers_);
  counters_.plausibility_witnessed += verdict.witnessed;
  counters_.plausibility_flagged += verdict.flagged_count;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const auto flagged = static_cast<std::uint64_t>(
        std::count(verdict.flagged[i].begin(), verdict.flagged[i].end(), true));
    if (flagged == 0) continue;
    flagged_by_agent_[frames[i].agent_id] += flagged;
    implausible_[frames[i].agent_id] = verdict.flagged[i];
  }
}

std::vector<geometry::Polygon> view_blockers_of(const std::vector<map::Occluder>& occluders) {
  std::vector<geometry::Polygon> blockers;
  for (const map::Occluder& o : occluders) {
    geometry::Polygon p;
    for (const map::Point2& v : o.polygon) p.push_back({v.x_m, v.y_m});
    blockers.push_back(std::move(p));
  }
  return blockers;
}

void FusionNode::publish_status(std::int64_t stamp_ns, std::uint64_t tick, double fuse_s) {
  msg::Status s;
  s.node_name = config_.node_name;
  s.stamp_ns = stamp_ns;
  s.health = tick_problem_.empty() ? msg::Health::kOk : msg::Health::kDegraded;
  s.detail = std::move(tick_problem_);
  tick_problem_.clear();
  s.latencies = {{"fuse_and_track", fuse_s}};
  s.counters = {{"ticks", counters_.ticks},
                {"views", counters_.views},
                {"wait_timeouts", counters_.wait_timeouts},
                {"ego_frame_missing", counters_.ego_frame_missing},
                {"frames_received", counters_.frames_received},
                {"frames_rejected", counters_.frames_rejected},
                {"plausibility.witnessed", counters_.plausibility_witnessed},
                {"plausibility.flagged", counters_.plausibility_flagged}};
  for (const auto& [agent, flagged] : flagged_by_agent_) {
    s.counters.push_back({"plausibility.flagged." + agent, flagged});
  }
  // Samples the bus's validation dropped before they reached us (malformed or
  // non-finite: the agent is not known, so they are counted per topic).
  s.counters.push_back({"bus_rejected.v2x/detections", shared_sub_.status().rejected});
  s.counters.push_back({"bus_rejected.v2x/ego_detections", ego_sub_.status().rejected});
  s.counters.push_back({"bus_rejected.v2x/agent_info", info_sub_.status().rejected});
  // Agents whose shared frames fusion takes now (silent longer than agent_timeout_s: out).
  s.counters.push_back({"shared.agents_active", shared_gate_.active_frames(now_ns_).size()});
  for (const auto& [gate, stream] :
       {std::pair{&shared_gate_, "shared"}, std::pair{&ego_gate_, "ego"}}) {
    for (const AgentGateStatus* a : gate->agents()) {
      const std::string prefix = std::string(stream) + "." + a->agent_id + ".";
      a->counters.for_each([&](std::string_view name, std::uint64_t value) {
        if (value != 0) s.counters.push_back({prefix + std::string(name), value});
      });
    }
  }
  for (const auto& [ego_id, view] : views_) {
    if (view.tracker) s.counters.push_back({"ego." + ego_id + ".tracks", view.tracker->size()});
  }
  sim::report_tick(s, tick);
  status_pub_.publish(s);
  last_status_ = std::move(s);
}

}  // namespace cooperrisk::fusion
