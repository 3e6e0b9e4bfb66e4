#include "cooperrisk/agents/link_config.hpp"

#include <cmath>
#include <sstream>

namespace cooperrisk::agents {
namespace {

// A link slower than a minute is a misconfiguration (ms written as s), not a network.
constexpr double kMaxLatencyS = 60.0;

// Written so that NaN fails every check.
bool in_range(double x, double lo, double hi) { return x >= lo && x <= hi; }

std::string problem(const char* key, double value, const char* expected) {
  std::ostringstream s;
  s << "link." << key << " = " << value << ", expected " << expected;
  return s.str();
}

}  // namespace

LinkConfig LinkConfig::perfect() {
  LinkConfig c;
  c.latency_fixed_s = 0.0;
  c.jitter = JitterConfig{};
  c.bandwidth_bps.reset();
  c.processing_s = 0.0;
  c.drop_probability = 0.0;
  c.position_noise_m = 0.0;
  c.heading_noise_deg = 0.0;
  return c;
}

std::optional<std::string> validate(const LinkConfig& c) {
  if (!in_range(c.latency_fixed_s, 0.0, kMaxLatencyS)) {
    return problem("latency_fixed_s", c.latency_fixed_s, "in [0, 60]");
  }
  const JitterConfig& j = c.jitter;
  if (!in_range(j.max_s, 0.0, kMaxLatencyS)) return problem("jitter.max_s", j.max_s, "in [0, 60]");
  if (!in_range(j.mean_s, 0.0, kMaxLatencyS)) {
    return problem("jitter.mean_s", j.mean_s, "in [0, 60]");
  }
  if (!in_range(j.stddev_s, 0.0, kMaxLatencyS)) {
    return problem("jitter.stddev_s", j.stddev_s, "in [0, 60]");
  }
  switch (j.kind) {
    case JitterKind::kNone:
    case JitterKind::kUniform:
    case JitterKind::kNormalTruncated:
    case JitterKind::kExponential:
      break;
    default:
      return problem("jitter.kind", static_cast<double>(j.kind),
                     "none, uniform, normal_truncated or exponential");
  }
  if (c.bandwidth_bps && !(*c.bandwidth_bps > 0.0 && std::isfinite(*c.bandwidth_bps))) {
    return problem("bandwidth_bps", *c.bandwidth_bps, "finite and > 0, or null");
  }
  if (!(c.payload_header_bytes >= 0.0 && std::isfinite(c.payload_header_bytes))) {
    return problem("payload_header_bytes", c.payload_header_bytes, "finite and >= 0");
  }
  if (!(c.payload_bytes_per_detection >= 0.0 && std::isfinite(c.payload_bytes_per_detection))) {
    return problem("payload_bytes_per_detection", c.payload_bytes_per_detection, "finite and >= 0");
  }
  if (!in_range(c.processing_s, 0.0, kMaxLatencyS)) {
    return problem("processing_s", c.processing_s, "in [0, 60]");
  }
  if (!in_range(c.drop_probability, 0.0, 1.0)) {
    return problem("drop_probability", c.drop_probability, "in [0, 1]");
  }
  if (!in_range(c.position_noise_m, 0.0, 100.0)) {
    return problem("position_noise_m", c.position_noise_m, "in [0, 100]");
  }
  if (!in_range(c.heading_noise_deg, 0.0, 180.0)) {
    return problem("heading_noise_deg", c.heading_noise_deg, "in [0, 180]");
  }
  if (c.order != DeliveryOrder::kFifo && c.order != DeliveryOrder::kAllowReordering) {
    return problem("order", static_cast<double>(c.order), "fifo or reorder");
  }
  return std::nullopt;
}

}  // namespace cooperrisk::agents
