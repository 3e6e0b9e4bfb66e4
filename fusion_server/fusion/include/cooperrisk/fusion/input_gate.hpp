#pragma once
// The fusion server's input gate: vets every AgentInfo and DetectionFrame as it
// arrives, keeps each agent's newest accepted frame, and hands fuse() the frames of
// the agents that are still alive.
//
// Rules, in the order they are checked (the first failure decides).
//   Whole frame dropped:  non-finite sensor pose (pose), capture stamp later than
//     now + max_future_s (future) or earlier than now - max_age_s (stale), sequence
//     number not greater than the agent's last accepted one (sequence), sensor moved
//     faster than max_speed_mps since the agent's last accepted frame, after the
//     pose_jump_allowance_m (speed).
//   One detection dropped, frame kept: a non-finite field (nonfinite, also vx/vy when
//     has_velocity is false: NaN never silently becomes 0), object class outside the
//     enum (class), score outside [0, 1] (score), a size outside
//     [min_size_m, max_size_m] (size), centre horizontally beyond the agent's declared
//     sensor_range_m + sensor_range_margin_m (range; skipped until a valid AgentInfo
//     arrived), |velocity| > max_speed_mps (speed).
// Every agent has its own state and counters, so one agent's garbage never changes
// what is accepted from another. An agent silent (no accepted frame) for longer than
// agent_timeout_s is inactive; when it resumes its sequence and position history
// start afresh (counted as a resume), so a restarted agent is not locked out.
//
// Time: `now_ns` is the server's clock at arrival (injected, never read here); stamps
// are nanoseconds of the same system clock. Threading: not thread-safe; call from one
// thread (the node's executor) or guard with a mutex. No call throws but the constructor.

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cooperrisk/fusion/input_gate_config.hpp"
#include "cooperrisk/fusion/source_frame.hpp"
#include "cooperrisk/msg/agent_info.hpp"

namespace cooperrisk::fusion {

/// Counters of one agent (or of the whole gate, totals()). The names passed by
/// for_each() are stable: they go to v2x/status as they are.
struct GateCounters {
  std::uint64_t frames_received = 0;
  std::uint64_t frames_accepted = 0;
  std::uint64_t frames_rejected_pose = 0;
  std::uint64_t frames_rejected_future = 0;
  std::uint64_t frames_rejected_stale = 0;
  std::uint64_t frames_rejected_sequence = 0;
  std::uint64_t frames_rejected_speed = 0;
  /// Only in totals(): frames of agent ids beyond max_agents.
  std::uint64_t frames_rejected_agent_limit = 0;
  std::uint64_t detections_accepted = 0;
  std::uint64_t detections_rejected_nonfinite = 0;
  std::uint64_t detections_rejected_class = 0;
  std::uint64_t detections_rejected_score = 0;
  std::uint64_t detections_rejected_size = 0;
  std::uint64_t detections_rejected_range = 0;
  std::uint64_t detections_rejected_speed = 0;
  std::uint64_t infos_accepted = 0;
  /// AgentInfo with a non-finite or non-positive sensor_range_m (previous one kept), or
  /// (totals() only) of an agent id beyond max_agents.
  std::uint64_t infos_rejected = 0;
  /// Times the agent came back after more than agent_timeout_s without an accepted frame.
  std::uint64_t resumes = 0;

