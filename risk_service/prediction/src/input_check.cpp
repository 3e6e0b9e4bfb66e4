#include "cooperrisk/prediction/input_check.hpp"

#include <cmath>
#include <sstream>

namespace cooperrisk::prediction {
namespace {

std::string describe(std::uint32_t id, const std::string& field, double value,
                     const char* expected) {
  std::ostringstream s;
  s << "object " << id << ": " << field << " = " << value << ", expected " << expected;
  return s.str();
}

struct Field {
  const char* name;
  double value;
};

std::optional<std::string> first_non_finite(std::uint32_t id, const std::string& prefix,
                                            std::initializer_list<Field> fields) {
  for (const Field& f : fields) {
    if (!std::isfinite(f.value)) return describe(id, prefix + f.name, f.value, "a finite number");
  }
  return std::nullopt;
}

}  // namespace

std::optional<std::string> check_object(const msg::TrackedObject& o) {
  const msg::Box3& b = o.box;
  if (auto e = first_non_finite(o.track_id, "box.",
                                {{"x_m", b.x_m},
                                 {"y_m", b.y_m},
                                 {"yaw_rad", b.yaw_rad},
                                 {"length_m", b.length_m},
                                 {"width_m", b.width_m}})) {
    return e;
  }
  if (!(b.length_m >= 0.0)) return describe(o.track_id, "box.length_m", b.length_m, ">= 0");
  if (!(b.width_m >= 0.0)) return describe(o.track_id, "box.width_m", b.width_m, ">= 0");
  if (auto e = first_non_finite(o.track_id, "",
                                {{"vx_mps", o.vx_mps},
                                 {"vy_mps", o.vy_mps},
                                 {"ax_mps2", o.ax_mps2},
                                 {"ay_mps2", o.ay_mps2},
                                 {"yaw_rate_radps", o.yaw_rate_radps}})) {
    return e;
  }
  for (std::size_t i = 0; i < o.covariance.size(); ++i) {
    if (!std::isfinite(o.covariance[i])) {
      return describe(o.track_id, "covariance[" + std::to_string(i) + "]", o.covariance[i],
                      "a finite number");
    }
  }
  for (std::size_t i = 0; i < o.history.size(); ++i) {
    const msg::TrackState& h = o.history[i];
    const std::string prefix = "history[" + std::to_string(i) + "].";
    if (auto e = first_non_finite(o.track_id, prefix,
                                  {{"x_m", h.x_m},
                                   {"y_m", h.y_m},
                                   {"yaw_rad", h.yaw_rad},
                                   {"vx_mps", h.vx_mps},
                                   {"vy_mps", h.vy_mps}})) {
      return e;
    }
  }
  return std::nullopt;
}

void append_error(std::string& errors, const std::string& problem) {
  if (!errors.empty()) errors += "; ";
  errors += problem;
}

}  // namespace cooperrisk::prediction
