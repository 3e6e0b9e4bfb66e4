#include "cooperrisk/risk/risk_config.hpp"

#include <cmath>
#include <sstream>

namespace cooperrisk::risk {
namespace {

// Written so that NaN fails every check.
bool in_range(double x, double lo, double hi) { return x >= lo && x <= hi; }
bool positive_finite(double x) { return x > 0.0 && std::isfinite(x); }
bool non_negative_finite(double x) { return x >= 0.0 && std::isfinite(x); }

std::string problem(const char* prefix, const std::string& key, double value,
                    const char* expected) {
  std::ostringstream s;
  s << prefix << key << " = " << value << ", expected " << expected;
  return s.str();
}

std::optional<std::string> field_problem(const char* key, double value, const char* expected) {
  return problem("risk.", key, value, expected);
}

std::optional<std::string> validate_masses(const MassConfig& m) {
  const std::pair<const char*, double> masses[] = {
      {"masses.car_kg", m.car_kg},         {"masses.truck_kg", m.truck_kg},
      {"masses.bus_kg", m.bus_kg},         {"masses.motorcycle_kg", m.motorcycle_kg},
      {"masses.cyclist_kg", m.cyclist_kg}, {"masses.pedestrian_kg", m.pedestrian_kg}};
  for (const auto& [key, value] : masses) {
    if (!positive_finite(value)) return field_problem(key, value, "finite and > 0");
  }
  return std::nullopt;
}

}  // namespace

std::optional<std::string> validate(const RiskFieldConfig& c) {
  // The paper asks for positive c0..c4; c0 = 0 or c3 = 0 still give a usable field
  // (no speed dependence), a negative value would make V negative or grow with distance.
  const std::pair<const char*, double> gains[] = {{"c0", c.c0}, {"c3", c.c3}};
  for (const auto& [key, value] : gains) {
    if (!non_negative_finite(value)) return field_problem(key, value, ">= 0");
  }
  const std::pair<const char*, double> weights[] = {{"c1", c.c1}, {"c2", c.c2}, {"c4", c.c4}};
  for (const auto& [key, value] : weights) {
    if (!positive_finite(value)) return field_problem(key, value, "finite and > 0");
  }
  if (!positive_finite(c.softening_m)) {
    return field_problem("softening_m", c.softening_m, "finite and > 0");
  }
  if (auto p = validate_masses(c.masses)) return p;
  if (!positive_finite(c.ego_mass_kg)) {
    return field_problem("ego_mass_kg", c.ego_mass_kg, "finite and > 0");
  }
  if (c.severity != SeverityForm::kPaper && c.severity != SeverityForm::kEgoDeltaV) {
    return field_problem("severity", static_cast<double>(c.severity), "paper or ego_delta_v");
  }
  if (c.exposure != ExposureForm::kPaper && c.exposure != ExposureForm::kObjectFrame) {
    return field_problem("exposure", static_cast<double>(c.exposure), "paper or object_frame");
  }
  if (c.expectation != ExpectationMethod::kExact && c.expectation != ExpectationMethod::kFast) {
    return field_problem("expectation", static_cast<double>(c.expectation), "exact or fast");
  }
  if (c.exact_nodes < 4 || c.exact_nodes > 256) {
    return field_problem("exact_nodes", c.exact_nodes, "in [4, 256]");
  }
  if (!(c.current_sigma_m > 0.0 && c.current_sigma_m <= 100.0)) {
    return field_problem("current_sigma_m", c.current_sigma_m, "in (0, 100]");
  }
  return std::nullopt;
}

std::optional<std::string> validate(const RiskMapConfig& c) {
  constexpr const char* kPrefix = "risk_map.";
  if (!std::isfinite(c.origin_x_m)) return problem(kPrefix, "origin_x_m", c.origin_x_m, "finite");
  if (!std::isfinite(c.origin_y_m)) return problem(kPrefix, "origin_y_m", c.origin_y_m, "finite");
  if (!(c.cell_size_m > 0.0 && c.cell_size_m <= 100.0)) {
    return problem(kPrefix, "cell_size_m", c.cell_size_m, "in (0, 100]");
  }
  // 4096 x 4096 cells per step is far beyond any display and keeps sizes in 32 bits.
  if (c.cols < 1 || c.cols > 4096) return problem(kPrefix, "cols", c.cols, "in [1, 4096]");
  if (c.rows < 1 || c.rows > 4096) return problem(kPrefix, "rows", c.rows, "in [1, 4096]");
  if (c.step_times_s.empty() || c.step_times_s.size() > 64) {
    return problem(kPrefix, "step_times_s.size()", static_cast<double>(c.step_times_s.size()),
                   "in [1, 64]");
  }
  for (std::size_t i = 0; i < c.step_times_s.size(); ++i) {
    const double t = c.step_times_s[i];
    const bool ascending = i == 0 || t > c.step_times_s[i - 1];
    if (!(in_range(t, 0.0, 3600.0) && ascending)) {
      return problem(kPrefix, "step_times_s[" + std::to_string(i) + "]", t,
                     "in [0, 3600] and above the previous time");
    }
  }
  if (c.encoding != MapEncoding::kFloat32 && c.encoding != MapEncoding::kUint16) {
    return problem(kPrefix, "encoding", static_cast<double>(c.encoding), "float32 or uint16");
  }
  if (!(c.truncation_fraction >= 0.0 && c.truncation_fraction < 1.0)) {
    return problem(kPrefix, "truncation_fraction", c.truncation_fraction, "in [0, 1)");
  }
  if (c.threads < 1 || c.threads > 64) return problem(kPrefix, "threads", c.threads, "in [1, 64]");
  return std::nullopt;
}

}  // namespace cooperrisk::risk
