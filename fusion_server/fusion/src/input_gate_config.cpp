#include "cooperrisk/fusion/input_gate_config.hpp"

#include <cmath>

#include "config_checks.hpp"

namespace cooperrisk::fusion {
namespace {

using detail::non_negative_finite;
using detail::positive_finite;

std::string problem(const char* key, double value, const char* expected) {
  return detail::config_problem("input_gate", key, value, expected);
}

}  // namespace

std::optional<std::string> validate(const InputGateConfig& c) {
  if (!positive_finite(c.max_age_s)) return problem("max_age_s", c.max_age_s, "finite and > 0");
  if (!non_negative_finite(c.max_future_s)) {
    return problem("max_future_s", c.max_future_s, "finite and >= 0");
  }
  if (!positive_finite(c.min_size_m)) {
    return problem("min_size_m", c.min_size_m, "finite and > 0");
  }
  if (!(std::isfinite(c.max_size_m) && c.max_size_m > c.min_size_m)) {
    return problem("max_size_m", c.max_size_m, "finite and > min_size_m");
  }
  if (!positive_finite(c.max_speed_mps)) {
    return problem("max_speed_mps", c.max_speed_mps, "finite and > 0");
  }
  if (!non_negative_finite(c.pose_jump_allowance_m)) {
    return problem("pose_jump_allowance_m", c.pose_jump_allowance_m, "finite and >= 0");
  }
  if (!non_negative_finite(c.sensor_range_margin_m)) {
    return problem("sensor_range_margin_m", c.sensor_range_margin_m, "finite and >= 0");
  }
  if (!positive_finite(c.agent_timeout_s)) {
    return problem("agent_timeout_s", c.agent_timeout_s, "finite and > 0");
  }
  if (c.max_agents < 1) {
    return problem("max_agents", static_cast<double>(c.max_agents), ">= 1");
  }
  return std::nullopt;
}

}  // namespace cooperrisk::fusion
