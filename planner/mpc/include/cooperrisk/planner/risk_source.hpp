#pragma once
// What the planner's cost reads: the risk V^h of the ego at a world-frame pose at a time
// (paper Eq. 16), with its gradient. Two implementations: RiskMapField samples a received
// msg::RiskMap (the contract between processes), AnalyticRisk evaluates the risk
// service's field at the point itself (one process only).
//
// Frame and units: world frame (metres, x east, y north, yaw CCW from +x, rad); t_s is
// seconds after the plan's start (the planner's now). Values are the risk field's units.
// Threading: implementations are immutable after construction; evaluate() is const and
// safe to call from several threads.

namespace cooperrisk::planner {

/// The ego as the risk sees it: where, heading where, how fast.
struct EgoPose {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
  double speed_mps = 0.0;
};

/// A risk value and its partial derivatives with respect to the EgoPose fields. A source
/// that does not depend on heading or speed (a map) reports 0 for those.
struct RiskSample {
  double value = 0.0;
  double d_x = 0.0;
  double d_y = 0.0;
  double d_yaw = 0.0;
  double d_speed = 0.0;
};

class RiskSource {
 public:
  virtual ~RiskSource() = default;
  /// The risk at `ego` at time `t_s` after the plan's start. Always finite.
  [[nodiscard]] virtual RiskSample evaluate(const EgoPose& ego, double t_s) const = 0;
};

}  // namespace cooperrisk::planner
