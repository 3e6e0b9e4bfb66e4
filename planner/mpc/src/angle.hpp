#pragma once
#include <cmath>
#include <numbers>

namespace cooperrisk::planner::detail {

/// `a` [rad] wrapped into [-pi, pi].
[[nodiscard]] inline double wrap_angle(double a) {
  return std::remainder(a, 2.0 * std::numbers::pi);
}

}  // namespace cooperrisk::planner::detail
