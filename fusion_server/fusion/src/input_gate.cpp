#include "cooperrisk/fusion/input_gate.hpp"

#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "cooperrisk/geometry/transform.hpp"

namespace cooperrisk::fusion {
namespace {

constexpr double kNsPerS = 1e9;

// b - a [s] for any two stamps: the difference is formed in unsigned arithmetic,
// where it cannot overflow, and only its magnitude goes through a double.
double seconds_from(std::int64_t a_ns, std::int64_t b_ns) {
  const auto ua = static_cast<std::uint64_t>(a_ns);
  const auto ub = static_cast<std::uint64_t>(b_ns);
  return b_ns >= a_ns ? static_cast<double>(ub - ua) / kNsPerS
                      : -static_cast<double>(ua - ub) / kNsPerS;
}

bool finite_pose(const msg::Pose3& p) {
  return std::isfinite(p.x_m) && std::isfinite(p.y_m) && std::isfinite(p.z_m) &&
         std::isfinite(p.roll_rad) && std::isfinite(p.pitch_rad) && std::isfinite(p.yaw_rad);
}

std::string frame_prefix(const msg::DetectionFrame& f) {
  std::ostringstream s;
  s << "agent " << f.agent_id << " frame " << f.sequence_number << ": ";
  return s.str();
}

// A detection's first problem: the counter it belongs to and "field = value, expected
// ..." (without the agent/frame prefix).
struct DetectionProblem {
  std::uint64_t GateCounters::*counter;
  std::string what;
};

template <class T>
DetectionProblem problem(std::uint64_t GateCounters::*counter, const char* field, T value,
                         const std::string& expected) {
  std::ostringstream s;
  s << field << " = " << value << ", expected " << expected;
  return {counter, s.str()};
}

std::optional<DetectionProblem> first_nonfinite(const msg::Detection& d) {
  const std::array<std::pair<const char*, double>, 10> fields{
      {{"box.x_m", d.box.x_m},
       {"box.y_m", d.box.y_m},
       {"box.z_m", d.box.z_m},
       {"box.length_m", d.box.length_m},
       {"box.width_m", d.box.width_m},
       {"box.height_m", d.box.height_m},
       {"box.yaw_rad", d.box.yaw_rad},
       {"score", static_cast<double>(d.score)},
       {"vx_mps", d.vx_mps},
       {"vy_mps", d.vy_mps}}};
  for (const auto& [name, value] : fields) {
    if (!std::isfinite(value)) {
      return problem(&GateCounters::detections_rejected_nonfinite, name, value, "a finite number");
    }
  }
  return std::nullopt;
}

std::string size_range(const InputGateConfig& c) {
  std::ostringstream s;
  s << "in [" << c.min_size_m << ", " << c.max_size_m << "] m";
  return s.str();
}

std::optional<DetectionProblem> bad_size(const InputGateConfig& c, const msg::Box3& b) {
  const std::array<std::pair<const char*, double>, 3> sizes{
      {{"box.length_m", b.length_m}, {"box.width_m", b.width_m}, {"box.height_m", b.height_m}}};
  for (const auto& [name, value] : sizes) {
    if (value < c.min_size_m || value > c.max_size_m) {
      return problem(&GateCounters::detections_rejected_size, name, value, size_range(c));
    }
  }
  return std::nullopt;
}

// Everything the detection checks need from the frame and the agent.
struct DetectionRules {
  const InputGateConfig& config;
  std::optional<double> sensor_range_m;
  geometry::Transform3 world_from_sensor;
};

std::optional<DetectionProblem> check_detection(const DetectionRules& r, const msg::Detection& d) {
  if (auto p = first_nonfinite(d)) return p;
  if (static_cast<std::uint32_t>(d.object_class) >= msg::kObjectClassCount) {
    return problem(&GateCounters::detections_rejected_class, "object_class",
                   static_cast<std::uint32_t>(d.object_class),
                   "below " + std::to_string(msg::kObjectClassCount));
  }
  if (d.score < 0.0F || d.score > 1.0F) {
    return problem(&GateCounters::detections_rejected_score, "score", d.score, "in [0, 1]");
  }
  if (auto p = bad_size(r.config, d.box)) return p;
  if (r.sensor_range_m) {
    // Horizontal distance in the world: a pitched sensor's own xy plane is not level.
    const geometry::Vec3 offset = r.world_from_sensor.rotate({d.box.x_m, d.box.y_m, d.box.z_m});
    const double range = std::hypot(offset.x, offset.y);
    const double limit = *r.sensor_range_m + r.config.sensor_range_margin_m;
    if (range > limit) {
      std::ostringstream s;
      s << "at most sensor_range_m + sensor_range_margin_m = " << limit << " m";
      return problem(&GateCounters::detections_rejected_range, "horizontal range", range, s.str());
    }
  }
  const double speed = std::hypot(d.vx_mps, d.vy_mps);
  if (d.has_velocity && speed > r.config.max_speed_mps) {
    std::ostringstream s;
    s << "at most " << r.config.max_speed_mps << " m/s";
    return problem(&GateCounters::detections_rejected_speed, "|velocity|", speed, s.str());
  }
  return std::nullopt;
}

}  // namespace

GateCounters& GateCounters::operator+=(const GateCounters& o) {
  frames_received += o.frames_received;
  frames_accepted += o.frames_accepted;
  frames_rejected_pose += o.frames_rejected_pose;
  frames_rejected_future += o.frames_rejected_future;
  frames_rejected_stale += o.frames_rejected_stale;
  frames_rejected_sequence += o.frames_rejected_sequence;
  frames_rejected_speed += o.frames_rejected_speed;
  frames_rejected_agent_limit += o.frames_rejected_agent_limit;
  detections_accepted += o.detections_accepted;
  detections_rejected_nonfinite += o.detections_rejected_nonfinite;
  detections_rejected_class += o.detections_rejected_class;
  detections_rejected_score += o.detections_rejected_score;
  detections_rejected_size += o.detections_rejected_size;
  detections_rejected_range += o.detections_rejected_range;
  detections_rejected_speed += o.detections_rejected_speed;
  infos_accepted += o.infos_accepted;
  infos_rejected += o.infos_rejected;
  resumes += o.resumes;
  return *this;
}

InputGate::InputGate(InputGateConfig config) : config_(config) {
  if (auto error = validate(config_)) throw std::invalid_argument(*error);
}

InputGate::AgentState* InputGate::state_for(const std::string& agent_id) {
  if (auto it = agents_.find(agent_id); it != agents_.end()) return &it->second;
  if (agents_.size() >= config_.max_agents) return nullptr;
  AgentState& created = agents_[agent_id];
  created.status.agent_id = agent_id;
  return &created;
}

void InputGate::note_problem(AgentGateStatus& status, FrameVerdict& verdict, std::string message) {
  if (verdict.problem.empty()) verdict.problem = message;
  if (status.first_problem.empty()) status.first_problem = message;
  status.last_problem = std::move(message);
}

bool InputGate::on_agent_info(const msg::AgentInfo& info, std::int64_t /*now_ns*/) {
  AgentState* agent = state_for(info.agent_id);
  if (agent == nullptr) {
    ++refused_.infos_rejected;
    return false;
  }
  AgentGateStatus& status = agent->status;
  if (!(std::isfinite(info.sensor_range_m) && info.sensor_range_m > 0.0)) {
    ++status.counters.infos_rejected;
    std::ostringstream s;
    s << "agent " << info.agent_id << " info: sensor_range_m = " << info.sensor_range_m
      << ", expected finite and > 0; info ignored";
    FrameVerdict unused;
    note_problem(status, unused, s.str());
    return false;
  }
  ++status.counters.infos_accepted;
  status.sensor_range_m = info.sensor_range_m;
  status.kind = info.kind;
  return true;
}

void InputGate::forget_history_if_timed_out(AgentState& agent, std::int64_t now_ns) const {
  const auto& last = agent.status.last_accepted_ns;
  if (!last || seconds_from(*last, now_ns) <= config_.agent_timeout_s) return;
  if (!agent.last_sequence && !agent.last_position) return;  // already forgotten
  agent.last_sequence.reset();
  agent.last_position.reset();
  ++agent.status.counters.resumes;
}

std::optional<std::string> InputGate::check_frame(const AgentState& agent,
                                                  const msg::DetectionFrame& f, std::int64_t now_ns,
                                                  FrameRejection& why) const {
  std::ostringstream s;
  if (!finite_pose(f.sensor_pose)) {
    why = FrameRejection::kPose;
    const msg::Pose3& p = f.sensor_pose;
    s << "sensor_pose = (" << p.x_m << ", " << p.y_m << ", " << p.z_m << ", " << p.roll_rad << ", "
      << p.pitch_rad << ", " << p.yaw_rad << "), expected finite";
    return s.str();
  }
  const double age_s = seconds_from(f.capture_stamp_ns, now_ns);
  if (age_s < -config_.max_future_s) {
    why = FrameRejection::kFuture;
    s << "capture_stamp_ns = " << f.capture_stamp_ns << " is " << -age_s
      << " s after now, expected at most max_future_s = " << config_.max_future_s << " s";
    return s.str();
  }
  if (age_s > config_.max_age_s) {
    why = FrameRejection::kStale;
    s << "capture_stamp_ns = " << f.capture_stamp_ns << " is " << age_s
      << " s old, expected at most max_age_s = " << config_.max_age_s << " s";
    return s.str();
  }
  if (agent.last_sequence && f.sequence_number <= *agent.last_sequence) {
    why = FrameRejection::kSequence;
    s << "sequence_number = " << f.sequence_number << ", expected greater than "
      << *agent.last_sequence << " (last accepted)";
    return s.str();
  }
  if (agent.last_position) {
    const Position& last = *agent.last_position;
    const double jump = std::hypot(f.sensor_pose.x_m - last.x_m, f.sensor_pose.y_m - last.y_m,
                                   f.sensor_pose.z_m - last.z_m);
    const double dt = std::abs(seconds_from(last.capture_ns, f.capture_stamp_ns));
    const double excess = std::max(0.0, jump - config_.pose_jump_allowance_m);
    if (excess > config_.max_speed_mps * dt) {
      why = FrameRejection::kSpeed;
      s << "sensor_pose moved " << jump << " m in " << dt << " s since the last accepted frame"
        << ", expected at most max_speed_mps = " << config_.max_speed_mps << " m/s (after a "
        << config_.pose_jump_allowance_m << " m allowance)";
      return s.str();
    }
  }
  return std::nullopt;
}

void InputGate::accept(AgentState& agent, const msg::DetectionFrame& f, std::int64_t now_ns,
                       FrameVerdict& verdict) {
  AgentGateStatus& status = agent.status;
  const DetectionRules rules{config_, status.sensor_range_m, geometry::to_transform(f.sensor_pose)};
  SourceFrame out{f.agent_id, false, f.sensor_pose, f.capture_stamp_ns, {}};
  out.detections.reserve(f.detections.size());
  for (std::size_t i = 0; i < f.detections.size(); ++i) {
    if (auto p = check_detection(rules, f.detections[i])) {
      ++(status.counters.*(p->counter));
      ++verdict.detections_rejected;
      note_problem(status, verdict,
                   frame_prefix(f) + "detection " + std::to_string(i) + ": " + p->what +
                       "; detection dropped");
      continue;
    }
    out.detections.push_back(f.detections[i]);
  }
  verdict.detections_accepted = out.detections.size();
  status.counters.detections_accepted += out.detections.size();
  ++status.counters.frames_accepted;
  status.last_accepted_ns = now_ns;
  agent.last_sequence = f.sequence_number;
  agent.last_position =
      Position{f.sensor_pose.x_m, f.sensor_pose.y_m, f.sensor_pose.z_m, f.capture_stamp_ns};
  agent.newest = std::move(out);
}

FrameVerdict InputGate::on_frame(const msg::DetectionFrame& frame, std::int64_t now_ns) {
  FrameVerdict verdict;
  AgentState* agent = state_for(frame.agent_id);
  if (agent == nullptr) {
    ++refused_.frames_received;
    ++refused_.frames_rejected_agent_limit;
    verdict.rejection = FrameRejection::kAgentLimit;
    verdict.problem = frame_prefix(frame) +
                      "a new agent beyond max_agents = " + std::to_string(config_.max_agents) +
                      "; frame dropped";
    return verdict;
  }
  ++agent->status.counters.frames_received;
  forget_history_if_timed_out(*agent, now_ns);
  FrameRejection why = FrameRejection::kNone;
  if (auto what = check_frame(*agent, frame, now_ns, why)) {
    GateCounters& c = agent->status.counters;
    std::uint64_t* counter = why == FrameRejection::kPose       ? &c.frames_rejected_pose
                             : why == FrameRejection::kFuture   ? &c.frames_rejected_future
                             : why == FrameRejection::kStale    ? &c.frames_rejected_stale
                             : why == FrameRejection::kSequence ? &c.frames_rejected_sequence
                                                                : &c.frames_rejected_speed;
    ++*counter;
    verdict.rejection = why;
    verdict.detections_rejected = frame.detections.size();
    note_problem(agent->status, verdict, frame_prefix(frame) + *what + "; frame dropped");
    return verdict;
  }
  accept(*agent, frame, now_ns, verdict);
  return verdict;
}

std::vector<SourceFrame> InputGate::active_frames(std::int64_t now_ns,
                                                  std::string_view ego_agent_id) const {
  std::vector<SourceFrame> out;
  for (const auto& [id, agent] : agents_) {
    const auto& last = agent.status.last_accepted_ns;
    if (!agent.newest || !last || seconds_from(*last, now_ns) > config_.agent_timeout_s) continue;
    out.push_back(*agent.newest);
    out.back().ego_own = !ego_agent_id.empty() && id == ego_agent_id;
  }
  return out;
}

const AgentGateStatus* InputGate::agent(std::string_view agent_id) const {
  const auto it = agents_.find(agent_id);
  return it == agents_.end() ? nullptr : &it->second.status;
}

std::vector<const AgentGateStatus*> InputGate::agents() const {
  std::vector<const AgentGateStatus*> out;
  out.reserve(agents_.size());
  for (const auto& [id, agent] : agents_) out.push_back(&agent.status);
  return out;
}

GateCounters InputGate::totals() const {
  GateCounters sum = refused_;
  for (const auto& [id, agent] : agents_) sum += agent.status.counters;
  return sum;
}

}  // namespace cooperrisk::fusion
