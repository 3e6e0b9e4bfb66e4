#include "cooperrisk/fusion/fusion_config.hpp"

#include <cmath>

#include "config_checks.hpp"

namespace cooperrisk::fusion {
namespace {

using detail::in_range;
using detail::positive_finite;

std::string problem(const char* key, double value, const char* expected) {
  return detail::config_problem("fusion", key, value, expected);
}

std::optional<std::string> check_range(const EvaluationRange& r) {
  if (!std::isfinite(r.min_x_m)) return problem("evaluation_range.min_x_m", r.min_x_m, "finite");
  if (!(std::isfinite(r.max_x_m) && r.max_x_m > r.min_x_m)) {
    return problem("evaluation_range.max_x_m", r.max_x_m, "finite and > min_x_m");
  }
  if (!std::isfinite(r.min_y_m)) return problem("evaluation_range.min_y_m", r.min_y_m, "finite");
  if (!(std::isfinite(r.max_y_m) && r.max_y_m > r.min_y_m)) {
    return problem("evaluation_range.max_y_m", r.max_y_m, "finite and > min_y_m");
  }
  return std::nullopt;
}

std::optional<std::string> check_oversize(const OversizeLimits& o) {
  if (!positive_finite(o.max_length_m)) {
    return problem("oversize.max_length_m", o.max_length_m, "finite and > 0");
  }
  if (!positive_finite(o.max_width_m)) {
    return problem("oversize.max_width_m", o.max_width_m, "finite and > 0");
  }
  if (!positive_finite(o.max_height_m)) {
    return problem("oversize.max_height_m", o.max_height_m, "finite and > 0");
  }
  return std::nullopt;
}

std::optional<std::string> check_ego_footprint(const EgoFootprint& e) {
  if (!positive_finite(e.length_m)) {
    return problem("ego_footprint.length_m", e.length_m, "finite and > 0");
  }
  if (!positive_finite(e.width_m)) {
    return problem("ego_footprint.width_m", e.width_m, "finite and > 0");
  }
  if (!(std::isfinite(e.margin_m) && e.margin_m >= 0.0)) {
    return problem("ego_footprint.margin_m", e.margin_m, "finite and >= 0");
  }
  return std::nullopt;
}

}  // namespace

std::optional<std::string> validate(const FusionConfig& c) {
  if (!positive_finite(c.communication_range_m)) {
    return problem("communication_range_m", c.communication_range_m, "finite and > 0");
  }
  if (!in_range(c.score_threshold, 0.0, 1.0)) {
    return problem("score_threshold", c.score_threshold, "in [0, 1]");
  }
  if (!(c.nms_iou_threshold > 0.0 && c.nms_iou_threshold <= 1.0)) {
    return problem("nms_iou_threshold", c.nms_iou_threshold, "in (0, 1]");
  }
  if (auto e = check_range(c.evaluation_range)) return e;
  if (auto e = check_oversize(c.oversize)) return e;
  if (auto e = check_ego_footprint(c.ego_footprint)) return e;
  if (!in_range(c.max_propagation_s, 0.0, 10.0)) {
    return problem("max_propagation_s", c.max_propagation_s, "in [0, 10]");
  }
  return std::nullopt;
}

}  // namespace cooperrisk::fusion
