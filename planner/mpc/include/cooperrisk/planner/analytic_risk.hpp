#pragma once
// The risk service's analytic field as the planner's RiskSource (one process only): the
// expected risk at the ego's own trajectory points with exact gradients in position,
// heading and speed (risk::RiskQuery), instead of a sampled map.
//
// Frames: the predictions are in the ego frame whose world pose is `frame_pose` (only x,
// y, yaw are used); evaluate(ego, t) reads the predictions at t + plan_start_offset_s
// (plan start stamp minus prediction stamp [s]).

#include <memory>

#include "cooperrisk/msg/geometry.hpp"
#include "cooperrisk/planner/risk_source.hpp"
#include "cooperrisk/risk/risk_query.hpp"

namespace cooperrisk::planner {

class AnalyticRisk final : public RiskSource {
 public:
  /// Throws std::invalid_argument for a non-finite pose or offset.
  AnalyticRisk(std::shared_ptr<const risk::RiskQuery> query, const msg::Pose3& frame_pose,
               double plan_start_offset_s);

  [[nodiscard]] RiskSample evaluate(const EgoPose& ego, double t_s) const override;

 private:
  std::shared_ptr<const risk::RiskQuery> query_;
  double x_m_, y_m_, yaw_rad_, cos_, sin_, offset_s_;
};

}  // namespace cooperrisk::planner
