#pragma once
// v2x/risk_map: temporal risk maps of one ego on an ego-frame grid.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "cooperrisk/msg/geometry.hpp"

namespace cooperrisk::msg {

enum class CellEncoding : std::uint32_t {
  kFloat32,  ///< values in `cells_f32`
  kUint16,   ///< value = cells_u16[i] * scale
};

/// A stack of risk maps, one per future step. Cell (step, row, col) covers
/// x in [origin_x_m + col * cell_size_m, + cell_size_m), likewise y with row, in the
/// ego frame. Storage order is [step][row][col]. Keyed by `ego_id`.
struct RiskMap {
  std::string ego_id;
  std::int64_t stamp_ns = 0;
  std::int64_t capture_stamp_ns = 0;
  Pose3 ego_pose;  ///< world pose of the ego frame the grid is in
  double origin_x_m = 0.0;
  double origin_y_m = 0.0;
  double cell_size_m = 0.0;
  std::uint32_t cols = 0;
  std::uint32_t rows = 0;
  std::vector<double> step_times_s;
  CellEncoding encoding = CellEncoding::kFloat32;
  double scale = 1.0;
  std::vector<float> cells_f32;
  std::vector<std::uint16_t> cells_u16;

  /// Number of cells the geometry declares (steps * rows * cols), without overflow.
  [[nodiscard]] std::uint64_t declared_cells() const {
    return static_cast<std::uint64_t>(step_times_s.size()) * rows * cols;
  }
  bool operator==(const RiskMap&) const = default;
};

}  // namespace cooperrisk::msg
