#pragma once
// The agent node: one CAV or roadside unit. On every ground-truth tick of the world it
// scans its simulated LiDAR (sim/lidar) over the scene, detects objects (the PCL
// detector or the detector error model), and shares AgentInfo + DetectionFrame through
// its V2X link (latency, loss, pose noise). A CAV also publishes its own clean frame on
// v2x/ego_detections: the fusion server uses it for the CAV's own (ego) view, which
// has no link effects. Every tick it publishes a Status with its stage latencies and
// counters and, for lock-step, the tick it processed.
//
// Time (LinkTiming): in `sim` timing (the default) the node runs on the world's sim time
// (ground-truth stamps) and releases due frames on each tick, so 300 ms arrive exactly 3
// ticks late and a run is deterministic. In `wall` timing the link really holds frames
// back: the stamps stay those of the data, but a frame leaves when the wall clock has
// advanced by its latency since the sweep was processed; the process's loop calls
// release_due() and waits no longer than time_to_next_release(). Wall timing is for a
// world paced at real time (time_scale 1) or live data.
// Threading: one thread spins the bus and calls release_due(); callbacks do the work.

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>

#include "cooperrisk/agents/detector_model.hpp"
#include "cooperrisk/agents/lidar_detector.hpp"
#include "cooperrisk/agents/v2x_link.hpp"
#include "cooperrisk/bus/acknowledgments.hpp"
#include "cooperrisk/bus/bus.hpp"
#include "cooperrisk/sim/lidar.hpp"
#include "cooperrisk/sim/lidar_visibility.hpp"
#include "cooperrisk/sim/scenario.hpp"

namespace cooperrisk::agents {

enum class DetectorKind { kPcl, kModel };
constexpr auto enum_names(DetectorKind) {
  return std::array{std::pair{DetectorKind::kPcl, std::string_view("pcl")},
                    std::pair{DetectorKind::kModel, std::string_view("model")}};
}

/// When the link releases held frames: on the 10 Hz sim-time stream or in wall time.
enum class LinkTiming { kSim, kWall };
constexpr auto enum_names(LinkTiming) {
  return std::array{std::pair{LinkTiming::kSim, std::string_view("sim")},
                    std::pair{LinkTiming::kWall, std::string_view("wall")}};
}

struct AgentNodeConfig {
  /// This agent's id in the scenario (e.g. cav1, rsu2).
  std::string agent_id;
  /// The scenario file the world runs (the node reads its occluders and agent mounts).
  std::string scenario;
  DetectorKind detector = DetectorKind::kPcl;
  /// The LiDAR; empty = the preset of the agent's kind (CAV 64 x 1024 at 1.9 m, RSU on
  /// its mast, pitched down). An RSU's mount height is always its mast height.
  std::optional<sim::LidarConfig> lidar;
  LidarDetectorConfig pcl;
  /// The detector error model; empty = the calibrated preset of the agent's kind
  /// (DetectorModelConfig{} for a CAV, DetectorModelConfig::roadside() for an RSU).
  std::optional<DetectorModelConfig> model;
  /// The V2X link of this agent's shared stream.
  LinkConfig link;
  LinkTiming timing = LinkTiming::kSim;

  template <class V>
  void visit_config(V& v) {
    v.required("agent_id", agent_id, "agent id in the scenario (cav1, rsu1, ...)");
    v.required("scenario", scenario, "scenario file the world runs");
    v("detector", detector, "pcl (LiDAR point clustering) or model (detector error model)");
    v("lidar", lidar, "LiDAR settings; null = the preset of the agent's kind");
    v("pcl", pcl, "PCL detector settings");
    v("model", model, "detector error model settings; null = the preset of the agent's kind");
    v("link", link, "V2X link of the shared stream (latency, loss, pose noise)");
    v("timing", timing,
      "sim (frames released on the sim-time ticks) or wall (held back in real time)");
  }
};

/// QoS of v2x/detections and v2x/ego_detections: reliable, and the newest frame of every
/// agent kept for late joiners (transient-local, depth 1 per agent), so a fusion server
/// whose reader matches after the agent published (DDS discovery) still gets that frame.
/// A reader that wants it must also ask for transient-local.
[[nodiscard]] bus::QoS frame_qos();

struct AgentCounters {
  std::uint64_t ticks = 0;
  std::uint64_t frames_shared = 0;  ///< left the link (published on v2x/detections)
  std::uint64_t ego_frames = 0;     ///< CAVs: published on v2x/ego_detections
  /// Sequence number + 1 of the newest frame published on each stream (0 = none yet):
  /// the fusion server waits until it holds that frame (a lock-step run's barrier).
  std::uint64_t last_shared_sequence = 0;
  std::uint64_t last_ego_sequence = 0;
  std::uint64_t detections = 0;           ///< in all captured frames
  std::uint64_t rejected_inputs = 0;      ///< bad ground truth or point clouds (see Status)
  std::uint64_t not_in_ground_truth = 0;  ///< ticks in which this CAV was missing
};

class AgentNode {
 public:
  /// Throws std::invalid_argument with a message naming the key for a bad config or an
  /// agent id the scenario does not have.
  AgentNode(bus::Bus& bus, const AgentNodeConfig& config, const sim::ScenarioConfig& scenario);

