#include "cooperrisk/agents/v2x_link.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "cooperrisk/core/random.hpp"
#include "cooperrisk/msg/messages.hpp"
#include "cooperrisk/msg/validate.hpp"

namespace cooperrisk::agents {
namespace {

// The random primitives (cooperrisk/core/random.hpp): fixed engine outputs per draw,
// documented in v2x_link.hpp, reproducible with any standard library.
using random::standard_normal;
using random::stream_seed;
using random::uniform_open;

constexpr double kDegToRad = std::numbers::pi / 180.0;
// Capture stamps below 2^62 ns (146 years) are accepted and latencies are capped at
// 2^62 ns, so their sum never overflows int64; wall-clock stamps stay below it until
// the year 2116.
constexpr std::int64_t kMaxStampNs = std::int64_t{1} << 62;
// Tries of the truncated normal before giving up on a negative draw. The mean is >= 0,
// so each try succeeds with probability >= 1/2 and the fallback (0) is never reached in
// practice; the cap only bounds the loop.
constexpr int kMaxTruncatedNormalTries = 64;

double wrap_angle(double a) {
  double r = std::remainder(a, 2.0 * std::numbers::pi);
  if (r <= -std::numbers::pi) r += 2.0 * std::numbers::pi;
  return r;
}

std::string frame_label(const LinkFrame& f) {
  std::ostringstream s;
  s << "link: agent '" << f.detections.agent_id << "' frame " << f.detections.sequence_number;
  return s.str();
}

std::optional<std::string> check_pose(const LinkFrame& f, const char* name, const msg::Pose3& p) {
  for (const auto& [field, value] :
       {std::pair{"x_m", p.x_m}, std::pair{"y_m", p.y_m}, std::pair{"z_m", p.z_m},
        std::pair{"roll_rad", p.roll_rad}, std::pair{"pitch_rad", p.pitch_rad},
        std::pair{"yaw_rad", p.yaw_rad}}) {
    if (!std::isfinite(value)) {
      std::ostringstream s;
      s << frame_label(f) << ": " << name << '.' << field << " = " << value
        << ", expected a finite number; frame rejected";
      return s.str();
    }
  }
  return std::nullopt;
}

std::optional<std::string> check_input(const LinkFrame& f) {
  if (auto e = check_pose(f, "info.shared_pose", f.info.shared_pose)) return e;
  if (auto e = check_pose(f, "detections.sensor_pose", f.detections.sensor_pose)) return e;
  const std::int64_t capture = f.detections.capture_stamp_ns;
  if (capture < 0 || capture >= kMaxStampNs) {
    std::ostringstream s;
    s << frame_label(f) << ": detections.capture_stamp_ns = " << capture
      << ", expected in [0, 2^62); frame rejected";
    return s.str();
  }
  if (f.info.agent_id != f.detections.agent_id) {
    return frame_label(f) + ": info.agent_id '" + f.info.agent_id +
           "' differs from detections.agent_id; frame rejected";
  }
  // What a receiver's bus would refuse is refused here already (scores, sizes, ...).
  if (auto e = msg::validate(f.info)) return frame_label(f) + ": " + *e + "; frame rejected";
  if (auto e = msg::validate(f.detections)) {
    return frame_label(f) + ": " + *e + "; frame rejected";
  }
  return std::nullopt;
}

}  // namespace

void apply_pose_noise(const PoseNoise& noise, msg::Pose3& body_pose, msg::Pose3& sensor_pose) {
  // cos - 1 as -2 sin^2(a/2): exact 0 for a = 0 (a zero error changes no bit) and no
  // cancellation for the sub-degree errors of a sweep.
  const double half_sin = std::sin(0.5 * noise.dyaw_rad);
  const double cos_minus_one = -2.0 * half_sin * half_sin;
  const double sin_a = std::sin(noise.dyaw_rad);
  const double lever_x = sensor_pose.x_m - body_pose.x_m;
  const double lever_y = sensor_pose.y_m - body_pose.y_m;
  sensor_pose.x_m += noise.dx_m + (cos_minus_one * lever_x - sin_a * lever_y);
  sensor_pose.y_m += noise.dy_m + (sin_a * lever_x + cos_minus_one * lever_y);
  body_pose.x_m += noise.dx_m;
  body_pose.y_m += noise.dy_m;
  if (noise.dyaw_rad != 0.0) {
    body_pose.yaw_rad = wrap_angle(body_pose.yaw_rad + noise.dyaw_rad);
    sensor_pose.yaw_rad = wrap_angle(sensor_pose.yaw_rad + noise.dyaw_rad);
  }
}

V2xLink::V2xLink(const LinkConfig& config)
    : config_(config),
      loss_rng_(stream_seed(config.seed, 0)),
      pose_rng_(stream_seed(config.seed, 1)),
      latency_rng_(stream_seed(config.seed, 2)) {
  if (auto error = validate(config_)) throw std::invalid_argument(*error);
}

double V2xLink::draw_jitter_s() {
  const JitterConfig& j = config_.jitter;
  switch (j.kind) {
    case JitterKind::kNone:
      return 0.0;
    case JitterKind::kUniform:
      return j.max_s * uniform_open(latency_rng_);
    case JitterKind::kExponential:
      return -j.mean_s * std::log(uniform_open(latency_rng_));
    case JitterKind::kNormalTruncated:
      for (int i = 0; i < kMaxTruncatedNormalTries; ++i) {
        const double x = j.mean_s + j.stddev_s * standard_normal(latency_rng_);
        if (x >= 0.0) return x;
      }
      return 0.0;
  }
  return 0.0;
}

SubmitResult V2xLink::submit(const LinkFrame& frame) {
  ++counters_.submitted;
  SubmitResult result;
  if (auto error = check_input(frame)) {
    ++counters_.rejected;
    result.status = SubmitStatus::kRejected;
    result.error = std::move(*error);
    return result;
  }

  // Every draw is made before any outcome is used (see the header: fixed draw order).
  const bool lost = uniform_open(loss_rng_) < config_.drop_probability;
  const double n_x = standard_normal(pose_rng_);
  const double n_y = standard_normal(pose_rng_);
  const double n_yaw = standard_normal(pose_rng_);
  const double jitter_s = draw_jitter_s();

  result.noise = {config_.position_noise_m * n_x, config_.position_noise_m * n_y,
                  config_.heading_noise_deg * kDegToRad * n_yaw};
  double latency_s = config_.latency_fixed_s + jitter_s + config_.processing_s;
  if (config_.bandwidth_bps) {
    const double payload_bytes =
        config_.payload_header_bytes + config_.payload_bytes_per_detection *
                                           static_cast<double>(frame.detections.detections.size());
    latency_s += 8.0 * payload_bytes / *config_.bandwidth_bps;
  }
  result.latency_ns = static_cast<std::int64_t>(
      std::min(std::round(latency_s * 1e9), static_cast<double>(kMaxStampNs)));

  if (lost) {
    ++counters_.dropped;
    result.status = SubmitStatus::kDropped;
    return result;
  }

  std::int64_t delivery_ns = frame.detections.capture_stamp_ns + result.latency_ns;
  if (config_.order == DeliveryOrder::kFifo && last_delivery_ns_) {
    delivery_ns = std::max(delivery_ns, *last_delivery_ns_);
  }
  last_delivery_ns_ = std::max(delivery_ns, last_delivery_ns_.value_or(delivery_ns));

  Queued queued{delivery_ns, frame};  // the copy that leaves; `frame` stays clean
  apply_pose_noise(result.noise, queued.frame.info.shared_pose,
                   queued.frame.detections.sensor_pose);
  // Behind every frame due at the same time or earlier: ties keep submission order.
  const auto at =
      std::upper_bound(queue_.begin(), queue_.end(), delivery_ns,
                       [](std::int64_t t, const Queued& q) { return t < q.delivery_ns; });
  queue_.insert(at, std::move(queued));

  result.status = SubmitStatus::kScheduled;
  result.delivery_ns = delivery_ns;
  return result;
}

std::vector<LinkFrame> V2xLink::pop_due(std::int64_t now_ns) {
  std::vector<LinkFrame> out;
  while (!queue_.empty() && queue_.front().delivery_ns <= now_ns) {
    Queued& q = queue_.front();
    q.frame.detections.publish_stamp_ns = q.delivery_ns;
    out.push_back(std::move(q.frame));
    queue_.pop_front();
  }
  counters_.delivered += out.size();
  return out;
}

std::optional<std::int64_t> V2xLink::next_delivery_ns() const {
  if (queue_.empty()) return std::nullopt;
  return queue_.front().delivery_ns;
}

}  // namespace cooperrisk::agents
