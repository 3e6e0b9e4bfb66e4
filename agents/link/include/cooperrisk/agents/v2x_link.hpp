#pragma once
// The V2X link of one agent: what happens to its shared data between capture and
// delivery to the fusion server. Per frame it draws a loss, a latency and a pose error
// (REFERENCE §6: a fresh draw per agent per frame, CoAlign style), applies the error to
// a copy of the shared pose and holds the frame until capture + latency.
//
// Time: the link only compares nanosecond stamps, so one class serves both clocks. In
// sim time the agent node calls pop_due(sim now) on every tick of the 10 Hz stream
// (before anyone down-samples to 2 Hz), which makes the run deterministic; with a 0.3 s
// latency a frame captured at tick k comes out at tick k + 3. In wall time the node
// really holds frames back: it calls pop_due(SystemClock now) from a timer armed for
// next_delivery_ns(). A frame submitted after its delivery time (processing took longer
// than the latency) comes out at the next pop_due().
//
// Random draws, and why: three std::mt19937_64 streams, seeded from LinkConfig::seed
// through splitmix64 (loss = stream 0, pose = 1, latency = 2). For every accepted frame,
// in submission order:
//   loss stream:    1 uniform u, dropped when u < drop_probability;
//   pose stream:    3 standard normals (x, y, yaw), 2 engine outputs each (Box-Muller);
//   latency stream: none: nothing; uniform, exponential: 1 output; normal_truncated:
//                   2 outputs per try, tried again while the value is negative.
// A dropped frame still makes all its draws and a rejected frame makes none, so the
// draws of later frames do not depend on earlier outcomes. A sweep over sigma therefore
// scales the very same pose errors, and changing the loss or jitter model leaves the
// pose errors untouched (common random numbers across sweep points). The uniforms and
// normals are computed here, not by std distributions, so a seed gives the same run
// with any standard library.
//
// Threading: not thread-safe; one thread (the agent node's) calls everything.

#include <cstdint>
#include <deque>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "cooperrisk/agents/link_config.hpp"
#include "cooperrisk/msg/agent_info.hpp"

namespace cooperrisk::agents {

/// One frame of one agent as it goes over the link: the agent's pose and sensor
/// metadata and the detections of one sweep, captured together.
struct LinkFrame {
  /// shared_pose: the agent's clean (true or self-localised) body pose in the world.
  msg::AgentInfo info;
  /// capture_stamp_ns: when the sweep was taken (the delivery clock starts there);
  /// sensor_pose: the clean world pose of the sensor; detections in the sensor frame.
  msg::DetectionFrame detections;
  bool operator==(const LinkFrame&) const = default;
};

/// One draw of the shared-pose error, in the world frame.
struct PoseNoise {
  double dx_m = 0.0;
  double dy_m = 0.0;
  double dyaw_rad = 0.0;
  bool operator==(const PoseNoise&) const = default;
};

/// Applies one pose error to both shared poses of a frame so they stay consistent: the
/// body pose moves by (dx, dy) and turns by dyaw about its own origin, and the sensor,
/// rigidly mounted, follows: sensor' = body' * (body^-1 * sensor). So the sensor pose
/// also gets +dyaw on its yaw (roll and pitch unchanged) and (dx, dy) plus the turn of
/// its horizontal lever arm; with the sensor above the body origin both get the same
/// (dx, dy, dyaw). Detections stay in the sensor frame, so in the world all of them move
/// rigidly with the sensor. Yaws are wrapped into (-pi, pi] unless dyaw is 0; a zero
/// error leaves both poses bit-identical.
void apply_pose_noise(const PoseNoise& noise, msg::Pose3& body_pose, msg::Pose3& sensor_pose);

enum class SubmitStatus : std::uint8_t {
  kScheduled,  ///< queued; pop_due() returns it at delivery_ns
  kDropped,    ///< lost on the link (drop_probability)
  kRejected,   ///< bad input, see SubmitResult::error; nothing was drawn
};

/// What submit() did with a frame: for the caller's status counters and recorder.
struct SubmitResult {
  SubmitStatus status = SubmitStatus::kRejected;
  /// kScheduled: when pop_due() hands it out [ns, the stamps' clock]; with FIFO order
  /// possibly later than capture + latency_ns.
  std::int64_t delivery_ns = 0;
  /// Latency drawn for the frame [ns] (also for a dropped one).
  std::int64_t latency_ns = 0;
  /// Pose error drawn for the frame (also for a dropped one).
  PoseNoise noise;
  /// kRejected: what is wrong, naming the agent, the sequence number and the field.
  std::string error;
};

/// Counts since construction. submitted = rejected + dropped + delivered + pending().
struct LinkCounters {
  std::uint64_t submitted = 0;
  std::uint64_t delivered = 0;
  std::uint64_t dropped = 0;
  std::uint64_t rejected = 0;
  bool operator==(const LinkCounters&) const = default;
};

class V2xLink {
 public:
  /// Throws std::invalid_argument with validate()'s message when the config is unusable
  /// (start-up only).
  explicit V2xLink(const LinkConfig& config);

  /// Takes a frame with clean poses, draws its loss, latency and pose error, and queues
  /// a copy with the noisy poses for delivery at capture_stamp_ns + latency. Rejects
  /// (and counts) a frame whose poses hold NaN or infinity, whose capture stamp is
  /// outside [0, 2^62) ns (so stamp + latency cannot overflow), whose agent ids differ
  /// or that msg::validate() refuses; the frame that would have been sent never leaves.
  [[nodiscard]] SubmitResult submit(const LinkFrame& frame);

  /// Frames with delivery time <= now_ns, removed from the queue, in delivery order
  /// (ties in submission order). Each has detections.publish_stamp_ns set to its
  /// delivery time; everything else is as submitted except the two noisy poses.
  [[nodiscard]] std::vector<LinkFrame> pop_due(std::int64_t now_ns);

  /// Delivery time of the next queued frame, for a wall-time timer; empty when idle.
  [[nodiscard]] std::optional<std::int64_t> next_delivery_ns() const;
  /// Frames queued, not yet delivered.
  [[nodiscard]] std::size_t pending() const { return queue_.size(); }
  [[nodiscard]] const LinkCounters& counters() const { return counters_; }
  [[nodiscard]] const LinkConfig& config() const { return config_; }

 private:
  struct Queued {
    std::int64_t delivery_ns;
    LinkFrame frame;
  };

  [[nodiscard]] double draw_jitter_s();

  LinkConfig config_;
  std::mt19937_64 loss_rng_;
  std::mt19937_64 pose_rng_;
  std::mt19937_64 latency_rng_;
  std::deque<Queued> queue_;                      // sorted by delivery_ns, ties in submission order
  std::optional<std::int64_t> last_delivery_ns_;  // FIFO floor
  LinkCounters counters_;
};

}  // namespace cooperrisk::agents
