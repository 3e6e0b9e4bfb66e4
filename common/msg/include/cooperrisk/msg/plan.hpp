#pragma once
// v2x/plan: the planned trajectory of one ego.

#include <cstdint>
#include <string>
#include <vector>

namespace cooperrisk::msg {

enum class PlanStatus : std::uint32_t { kOk, kFallback, kFailed };

/// One planned state: path frame (s, v, l, phi) and its world-frame pose.
struct PlanState {
  double t_s = 0.0;
  double s_m = 0.0;
  double v_mps = 0.0;
  double l_m = 0.0;
  double phi_rad = 0.0;
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
  bool operator==(const PlanState&) const = default;
};

struct PlanControl {
  double accel_mps2 = 0.0;
  double steer_rad = 0.0;
  bool operator==(const PlanControl&) const = default;
};

/// A named term of the plan's cost (e.g. "risk", "tracking").
struct CostTerm {
  std::string name;
  double value = 0.0;
  bool operator==(const CostTerm&) const = default;
};

/// Keyed by `ego_id`.
struct Plan {
  std::string ego_id;
  std::int64_t stamp_ns = 0;
  std::int64_t capture_stamp_ns = 0;
  PlanStatus status = PlanStatus::kOk;
  std::string route;
  std::uint32_t iterations = 0;
  double solve_time_s = 0.0;
  std::vector<PlanState> states;
  std::vector<PlanControl> controls;
  std::vector<CostTerm> costs;
  bool operator==(const Plan&) const = default;
};

}  // namespace cooperrisk::msg
