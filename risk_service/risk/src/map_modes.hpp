#pragma once
// One mode at one map time, prepared for the grid: the affine map from cell position to
// the scaled offset z, the mode's covariance in z, its Gauss-Hermite points, the cheap
// "model" of its expectation used away from the centre, and the radii of its zones
// (README.md, truncation). Internal to cooperrisk_risk.

#include <array>
#include <limits>
#include <vector>

#include "cooperrisk/risk/mode_tracks.hpp"
#include "cooperrisk/risk/risk_field.hpp"
#include "inverse_distance.hpp"

namespace cooperrisk::risk::detail {

inline constexpr double kUnbounded = std::numeric_limits<double>::infinity();

/// Cells per patch edge (P). A compile-time constant so that the interpolation loops
/// unroll; 4 measured best on the default grid (README.md, performance): 2 makes the
/// coarse lattice 4x denser, 8 makes the patches that need direct evaluation larger.
inline constexpr int kPatchCells = 4;

/// The fine grid and the coarse lattice of interpolation nodes laid over it: node (i, j)
/// sits at the centre of cell (row P j, col P i); patch (i, j) is the parallelogram (in
/// z) between nodes (i, j) and (i + 1, j + 1) and holds the cells [P i, P (i + 1)) x
/// [P j, P (j + 1)). The last nodes may lie beyond the grid (they are evaluated, never
/// stored as cells).
struct GridGeometry {
  double origin_x_m = 0.0;
  double origin_y_m = 0.0;
  double cell_size_m = 0.0;
  int cols = 0;
  int rows = 0;

  [[nodiscard]] int patch_cols() const { return (cols + kPatchCells - 1) / kPatchCells; }
  [[nodiscard]] int patch_rows() const { return (rows + kPatchCells - 1) / kPatchCells; }
  [[nodiscard]] int node_cols() const { return patch_cols() + 1; }
  [[nodiscard]] int node_rows() const { return patch_rows() + 1; }
  [[nodiscard]] double cell_x(double col) const { return origin_x_m + (col + 0.5) * cell_size_m; }
  [[nodiscard]] double cell_y(double row) const { return origin_y_m + (row + 0.5) * cell_size_m; }
};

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
  /// The model of E[f] away from the centre: f(m) + tr(H(m) model_covariance) / 2, the
  /// second-order Taylor expansion about the mean (fast method: model_covariance = S,
  /// exact method: 0, i.e. f at the mean).
  Sym2 model_covariance;
  /// |z - mean| below this: the configured expectation; beyond: the model.
  double direct_radius = kUnbounded;
  /// A patch whose nearest point is at least this far from the mean in z takes the mode
  /// from the bilinear interpolant of the model at the patch corners; kUnbounded: the
  /// mode is evaluated directly at every cell and never enters the coarse lattice.
  double far_radius = kUnbounded;
  /// Largest distance in z from a patch centre to its corners.
  double patch_half_diagonal = 0.0;
  /// Patch rows [begin, end) that can hold cells needing direct evaluation (all rows for
  /// a mode that is not interpolated).
  int patch_row_begin = 0;
  int patch_row_end = 0;
  /// Cell rows [begin, end) that can hold cells within direct_radius.
  int direct_row_begin = 0;
  int direct_row_end = 0;

  [[nodiscard]] bool interpolated() const { return far_radius < kUnbounded; }
};

/// Every mode of `tracks` at `t_s` for an ego with `ego`'s heading and speed, into `modes`
/// (replaced; its capacity is reused).
void prepare_map_modes(const RiskField& field, const ModeTracks& tracks, const EgoState& ego,
                       double t_s, double truncation_fraction, const GridGeometry& grid,
                       std::vector<MapMode>& modes);

/// Columns [begin, end) of a row whose cells may lie within `radius` of the mode centre
/// (z_first = z of column 0, z_step = z change per column); widened by a cell on both
/// sides so that rounding never drops a cell that belongs inside.
struct ColumnSpan {
  int begin = 0;
  int end = 0;
};
[[nodiscard]] ColumnSpan columns_within(Vec2 z_first, Vec2 z_step, double radius, int cols);

}  // namespace cooperrisk::risk::detail
