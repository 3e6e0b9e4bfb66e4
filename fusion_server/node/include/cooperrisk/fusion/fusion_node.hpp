#pragma once
// The fusion node: the roadside fusion server's wiring. It vets every agent's frames
// (InputGate), and at every fusion tick (a v2x/ground_truth tick of the world's clock)
// builds, for each ego CAV, one view: late fusion of the ego's own clean frame with the
// other agents' newest shared frames (fuse()), tracking in the world frame (Tracker),
// and publishes it in the ego frame as FusedObjects with 2 s of 2 Hz history.
//
// Topics in:  v2x/agent_info, v2x/detections (after each agent's link), v2x/ego_detections
//             (each CAV's clean frame), v2x/ground_truth (the tick; gt mode's objects),
//             v2x/status (the agents' tick reports, when waiting for them).
// Topics out: v2x/fused_objects (keyed by ego id), v2x/fused_detections (DetectionFrame
//             keyed by ego id: the fused detections before tracking, ego frame; what
//             AP@0.5 is measured on), v2x/status (counters, per-agent gate counters,
//             shared.agents_active: the agents whose frames are taken now,
//             plausibility.witnessed / .flagged / .flagged.<agent>: the misbehaviour
//             check, the lock-step report of the tick).
//
// Plausibility (v2x mode, plausibility.hpp): at each tick the newest shared frames of
// all agents are checked against each other once; a detection another agent clearly
// sees nothing at is flagged and its score scaled by flagged_score_factor in every
// view it is fused into. The scenario's buildings (`scenario`) block views.
//
// Perception modes (experiments): v2x = every agent within communication range;
// single = the ego's own detections only; gt = ground truth with its ids (no detection,
// no tracker; history from the ground truth).
//
// The ego frame: level, at the ego sensor's horizontal position and heading, on the
// ground (z = 0 in our worlds): for a roof LiDAR above the rear-axle origin, the body
// frame. Its world pose goes out as FusedObjects::ego_pose.
//
// Time: the fusion clock is the data clock (ground-truth stamps). A frame is vetted on
// arrival against the latest tick's stamp + clock_slack_s (the world may already be one
// tick further than the ticks we have seen); at a fusion tick the agents heard within
// the gate's timeout of the tick's stamp are fused. Ages and timeouts are in sim time.
// Determinism in lock-step runs: with `wait_for` listing the agents, tick k is fused
// only once each of them has reported tick k on v2x/status AND the newest frame it
// reported on each stream (its last_shared_sequence / last_ego_sequence counters) has
// arrived (sequence numbers, not counts: a frame lost while DDS discovery was still
// matching must not hold every later tick up); a wall-clock timeout (wait_timeout_s)
// fuses with what there is and is counted. Without `wait_for` a tick is fused as soon
// as it arrives.
// Threading: one thread spins the bus and calls poll(); callbacks do the work.

#include <array>
#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cooperrisk/bus/acknowledgments.hpp"
#include "cooperrisk/bus/bus.hpp"
#include "cooperrisk/fusion/fusion_config.hpp"
#include "cooperrisk/fusion/input_gate.hpp"
#include "cooperrisk/fusion/late_fusion.hpp"
#include "cooperrisk/fusion/plausibility.hpp"
#include "cooperrisk/fusion/state_history.hpp"
#include "cooperrisk/fusion/tracker.hpp"
#include "cooperrisk/map/map_elements.hpp"
#include "cooperrisk/msg/messages.hpp"