  [[nodiscard]] const AgentCounters& counters() const { return counters_; }
  [[nodiscard]] const LinkCounters& link_counters() const { return link_.counters(); }
  [[nodiscard]] msg::AgentKind kind() const { return kind_; }
  /// The last tick processed, if any.
  [[nodiscard]] std::optional<std::uint64_t> last_tick() const { return last_tick_; }

  /// Wall timing: publishes the frames whose latency has elapsed on the wall clock; call
  /// it from the spinning thread after every spin. Sim timing: does nothing (ticks do).
  void release_due();
  /// Wall timing: how long until the next held frame is due (zero when one is overdue),
  /// nullopt when none is held or in sim timing. Bounds the spin timeout.
  [[nodiscard]] std::optional<std::chrono::nanoseconds> time_to_next_release() const;

  /// Waits until every reliable subscriber acknowledged what the node published (its last
  /// outputs and tick report), at most `timeout`; call before the process exits.
  bool flush(std::chrono::nanoseconds timeout) {
    return bus::wait_for_acknowledgments(timeout, info_pub_, detections_pub_, ego_pub_, status_pub_);
  }

 private:
  void on_ground_truth(const msg::GroundTruth& truth);
  std::vector<msg::Detection> detect(const sim::LidarScene& scene, const sim::LidarScan& scan,
                                     const msg::Pose3& carrier,
                                     const sim::Rigid3& world_from_sensor, std::string* error);
  void publish_status(std::int64_t stamp_ns, std::uint64_t tick, double detect_s,
                      const std::string& detail);
  /// Publishes every frame due at `now_ns` (the data's clock) with that publish stamp.
  void publish_due(std::int64_t now_ns);
  /// Wall timing: the data clock now, from the wall clock and the last tick's offset.
  [[nodiscard]] std::int64_t data_clock_now_ns() const;

  bus::Bus& bus_;
  AgentNodeConfig config_;
  msg::AgentKind kind_ = msg::AgentKind::kCav;
  msg::Pose3 rsu_mount_;   // RSUs: sensor mount in the world
  sim::LidarScene scene_;  // static occluders; this tick's participants
  sim::LidarConfig lidar_config_;
  sim::LidarSimulator lidar_;
  std::optional<LidarDetector> pcl_;
  std::optional<DetectorErrorModel> model_;
  V2xLink link_;
  std::mt19937_64 lidar_rng_;
  sim::LidarScan scan_;                                 // reused between ticks
  std::vector<msg::ObjectClass> participant_class_;     // of the scene's participants
  std::vector<sim::ParticipantVisibility> visibility_;  // model: occlusion, reused
  std::uint32_t sequence_ = 0;
  std::optional<std::uint64_t> last_tick_;
  // Wall timing: data stamp minus steady-clock time at the last processed tick.
  std::int64_t data_minus_steady_ns_ = 0;
  msg::Status last_status_;  // re-sent when the world re-sends a tick
  AgentCounters counters_;
  bus::Publisher<msg::AgentInfo> info_pub_;
  bus::Publisher<msg::DetectionFrame> detections_pub_;
  bus::Publisher<msg::DetectionFrame> ego_pub_;
  bus::Publisher<msg::Status> status_pub_;
  bus::Subscription<msg::GroundTruth> truth_sub_;
};

}  // namespace cooperrisk::agents
