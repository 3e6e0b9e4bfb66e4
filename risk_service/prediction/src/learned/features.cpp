#include <algorithm>
#include <cmath>

#include "../forecast.hpp"
#include "cooperrisk/prediction/learned_features.hpp"

namespace cooperrisk::prediction::learned {

AgentFrame agent_frame(const msg::TrackedObject& o) {
  return {o.box.x_m, o.box.y_m, detail::motion_heading(o, kMinSpeedForHeadingMps)};
}

std::array<double, 2> to_agent(const AgentFrame& f, double x_m, double y_m) {
  const double c = std::cos(f.heading_rad);
  const double s = std::sin(f.heading_rad);
  const double dx = x_m - f.x_m;
  const double dy = y_m - f.y_m;
  return {c * dx + s * dy, -s * dx + c * dy};
}

std::array<float, kHistorySteps * kStepFeatures> history_features(const msg::TrackedObject& o,
                                                                  const AgentFrame& f) {
  std::array<float, kHistorySteps * kStepFeatures> out{};
  const double c = std::cos(f.heading_rad);
  const double s = std::sin(f.heading_rad);
  const std::size_t n = std::min<std::size_t>(o.history.size(), kHistorySteps);
  const std::size_t first = o.history.size() - n;
  const int first_row = kHistorySteps - static_cast<int>(n);
  const bool pedestrian = o.object_class == msg::ObjectClass::kPedestrian;
  const bool cyclist = o.object_class == msg::ObjectClass::kCyclist;
  double prev_vx = 0.0;
  double prev_vy = 0.0;
  std::int64_t prev_stamp = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const msg::TrackState& h = o.history[first + i];
    float* row = out.data() + (first_row + static_cast<int>(i)) * kStepFeatures;
    const auto p = to_agent(f, h.x_m, h.y_m);
    const double vx = c * h.vx_mps + s * h.vy_mps;
    const double vy = -s * h.vx_mps + c * h.vy_mps;
    double ax = 0.0;
    double ay = 0.0;
    if (i > 0) {
      const double dt = h.stamp_ns > prev_stamp
                            ? 1e-9 * static_cast<double>(h.stamp_ns - prev_stamp)
                            : kStepPeriodS;
      ax = (vx - prev_vx) / dt;
      ay = (vy - prev_vy) / dt;
    }
    row[0] = static_cast<float>(p[0]) / kPositionScale;
    row[1] = static_cast<float>(p[1]) / kPositionScale;
    row[2] = static_cast<float>(std::cos(h.yaw_rad - f.heading_rad));
    row[3] = static_cast<float>(std::sin(h.yaw_rad - f.heading_rad));
    row[4] = static_cast<float>(vx) / kVelocityScale;
    row[5] = static_cast<float>(vy) / kVelocityScale;
    row[6] = std::clamp(static_cast<float>(ax) / kAccelerationScale, -4.0F, 4.0F);
    row[7] = std::clamp(static_cast<float>(ay) / kAccelerationScale, -4.0F, 4.0F);
    row[8] = static_cast<float>(o.box.length_m) / kSizeScale;
    row[9] = static_cast<float>(o.box.width_m) / kSizeScale;
    row[10] = pedestrian ? 1.0F : 0.0F;
    row[11] = cyclist ? 1.0F : 0.0F;
    row[12] = 1.0F;
    prev_vx = vx;
    prev_vy = vy;
    prev_stamp = h.stamp_ns;
  }
  return out;
}

std::array<float, kSceneFeatures> scene_features(const AgentFrame& f) {
  return {static_cast<float>(f.x_m) / kScenePositionScale,
          static_cast<float>(f.y_m) / kScenePositionScale,
          static_cast<float>(std::cos(f.heading_rad)), static_cast<float>(std::sin(f.heading_rad))};
}

GaussianStep decode_step(const float* raw) {
  return {raw[0] * kOutputScale, raw[1] * kOutputScale,
          std::clamp(raw[2], kLogSigmaMin, kLogSigmaMax),
          std::clamp(raw[3], kLogSigmaMin, kLogSigmaMax), std::clamp(raw[4], -kRhoMax, kRhoMax)};
}

msg::PredictedMode to_ego_mode(const std::array<GaussianStep, kFutureSteps>& steps,
                               const AgentFrame& f, double weight) {
  const double c = std::cos(f.heading_rad);
  const double s = std::sin(f.heading_rad);
  msg::PredictedMode mode;
  mode.weight = weight;
  mode.steps.reserve(kFutureSteps);
  double prev_x = f.x_m;
  double prev_y = f.y_m;
  double heading = f.heading_rad;
  for (int k = 0; k < kFutureSteps; ++k) {
    const GaussianStep& g = steps[static_cast<std::size_t>(k)];
    const double x = f.x_m + c * g.mu_x_m - s * g.mu_y_m;
    const double y = f.y_m + s * g.mu_x_m + c * g.mu_y_m;
    // Sigma_ego = R Sigma_agent R^T.
    const double sx = std::exp(g.log_sigma_x);
    const double sy = std::exp(g.log_sigma_y);
    const double sxy = g.rho * sx * sy;
    const double xx = c * c * sx * sx - 2.0 * c * s * sxy + s * s * sy * sy;
    const double yy = s * s * sx * sx + 2.0 * c * s * sxy + c * c * sy * sy;
    const double xy = c * s * (sx * sx - sy * sy) + (c * c - s * s) * sxy;
    const double sigma_x = std::sqrt(xx);
    const double sigma_y = std::sqrt(yy);
    const double travel = std::hypot(x - prev_x, y - prev_y);
    if (travel > kMinTravelForHeadingM) heading = std::atan2(y - prev_y, x - prev_x);
    mode.steps.push_back({detail::step_time_s(k), x, y, sigma_x, sigma_y,
                          std::clamp(xy / (sigma_x * sigma_y), -0.999, 0.999),
                          detail::wrap_angle(heading), travel / kStepPeriodS});
    prev_x = x;
    prev_y = y;
  }
  return mode;
}

}  // namespace cooperrisk::prediction::learned