  /// Calls f(name, value) for every counter, in declaration order.
  template <class F>
  void for_each(F&& f) const {
    f("frames_received", frames_received);
    f("frames_accepted", frames_accepted);
    f("frames_rejected_pose", frames_rejected_pose);
    f("frames_rejected_future", frames_rejected_future);
    f("frames_rejected_stale", frames_rejected_stale);
    f("frames_rejected_sequence", frames_rejected_sequence);
    f("frames_rejected_speed", frames_rejected_speed);
    f("frames_rejected_agent_limit", frames_rejected_agent_limit);
    f("detections_accepted", detections_accepted);
    f("detections_rejected_nonfinite", detections_rejected_nonfinite);
    f("detections_rejected_class", detections_rejected_class);
    f("detections_rejected_score", detections_rejected_score);
    f("detections_rejected_size", detections_rejected_size);
    f("detections_rejected_range", detections_rejected_range);
    f("detections_rejected_speed", detections_rejected_speed);
    f("infos_accepted", infos_accepted);
    f("infos_rejected", infos_rejected);
    f("resumes", resumes);
  }
  GateCounters& operator+=(const GateCounters& other);
  bool operator==(const GateCounters&) const = default;
};

/// Why a whole frame was dropped.
enum class FrameRejection : std::uint8_t {
  kNone,  ///< accepted
  kPose,
  kFuture,
  kStale,
  kSequence,
  kSpeed,
  kAgentLimit,
};

/// The outcome of one on_frame() call.
struct FrameVerdict {
  FrameRejection rejection = FrameRejection::kNone;
  std::size_t detections_accepted = 0;
  std::size_t detections_rejected = 0;
  /// The first problem found in this frame (whole-frame or detection), "" when clean,
  /// e.g. "agent rsu1 frame 17: detection 3: box.length_m = 40, expected in
  /// [0.2, 25] m; detection dropped".
  std::string problem;
  [[nodiscard]] bool accepted() const { return rejection == FrameRejection::kNone; }
};

/// What the gate knows about one agent.
struct AgentGateStatus {
  std::string agent_id;
  GateCounters counters;
  /// First and latest problem message of this agent ("" until there is one).
  std::string first_problem;
  std::string last_problem;
  /// From the latest accepted AgentInfo.
  std::optional<msg::AgentKind> kind;
  std::optional<double> sensor_range_m;
  /// Server time of the latest accepted frame's arrival [ns].
  std::optional<std::int64_t> last_accepted_ns;
};

class InputGate {
 public:
  /// Throws std::invalid_argument with validate()'s message when `config` is unusable.
  explicit InputGate(InputGateConfig config = {});

  /// Takes the agent's declared sensor range (and kind). Returns false when refused.
  bool on_agent_info(const msg::AgentInfo& info, std::int64_t now_ns);

  /// Vets a frame arriving at `now_ns`; an accepted one (with its valid detections)
  /// replaces the agent's newest frame.
  FrameVerdict on_frame(const msg::DetectionFrame& frame, std::int64_t now_ns);

  /// The newest accepted frame of every agent whose last accepted frame arrived at most
  /// agent_timeout_s before `now_ns`, ordered by agent id (a deterministic fusion
  /// tie-break). The frame of `ego_agent_id`, if any, is marked ego_own.
  [[nodiscard]] std::vector<SourceFrame> active_frames(std::int64_t now_ns,
                                                       std::string_view ego_agent_id = {}) const;

  /// One agent's status, or nullptr for an id never accepted into the gate.
  [[nodiscard]] const AgentGateStatus* agent(std::string_view agent_id) const;
  /// Every known agent's status, ordered by id.
  [[nodiscard]] std::vector<const AgentGateStatus*> agents() const;
  /// Sum over the agents, plus what was refused for the agent limit.
  [[nodiscard]] GateCounters totals() const;
  [[nodiscard]] const InputGateConfig& config() const { return config_; }

 private:
  struct Position {
    double x_m;
    double y_m;
    double z_m;
    std::int64_t capture_ns;
  };
  struct AgentState {
    AgentGateStatus status;
    std::optional<std::uint32_t> last_sequence;
    std::optional<Position> last_position;
    std::optional<SourceFrame> newest;
  };

  AgentState* state_for(const std::string& agent_id);
  void forget_history_if_timed_out(AgentState& agent, std::int64_t now_ns) const;
  [[nodiscard]] std::optional<std::string> check_frame(const AgentState& agent,
                                                       const msg::DetectionFrame& frame,
                                                       std::int64_t now_ns,
                                                       FrameRejection& why) const;
  void accept(AgentState& agent, const msg::DetectionFrame& frame, std::int64_t now_ns,
              FrameVerdict& verdict);
  static void note_problem(AgentGateStatus& status, FrameVerdict& verdict, std::string message);

  InputGateConfig config_;
  std::map<std::string, AgentState, std::less<>> agents_;
  GateCounters refused_;  // frames and infos of ids beyond max_agents
};

}  // namespace cooperrisk::fusion