namespace cooperrisk::fusion {

enum class PerceptionMode { kV2x, kSingle, kGroundTruth };
constexpr auto enum_names(PerceptionMode) {
  return std::array{std::pair{PerceptionMode::kV2x, std::string_view("v2x")},
                    std::pair{PerceptionMode::kSingle, std::string_view("single")},
                    std::pair{PerceptionMode::kGroundTruth, std::string_view("gt")}};
}

struct FusionNodeConfig {
  std::string node_name = "fusion";
  PerceptionMode mode = PerceptionMode::kV2x;
  /// Ego CAVs to build views for; empty = every CAV that sends its own frames (in gt
  /// mode: every CAV in the ground truth).
  std::vector<std::string> egos;
  /// Agents whose tick reports a tick waits for (lock-step runs); empty = fuse at once.
  std::vector<std::string> wait_for;
  /// Wall-clock wait for those reports before fusing anyway [s]. Generous: DDS discovery
  /// between vendors can take seconds at start-up, and lock-step is about determinism.
  double wait_timeout_s = 10.0;
  /// How far the world's clock may be ahead of the latest tick this node has seen [s]:
  /// one tick at 10 Hz, because an agent may publish its frame of tick k before tick
  /// k reaches us. Frames are vetted against the latest tick + this.
  double clock_slack_s = 0.1;
  /// Output topics; change them to run several fusion servers side by side (e.g. v2x
  /// and single for a comparison on the same agents).
  std::string fused_objects_topic = "v2x/fused_objects";
  std::string fused_detections_topic = "v2x/fused_detections";
  /// Scenario file whose buildings block views in the plausibility check (relative to
  /// the config file); empty = no static blockers.
  std::string scenario;
  FusionConfig fusion;
  InputGateConfig gate;
  TrackerConfig tracker;
  PlausibilityConfig plausibility;

  template <class V>
  void visit_config(V& v) {
    v("node_name", node_name, "name in v2x/status");
    v("mode", mode, "v2x (all agents in range), single (ego only) or gt (ground truth)");
    v("egos", egos, "ego CAVs to fuse for; empty = every CAV that sends its own frames");
    v("wait_for", wait_for, "agents whose tick reports each tick waits for (lock-step)");
    v("wait_timeout_s", wait_timeout_s, "wall-clock wait for those reports [s]");
    v("clock_slack_s", clock_slack_s,
      "how far the world's clock may be ahead of the latest tick seen (one tick) [s]");
    v("fused_objects_topic", fused_objects_topic, "topic of the tracked views (FusedObjects)");
    v("fused_detections_topic", fused_detections_topic,
      "topic of the fused detections before tracking (DetectionFrame per ego)");
    v("fusion", fusion, "late fusion (range, NMS, latency compensation)");
    v("gate", gate, "input plausibility checks and agent timeout");
    v("tracker", tracker, "multi-object tracker of each ego view");
    v("scenario", scenario, "scenario whose buildings block views (plausibility); empty = none");
    v("plausibility", plausibility, "misbehaviour check of shared detections (v2x mode)");
  }
};

/// Checks the whole config; nullopt if fine, else a message naming the key.
[[nodiscard]] std::optional<std::string> validate(const FusionNodeConfig& config);

struct FusionNodeCounters {
  std::uint64_t ticks = 0;              ///< ticks fused
  std::uint64_t views = 0;              ///< FusedObjects published
  std::uint64_t wait_timeouts = 0;      ///< ticks fused without every awaited report
  std::uint64_t ego_frame_missing = 0;  ///< ego-ticks skipped: no fresh own frame or pose
  std::uint64_t frames_received = 0;    ///< shared + ego frames, before the gate
  std::uint64_t frames_rejected = 0;    ///< by the gate (details per agent in Status)
  /// Plausibility, summed over ticks: shared detections a witness could judge, and
  /// those flagged as implausible (per agent in Status).
  std::uint64_t plausibility_witnessed = 0;
  std::uint64_t plausibility_flagged = 0;
};

class FusionNode {
 public:
  /// Throws std::invalid_argument with validate()'s message for a bad config.
  /// `view_blockers`: building footprints (world frame) for the plausibility check
  /// (the scenario's; see view_blockers_of()).
  FusionNode(bus::Bus& bus, const FusionNodeConfig& config,
             std::vector<geometry::Polygon> view_blockers = {});

  /// Fuses a tick that has waited longer than wait_timeout_s; call after every spin.
  void poll();

  [[nodiscard]] const FusionNodeCounters& counters() const { return counters_; }
  [[nodiscard]] const InputGate& shared_gate() const { return shared_gate_; }
  [[nodiscard]] const InputGate& ego_gate() const { return ego_gate_; }
  /// The last tick fused, if any.
  [[nodiscard]] std::optional<std::uint64_t> last_tick() const { return last_tick_; }
  /// The tracker of one ego view (nullptr before its first view, and in gt mode).
  [[nodiscard]] const Tracker* tracker(std::string_view ego_id) const;

