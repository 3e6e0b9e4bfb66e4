#pragma once
// One mode at one map time, prepared for the grid: the affine map from cell position to
// the scaled offset z, the mode's covariance in z, its Gauss-Hermite points, and the
// radii of its three zones (README.md, truncation). Internal to cooperrisk_risk.

#include <array>
#include <limits>
#include <vector>

#include "cooperrisk/risk/mode_tracks.hpp"
#include "cooperrisk/risk/risk_field.hpp"
#include "inverse_distance.hpp"

namespace cooperrisk::risk::detail {

inline constexpr double kUnbounded = std::numeric_limits<double>::infinity();

struct MapMode {
  double gain = 0.0;  ///< w (c0 dv^2 + c1)
  /// z(p) = m_col_x * p.x + m_col_y * p.y + offset for a cell centre p (ego frame).
  Vec2 m_col_x;
  Vec2 m_col_y;
  Vec2 offset;
  Sym2 z_covariance;
  /// The 9 Gauss-Hermite points as z offsets from the mean, with their weights.
  std::array<Vec2, 9> hermite_offsets{};
  std::array<double, 9> hermite_weights{};
  /// |z - mean| beyond this: skipped; below near_radius: full expectation; else V(mean).
  double skip_radius = kUnbounded;
  double near_radius = kUnbounded;
  /// Rows [row_begin, row_end) can hold cells inside skip_radius.
  int row_begin = 0;
  int row_end = 0;
};

struct GridGeometry {
  double origin_x_m = 0.0;
  double origin_y_m = 0.0;
  double cell_size_m = 0.0;
  int cols = 0;
  int rows = 0;
};

/// Every mode of `tracks` at `t_s` for an ego with `ego`'s heading and speed.
[[nodiscard]] std::vector<MapMode> prepare_map_modes(const RiskField& field,
                                                     const ModeTracks& tracks, const EgoState& ego,
                                                     double t_s, double truncation_fraction,
                                                     const GridGeometry& grid);

/// Columns [begin, end) of a row whose cells may lie within `radius` of the mode centre
/// (z_first = z of column 0, z_step = z change per column); widened by a cell on both
/// sides so that rounding never drops a cell that belongs inside.
struct ColumnSpan {
  int begin = 0;
  int end = 0;
};
[[nodiscard]] ColumnSpan columns_within(Vec2 z_first, Vec2 z_step, double radius, int cols);

}  // namespace cooperrisk::risk::detail
