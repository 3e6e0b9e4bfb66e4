#pragma once
// RiskMapField: the planner's RiskSource over a received msg::RiskMap.
//
// Space: bilinear interpolation between cell CENTRES (cell (row, col) has its centre at
// (origin_x_m + (col + 0.5) cell_size_m, origin_y_m + (row + 0.5) cell_size_m) in the
// map frame), with the exact gradient of that interpolant (piecewise: continuous value,
// gradient constant in x within a quad of four centres, likewise y; on a centre line the
// quad above/right is used). In the outer half cell, between the outermost centres and
// the grid edge, the edge values are held (gradient 0 normal to the edge). Outside the grid
// (x_map outside [origin_x_m, origin_x_m + cols cell_size_m), likewise y) nothing is
// known: value 0, gradient 0. The edge is therefore a step that no gradient sees; a map
// is meant to cover the whole horizon.
//
// Time: map time = t_s + plan_start_offset_s, linear interpolation between the steps
// (step_times_s, seconds after the map stamp); before the first step the first map, after
// the last step the last map is held (the planning horizon may exceed the maps').
//
// Frames: the grid is in the planar frame whose world pose is `frame_pose` (x, y, yaw;
// z, roll, pitch ignored): p_map = R(-yaw) (p_world - t). The gradient is rotated back
// to the world frame. d_yaw = d_speed = 0: a map does not depend on heading or speed.
//
// Cells are decoded once at construction (either encoding; uint16 cells are exact to
// scale / 2) into doubles; non-finite cells (NaN, inf) are replaced by non_finite_value()
// and counted. evaluate() reads 8 cells and does one binary search over the steps (about
// 33 ns a call along 30 x 150 trajectory points on the default 282 x 160 x 7 map, on the
// shared 2-core machine).
// Threading: immutable after construction; evaluate() is safe from several threads.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "cooperrisk/msg/geometry.hpp"
#include "cooperrisk/msg/risk_map.hpp"
#include "cooperrisk/planner/risk_source.hpp"

namespace cooperrisk::planner {

struct RiskMapFieldOptions {
  /// Value of non-finite cells (NaN, inf): maximum risk, never zero; must be > 0 and
  /// finite. nullopt = the largest finite cell of the map.
  std::optional<double> non_finite_value;
};

class RiskMapField final : public RiskSource {
 public:
  /// `map`: a received map, its grid in the frame whose world pose is `frame_pose`.
  /// `plan_start_offset_s`: plan start stamp minus map stamp [s] (normally >= 0):
  /// evaluate(ego, t) reads the map at map time t + plan_start_offset_s.
  /// Throws std::invalid_argument naming the field: cell count vs geometry, cell size,
  /// rows/cols, origin, step times (non-empty, finite, strictly increasing), uint16 scale,
  /// "frame_pose: non-finite", plan_start_offset_s, options.non_finite_value, and
  /// "risk_map.cells: ..." when there are non-finite cells but no finite cell > 0 to
  /// replace them with (and no option given).
  RiskMapField(const msg::RiskMap& map, const msg::Pose3& frame_pose, double plan_start_offset_s,
               RiskMapFieldOptions options = {});

  /// The interpolated risk at `ego` (world frame) at `t_s` after the plan start, and its
  /// world-frame gradient. Always finite (a non-finite pose is outside the grid: 0; a NaN
  /// time reads the first step).
  [[nodiscard]] RiskSample evaluate(const EgoPose& ego, double t_s) const override;

  /// Number of cells replaced by non_finite_value().
  [[nodiscard]] std::size_t non_finite_cells() const { return non_finite_cells_; }
  /// The value non-finite cells were given (the option, else the largest finite cell).
  [[nodiscard]] double non_finite_value() const { return non_finite_value_; }

 private:
  std::vector<double> cells_;  // [step][row][col]
  std::vector<double> step_times_s_;
  std::size_t rows_ = 0;
  std::size_t cols_ = 0;
  double rows_d_ = 0.0;  // rows_, cols_ as double for the bounds test
  double cols_d_ = 0.0;
  std::int64_t max_row0_ = 0;  // the last lower corner index of a quad
  std::int64_t max_col0_ = 0;
  double origin_x_m_ = 0.0;
  double origin_y_m_ = 0.0;
  double inv_cell_ = 0.0;
  double frame_x_m_ = 0.0;
  double frame_y_m_ = 0.0;
  double cos_yaw_ = 1.0;
  double sin_yaw_ = 0.0;
  double offset_s_ = 0.0;
  std::size_t non_finite_cells_ = 0;
  double non_finite_value_ = 0.0;
};

}  // namespace cooperrisk::planner