  /// Waits until every reliable subscriber acknowledged what the node published (its last
  /// outputs and tick report), at most `timeout`; call before the process exits.
  bool flush(std::chrono::nanoseconds timeout) {
    return bus::wait_for_acknowledgments(timeout, objects_pub_, detections_pub_, status_pub_);
  }

 private:
  struct EgoView {
    std::optional<Tracker> tracker;
    std::map<std::uint32_t, StateHistory> truth_histories;  // gt mode, by object id
    std::uint64_t views = 0;
  };
  struct AgentReport {
    std::uint64_t tick = 0;
    std::uint64_t last_shared_sequence = 0;  // sequence + 1 of the newest frame published
    std::uint64_t last_ego_sequence = 0;
  };

  void on_ground_truth(const msg::GroundTruth& truth);
  void on_frame(const msg::DetectionFrame& frame, bool ego_stream);
  void on_status(const msg::Status& status);
  [[nodiscard]] bool awaited_reports_in(std::uint64_t tick) const;
  void fuse_pending_if_ready();
  void fuse_tick(const msg::GroundTruth& truth);
  [[nodiscard]] std::vector<std::string> egos_of(const msg::GroundTruth& truth) const;
  bool fuse_detected_view(const std::string& ego_id, const msg::GroundTruth& truth, EgoView& view);
  bool fuse_truth_view(const std::string& ego_id, const msg::GroundTruth& truth, EgoView& view);
  void publish_status(std::int64_t stamp_ns, std::uint64_t tick, double fuse_s);
  /// Runs the plausibility check over the shared frames active now (once per tick).
  void check_shared_frames();
  EgoView& view_of(const std::string& ego_id);
  /// The gate's clock for arriving samples: the latest tick + clock_slack_s.
  [[nodiscard]] std::int64_t arrival_now_ns() const;

  bus::Bus& bus_;
  FusionNodeConfig config_;
  InputGate shared_gate_;
  InputGate ego_gate_;
  std::map<std::string, EgoView, std::less<>> views_;
  std::map<std::string, AgentReport, std::less<>> reports_;
  // Per agent: sequence + 1 of the newest frame received on each stream.
  std::map<std::string, std::uint64_t, std::less<>> shared_received_;
  std::map<std::string, std::uint64_t, std::less<>> ego_received_;
  std::optional<msg::GroundTruth> pending_;
  std::chrono::steady_clock::time_point pending_since_;
  std::optional<std::uint64_t> last_tick_;
  std::int64_t now_ns_ = 0;   // stamp of the latest tick: the gate's clock
  std::string tick_problem_;  // the first gate problem since the last Status
  std::vector<geometry::Polygon> view_blockers_;
  // This tick's verdict per agent: flagged detections of its active shared frame.
  std::map<std::string, std::vector<bool>, std::less<>> implausible_;
  std::map<std::string, std::uint64_t, std::less<>> flagged_by_agent_;
  msg::Status last_status_;
  FusionNodeCounters counters_;
  bus::Publisher<msg::FusedObjects> objects_pub_;
  bus::Publisher<msg::DetectionFrame> detections_pub_;
  bus::Publisher<msg::Status> status_pub_;
  bus::Subscription<msg::AgentInfo> info_sub_;
  bus::Subscription<msg::DetectionFrame> shared_sub_;
  bus::Subscription<msg::DetectionFrame> ego_sub_;
  bus::Subscription<msg::GroundTruth> truth_sub_;
  bus::Subscription<msg::Status> status_sub_;
};

/// The footprints of static occluders (a scenario site's buildings), for FusionNode.
[[nodiscard]] std::vector<geometry::Polygon> view_blockers_of(
    const std::vector<map::Occluder>& occluders);

/// A world box as seen in the level frame whose world pose is `frame_pose`.
[[nodiscard]] msg::Box3 to_ego_frame(const msg::Box3& world_box, const msg::Pose3& frame_pose);

/// A track (world frame) as a TrackedObject in the ego frame: centre, heading,
/// velocity, acceleration, covariance (R C R^T) and history all rotated into it.
[[nodiscard]] msg::TrackedObject to_tracked_object(const Track& track, const msg::Pose3& ego_pose);

}  // namespace cooperrisk::fusion
