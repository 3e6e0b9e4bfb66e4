#include "cooperrisk/planner/analytic_risk.hpp"

#include <cmath>
#include <stdexcept>

#include "angle.hpp"

namespace cooperrisk::planner {

AnalyticRisk::AnalyticRisk(std::shared_ptr<const risk::RiskQuery> query,
                           const msg::Pose3& frame_pose, double plan_start_offset_s)
    : query_(std::move(query)),
      x_m_(frame_pose.x_m),
      y_m_(frame_pose.y_m),
      yaw_rad_(frame_pose.yaw_rad),
      cos_(std::cos(frame_pose.yaw_rad)),
      sin_(std::sin(frame_pose.yaw_rad)),
      offset_s_(plan_start_offset_s) {
  if (!query_) throw std::invalid_argument("analytic risk: no query");
  if (!std::isfinite(x_m_) || !std::isfinite(y_m_) || !std::isfinite(yaw_rad_))
    throw std::invalid_argument("analytic risk: frame_pose: non-finite");
  if (!std::isfinite(offset_s_))
    throw std::invalid_argument("analytic risk: plan_start_offset_s: non-finite");
}

RiskSample AnalyticRisk::evaluate(const EgoPose& ego, double t_s) const {
  const double dx = ego.x_m - x_m_;
  const double dy = ego.y_m - y_m_;
  const risk::EgoState local{cos_ * dx + sin_ * dy, -sin_ * dx + cos_ * dy,
                             detail::wrap_angle(ego.yaw_rad - yaw_rad_), ego.speed_mps};
  const risk::RiskGradient g = query_->evaluate(local, t_s + offset_s_);
  // Back to the world frame: d/dworld = R(yaw) d/dlocal.
  return {g.value, cos_ * g.d_x - sin_ * g.d_y, sin_ * g.d_x + cos_ * g.d_y, g.d_heading,
          g.d_speed};
}

}  // namespace cooperrisk::planner
