#include "object_state.hpp"

#include <cmath>

namespace cooperrisk::prediction::detail {
namespace {

constexpr std::int64_t kNsPerS = 1'000'000'000;
// Look-back of the motion features: two 2 Hz samples.
constexpr double kLookBackS = 1.0;
// A shorter baseline makes the finite differences too noisy to use.
constexpr double kMinBaselineS = 0.4;

// The history sample closest to kLookBackS before `stamp_ns` (and at least
// kMinBaselineS before it), or nullptr.
const msg::TrackState* look_back_sample(const std::vector<msg::TrackState>& history,
                                        std::int64_t stamp_ns) {
  const msg::TrackState* best = nullptr;
  double best_error = 0.0;
  for (const msg::TrackState& h : history) {
    const double age = static_cast<double>(stamp_ns - h.stamp_ns) / kNsPerS;
    if (age < kMinBaselineS) continue;
    const double error = std::abs(age - kLookBackS);
    if (best == nullptr || error < best_error) {
      best = &h;
      best_error = error;
    }
  }
  return best;
}

}  // namespace

ObjectState make_object_state(const msg::TrackedObject& o, std::int64_t stamp_ns,
                              const EgoFrame& frame, double min_speed_for_heading_mps) {
  ObjectState s;
  s.position = frame.to_world({o.box.x_m, o.box.y_m});
  s.heading_rad = frame.heading_to_world(motion_heading(o, min_speed_for_heading_mps));
  s.speed_mps = std::hypot(o.vx_mps, o.vy_mps);
  s.half_length_m = o.box.length_m / 2.0;
  s.group = class_group(o.object_class);
  s.recent_positions.push_back(s.position);
  if (const msg::TrackState* h = look_back_sample(o.history, stamp_ns)) {
    const double dt = static_cast<double>(stamp_ns - h->stamp_ns) / kNsPerS;
    s.yaw_rate_radps = wrap_angle(o.box.yaw_rad - h->yaw_rad) / dt;
    s.accel_mps2 = (s.speed_mps - std::hypot(h->vx_mps, h->vy_mps)) / dt;
  }
  for (const msg::TrackState& h : o.history) {
    const double age = static_cast<double>(stamp_ns - h.stamp_ns) / kNsPerS;
    if (age > 0.0 && age <= kLookBackS + 0.01)
      s.recent_positions.push_back(frame.to_world({h.x_m, h.y_m}));
  }
  return s;
}

}  // namespace cooperrisk::prediction::detail
