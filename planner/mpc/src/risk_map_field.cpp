#include "cooperrisk/planner/risk_map_field.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "cooperrisk/risk/risk_map_builder.hpp"

namespace cooperrisk::planner {
namespace {

std::string str(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

[[noreturn]] void fail(const std::string& field, const std::string& what) {
  throw std::invalid_argument(field + ": " + what);
}

void check_geometry(const msg::RiskMap& map) {
  if (!(map.cell_size_m > 0.0 && std::isfinite(map.cell_size_m))) {
    fail("risk_map.cell_size_m", "must be > 0 and finite (got " + str(map.cell_size_m) + ")");
  }
  if (map.rows == 0) fail("risk_map.rows", "must be > 0");
  if (map.cols == 0) fail("risk_map.cols", "must be > 0");
  if (!std::isfinite(map.origin_x_m)) fail("risk_map.origin_x_m", "non-finite");
  if (!std::isfinite(map.origin_y_m)) fail("risk_map.origin_y_m", "non-finite");
  const std::vector<double>& times = map.step_times_s;
  if (times.empty()) fail("risk_map.step_times_s", "must be non-empty and strictly increasing");
  for (std::size_t k = 0; k < times.size(); ++k) {
    if (!std::isfinite(times[k])) {
      fail("risk_map.step_times_s[" + std::to_string(k) + "]", "non-finite");
    }
    if (k > 0 && !(times[k] > times[k - 1])) {
      fail("risk_map.step_times_s", "must be non-empty and strictly increasing (step " +
                                        std::to_string(k) + ": " + str(times[k]) + " after " +
                                        str(times[k - 1]) + ")");
    }
  }
  const bool is_float = map.encoding == msg::CellEncoding::kFloat32;
  if (!is_float && map.encoding != msg::CellEncoding::kUint16) {
    fail("risk_map.encoding",
         "unknown value " + std::to_string(static_cast<std::uint32_t>(map.encoding)));
  }
  if (!is_float && !(map.scale > 0.0 && std::isfinite(map.scale))) {
    fail("risk_map.scale", "must be > 0 and finite for uint16 cells (got " + str(map.scale) + ")");
  }
  const std::uint64_t held = is_float ? map.cells_f32.size() : map.cells_u16.size();
  if (held != map.declared_cells()) {
    fail(
        is_float ? "risk_map.cells_f32" : "risk_map.cells_u16",
        std::to_string(held) + " cells, geometry declares " + std::to_string(map.declared_cells()));
  }
}

// One interpolation axis at continuous centre coordinate c (c = 0 at the first centre, c = last
// at the last, last = n - 1): corner indices i0, i1 = i0 + step (step 0 for a one-cell axis),
// weight a of i1 and da = d a / d c, 0 where the edge is held (c < 0, c >= last). No branches
// and signed conversions (double to unsigned is a branch on x86-64): it runs twice a call.
struct Axis {
  std::int64_t i0 = 0;
  std::int64_t i1 = 0;
  double a = 0.0;
  double da = 0.0;
};

inline Axis axis(double c, double last, std::int64_t max_i0, std::int64_t step) {
  const double held = std::clamp(c, 0.0, last);
  const std::int64_t i0 = std::min(static_cast<std::int64_t>(held), max_i0);
  return {i0, i0 + step, held - static_cast<double>(i0), (c >= 0.0 && c < last) ? 1.0 : 0.0};
}

}  // namespace

RiskMapField::RiskMapField(const msg::RiskMap& map, const msg::Pose3& frame_pose,
                           double plan_start_offset_s, RiskMapFieldOptions options) {
  check_geometry(map);
  if (!std::isfinite(frame_pose.x_m) || !std::isfinite(frame_pose.y_m) ||
      !std::isfinite(frame_pose.yaw_rad)) {
    fail("frame_pose", "non-finite");
  }
  if (!std::isfinite(plan_start_offset_s)) fail("plan_start_offset_s", "non-finite");
  if (options.non_finite_value &&
      !(*options.non_finite_value > 0.0 && std::isfinite(*options.non_finite_value))) {
    fail("options.non_finite_value",
         "must be > 0 and finite (got " + str(*options.non_finite_value) + ")");
  }

  cells_ = risk::decode_cells(map);
  double max_finite = -std::numeric_limits<double>::infinity();
  for (const double v : cells_) {
    if (std::isfinite(v)) {
      max_finite = std::max(max_finite, v);
    } else {
      ++non_finite_cells_;
    }
  }
  if (options.non_finite_value) {
    non_finite_value_ = *options.non_finite_value;
  } else if (non_finite_cells_ == cells_.size()) {
    fail("risk_map.cells", "no finite value (" + std::to_string(non_finite_cells_) +
                               " non-finite cells; set non_finite_value)");
  } else if (non_finite_cells_ > 0 && !(max_finite > 0.0)) {
    // A NaN cell read as 0 would be the safest place on the map: refuse instead.
    fail("risk_map.cells", std::to_string(non_finite_cells_) +
                               " non-finite cells and no finite cell > 0 to replace them with "
                               "(set non_finite_value)");
  } else {
    non_finite_value_ = max_finite;
  }
  if (non_finite_cells_ > 0) {
    for (double& v : cells_) {
      if (!std::isfinite(v)) v = non_finite_value_;
    }
  }

  step_times_s_ = map.step_times_s;
  rows_ = map.rows;
  cols_ = map.cols;
  rows_d_ = static_cast<double>(rows_);
  cols_d_ = static_cast<double>(cols_);
  max_row0_ = rows_ > 1 ? static_cast<std::int64_t>(rows_) - 2 : 0;
  max_col0_ = cols_ > 1 ? static_cast<std::int64_t>(cols_) - 2 : 0;
  origin_x_m_ = map.origin_x_m;
  origin_y_m_ = map.origin_y_m;
  inv_cell_ = 1.0 / map.cell_size_m;
  frame_x_m_ = frame_pose.x_m;
  frame_y_m_ = frame_pose.y_m;
  cos_yaw_ = std::cos(frame_pose.yaw_rad);
  sin_yaw_ = std::sin(frame_pose.yaw_rad);
  offset_s_ = plan_start_offset_s;
}

RiskSample RiskMapField::evaluate(const EgoPose& ego, double t_s) const {
  // Grid coordinates in cells from the grid's corner: p_map = R(-yaw) (p - t).
  const double dx = ego.x_m - frame_x_m_;
  const double dy = ego.y_m - frame_y_m_;
  const double u = (cos_yaw_ * dx + sin_yaw_ * dy - origin_x_m_) * inv_cell_;
  const double v = (-sin_yaw_ * dx + cos_yaw_ * dy - origin_y_m_) * inv_cell_;
  if (!(u >= 0.0 && u < cols_d_ && v >= 0.0 && v < rows_d_)) return {};  // also NaN
  const Axis ax = axis(u - 0.5, cols_d_ - 1.0, max_col0_, cols_ > 1 ? 1 : 0);
  const Axis ay = axis(v - 0.5, rows_d_ - 1.0, max_row0_, rows_ > 1 ? 1 : 0);

  // Steps k and k + 1 with weight w of k + 1; a NaN time fails the first test (first step).
  const double tau = t_s + offset_s_;
  std::size_t k = 0;
  double w = 0.0;
  if (tau > step_times_s_.front()) {
    if (tau >= step_times_s_.back()) {
      k = step_times_s_.size() - 1;
    } else {
      const auto next = std::upper_bound(step_times_s_.begin(), step_times_s_.end(), tau);
      k = static_cast<std::size_t>(next - step_times_s_.begin()) - 1;
      w = (tau - step_times_s_[k]) / (step_times_s_[k + 1] - step_times_s_[k]);
    }
  }

  const auto cols = static_cast<std::int64_t>(cols_);
  const std::int64_t plane = static_cast<std::int64_t>(rows_) * cols;
  const std::int64_t r0 = ay.i0 * cols;
  const std::int64_t r1 = ay.i1 * cols;
  double value = 0.0;
  double du = 0.0;
  double dv = 0.0;
  const auto add_step = [&](std::size_t step, double weight) {
    const double* c = cells_.data() + static_cast<std::int64_t>(step) * plane;
    const double c00 = c[r0 + ax.i0];
    const double c01 = c[r0 + ax.i1];
    const double c10 = c[r1 + ax.i0];
    const double c11 = c[r1 + ax.i1];
    const double low = c00 + ax.a * (c01 - c00);   // along x at row i0
    const double high = c10 + ax.a * (c11 - c10);  // along x at row i1
    value += weight * (low + ay.a * (high - low));
    du += weight * ax.da * ((c01 - c00) + ay.a * ((c11 - c10) - (c01 - c00)));
    dv += weight * ay.da * (high - low);
  };
  add_step(k, 1.0 - w);
  if (w > 0.0) add_step(k + 1, w);

  // Map-frame gradient per metre, rotated back to the world frame: R(yaw) g.
  const double gx = du * inv_cell_;
  const double gy = dv * inv_cell_;
  RiskSample s;
  s.value = value;
  s.d_x = cos_yaw_ * gx - sin_yaw_ * gy;
  s.d_y = sin_yaw_ * gx + cos_yaw_ * gy;
  return s;
}

}  // namespace cooperrisk::planner
