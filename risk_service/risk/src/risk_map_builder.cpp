#include "cooperrisk/risk/risk_map_builder.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "field_setup.hpp"
#include "map_kernel.hpp"
#include "map_modes.hpp"
#include "worker_pool.hpp"

namespace cooperrisk::risk {
namespace {

using detail::ColumnSpan;
using detail::GridGeometry;
using detail::kPatchCells;
using detail::MapMode;
using detail::Vec2;

detail::GridGeometry geometry_of(const RiskMapConfig& c) {
  return {c.origin_x_m, c.origin_y_m, c.cell_size_m, static_cast<int>(c.cols),
          static_cast<int>(c.rows)};
}

RiskMapConfig checked(const RiskMapConfig& map) {
  if (auto problem = validate(map)) throw std::invalid_argument(*problem);
  return map;
}

Vec2 z_at(const MapMode& mode, double x, double y) {
  return {mode.m_col_x.x * x + mode.m_col_y.x * y + mode.offset.x,
          mode.m_col_x.y * x + mode.m_col_y.y * y + mode.offset.y};
}

// The configured expectation over `span` of one row.
void add_expectation(const RiskField& field, const MapMode& mode, Vec2 z_first, Vec2 z_step,
                     ColumnSpan span, float* row) {
  const double eps = field.config().softening_m;
  const auto eps2 = static_cast<float>(eps * eps);
  const int n = span.end - span.begin;
  if (n <= 0) return;
  const Vec2 z0{z_first.x + span.begin * z_step.x, z_first.y + span.begin * z_step.y};
  if (field.config().expectation == ExpectationMethod::kFast) {
    // Every Gauss-Hermite point is the whole row shifted by a constant z offset.
    std::array<float, detail::kHermitePoints> ox{};
    std::array<float, detail::kHermitePoints> oy{};
    std::array<float, detail::kHermitePoints> w{};
    for (int k = 0; k < detail::kHermitePoints; ++k) {
      ox[k] = static_cast<float>(mode.hermite_offsets[k].x);
      oy[k] = static_cast<float>(mode.hermite_offsets[k].y);
      w[k] = static_cast<float>(mode.gain * mode.hermite_weights[k]);
    }
    detail::accumulate_hermite_row(row + span.begin, n, static_cast<float>(z0.x),
                                   static_cast<float>(z0.y), static_cast<float>(z_step.x),
                                   static_cast<float>(z_step.y), eps2, ox.data(), oy.data(),
                                   w.data());
    return;
  }
  for (int i = 0; i < n; ++i) {
    const Vec2 z{z0.x + i * z_step.x, z0.y + i * z_step.y};
    row[span.begin + i] +=
        static_cast<float>(mode.gain * detail::exact_inverse_distance_z(z, mode.z_covariance, eps,
                                                                        field.quadrature_rule()));
  }
}

// The mode's model (f at the mean plus the Taylor covariance term) over `span` of a row of
// cells or of nodes.
void add_model(const MapMode& mode, double eps, Vec2 z_first, Vec2 z_step, ColumnSpan span,
               float* row) {
  const int n = span.end - span.begin;
  if (n <= 0) return;
  detail::accumulate_model_row(
      row + span.begin, n, static_cast<float>(z_first.x + span.begin * z_step.x),
      static_cast<float>(z_first.y + span.begin * z_step.y), static_cast<float>(z_step.x),
      static_cast<float>(z_step.y), static_cast<float>(eps * eps), static_cast<float>(mode.gain),
      static_cast<float>(mode.model_covariance.xx), static_cast<float>(mode.model_covariance.xy),
      static_cast<float>(mode.model_covariance.yy));
}

// The mode evaluated directly over the cells `cells` of row r: the configured expectation
// within direct_radius, the model beyond.
void add_direct(const RiskField& field, const MapMode& mode, const GridGeometry& grid, int r,
                ColumnSpan cells, float* row) {
  if (cells.begin >= cells.end) return;
  const Vec2 z_first = z_at(mode, grid.cell_x(0.0), grid.cell_y(r));
  const Vec2 z_step{mode.m_col_x.x * grid.cell_size_m, mode.m_col_x.y * grid.cell_size_m};
  ColumnSpan near{cells.begin, cells.begin};  // empty: the model over all of `cells`
  if (r >= mode.direct_row_begin && r < mode.direct_row_end) {
    near = detail::columns_within(z_first, z_step, mode.direct_radius, grid.cols);
  }
  near.begin = std::clamp(near.begin, cells.begin, cells.end);
  near.end = std::clamp(near.end, near.begin, cells.end);
  const double eps = field.config().softening_m;
  add_model(mode, eps, z_first, z_step, {cells.begin, near.begin}, row);
  add_expectation(field, mode, z_first, z_step, near, row);
  add_model(mode, eps, z_first, z_step, {near.end, cells.end}, row);
}

// z of node (0, j) and the z step from one node to the next along a node row.
Vec2 node_z_first(const MapMode& mode, const GridGeometry& grid, int j) {
  return z_at(mode, grid.cell_x(0.0), grid.cell_y(static_cast<double>(kPatchCells) * j));
}
Vec2 node_z_step(const MapMode& mode, const GridGeometry& grid) {
  const double step_m = kPatchCells * grid.cell_size_m;
  return {mode.m_col_x.x * step_m, mode.m_col_x.y * step_m};
}

// Node row j of one step: the sum of the models of every interpolated mode.
void fill_node_row(const std::vector<MapMode>& modes, double eps, const GridGeometry& grid, int j,
                   float* nodes) {
  const ColumnSpan all{0, grid.node_cols()};
  for (const MapMode& mode : modes) {
    if (!mode.interpolated()) continue;
    add_model(mode, eps, node_z_first(mode, grid, j), node_z_step(mode, grid), all, nodes);
  }
}

// Patches [begin, end) of patch row j whose nearest point may be closer than far_radius
// (from the patch centres, which are within patch_half_diagonal of every point).
ColumnSpan near_patches(const MapMode& mode, const GridGeometry& grid, int j) {
  constexpr double kHalf = 0.5 * kPatchCells;
  const Vec2 centre_first = z_at(mode, grid.cell_x(kHalf), grid.cell_y(kPatchCells * j + kHalf));
  return detail::columns_within(centre_first, node_z_step(mode, grid),
                                mode.far_radius + mode.patch_half_diagonal, grid.patch_cols());
}

// The four corners of a patch as the bilinear interpolation reads them.
struct PatchCorners {
  float low_left = 0.0F;  // node (i, j)
  float low_right = 0.0F;
  float high_left = 0.0F;  // node (i, j + 1)
  float high_right = 0.0F;
};

// Cells of patch row j: the bilinear interpolant of the lattice (every interpolated mode),
// with the modes that are near a patch taken back out of that patch's corners and then
// added directly cell by cell. Every cell sees the same operations in the same order
// whatever the thread count.
void fill_patch_row(const RiskField& field, const std::vector<MapMode>& modes,
                    const GridGeometry& grid, const float* nodes, int j, float* step_cells) {
  const double eps = field.config().softening_m;
  const int patch_cols = grid.patch_cols();
  const int node_cols = grid.node_cols();
  std::vector<PatchCorners> corners(static_cast<std::size_t>(patch_cols));
  const float* low = nodes + static_cast<std::size_t>(j) * node_cols;
  const float* high = low + node_cols;
  for (int i = 0; i < patch_cols; ++i) {
    corners[i] = {low[i], low[i + 1], high[i], high[i + 1]};
  }
  // The modes that need direct cells in this patch row (with their patches, or the whole
  // row for a mode that is not interpolated), and their share of the near patches'
  // corners taken back out.
  struct Active {
    const MapMode* mode;
    ColumnSpan cells;
  };
  std::vector<Active> active;
  std::vector<float> mode_low(static_cast<std::size_t>(node_cols));
  std::vector<float> mode_high(static_cast<std::size_t>(node_cols));
  for (const MapMode& mode : modes) {
    if (j < mode.patch_row_begin || j >= mode.patch_row_end) continue;
    if (!mode.interpolated()) {
      active.push_back({&mode, {0, grid.cols}});
      continue;
    }
    const ColumnSpan near = near_patches(mode, grid, j);
    if (near.begin >= near.end) continue;
    active.push_back(
        {&mode, {near.begin * kPatchCells, std::min(near.end * kPatchCells, grid.cols)}});
    const ColumnSpan span{near.begin, near.end + 1};  // the nodes around the patches
    std::fill(mode_low.begin() + span.begin, mode_low.begin() + span.end, 0.0F);
    std::fill(mode_high.begin() + span.begin, mode_high.begin() + span.end, 0.0F);
    const Vec2 step = node_z_step(mode, grid);
    add_model(mode, eps, node_z_first(mode, grid, j), step, span, mode_low.data());
    add_model(mode, eps, node_z_first(mode, grid, j + 1), step, span, mode_high.data());
    for (int i = near.begin; i < near.end; ++i) {
      PatchCorners& c = corners[i];
      c.low_left -= mode_low[i];
      c.low_right -= mode_low[i + 1];
      c.high_left -= mode_high[i];
      c.high_right -= mode_high[i + 1];
    }
  }
  const int row_begin = j * kPatchCells;
  const int row_end = std::min(row_begin + kPatchCells, grid.rows);
  constexpr float kInvPatch = 1.0F / kPatchCells;
  for (int r = row_begin; r < row_end; ++r) {
    float* row = step_cells + static_cast<std::size_t>(r) * grid.cols;
    const float t = static_cast<float>(r - row_begin) * kInvPatch;
    // Whole patches with a constant trip count (the compiler unrolls the four cells),
    // then the last, partial one.
    const int whole = grid.cols / kPatchCells;
    for (int i = 0; i < patch_cols; ++i) {
      const PatchCorners& c = corners[i];
      const float left = c.low_left + t * (c.high_left - c.low_left);
      const float slope = (c.low_right + t * (c.high_right - c.low_right) - left) * kInvPatch;
      float* cell = row + static_cast<std::size_t>(i) * kPatchCells;
      if (i < whole) {
        for (int p = 0; p < kPatchCells; ++p) cell[p] = left + static_cast<float>(p) * slope;
      } else {
        for (int p = 0; p < grid.cols - i * kPatchCells; ++p) {
          cell[p] = left + static_cast<float>(p) * slope;
        }
      }
    }
    for (const Active& a : active) add_direct(field, *a.mode, grid, r, a.cells, row);
  }
}

}  // namespace

class RiskMapBuilder::Workers : public detail::WorkerPool {
 public:
  using detail::WorkerPool::WorkerPool;
};

// Buffers reused from one map to the next (a builder makes one map at a time).
struct RiskMapBuilder::Scratch {
  std::vector<std::vector<MapMode>> modes;  // [step][mode]
  std::vector<float> nodes;                 // [step][node row][node col]
};

RiskMapBuilder::RiskMapBuilder(const RiskFieldConfig& field, const RiskMapConfig& map)
    : field_(field),
      map_config_(checked(map)),
      workers_(std::make_unique<Workers>(map_config_.threads)),
      scratch_(std::make_unique<Scratch>()) {}

RiskMapBuilder::~RiskMapBuilder() = default;

std::vector<float> RiskMapBuilder::fill(const ModeTracks& tracks, const EgoState& ego) {
  const GridGeometry grid = geometry_of(map_config_);
  const std::size_t cells_per_step = static_cast<std::size_t>(grid.rows) * grid.cols;
  const std::size_t nodes_per_step = static_cast<std::size_t>(grid.node_rows()) * grid.node_cols();
  const std::vector<double>& times = map_config_.step_times_s;
  const int steps = static_cast<int>(times.size());
  // The scratch lives in the builder: fresh allocations of this size are returned to the
  // kernel on free and page-faulted again on every map, which cost more than the
  // arithmetic of the far field on the 2-core VM (README.md, performance).
  Scratch& scratch = *scratch_;
  scratch.modes.resize(times.size());
  for (std::size_t s = 0; s < times.size(); ++s) {
    detail::prepare_map_modes(field_, tracks, ego, times[s], map_config_.truncation_fraction, grid,
                              scratch.modes[s]);
  }
  // Two passes over (step, row) tasks: the coarse lattice, then the cells (which read two
  // node rows each). Tasks are handed out by an atomic counter, so two threads balance.
  const double eps = field_.config().softening_m;
  scratch.nodes.assign(nodes_per_step * times.size(), 0.0F);
  const int node_rows = grid.node_rows();
  workers_->run(node_rows * steps, [&](int task) {
    const int step = task / node_rows;
    const int j = task % node_rows;
    fill_node_row(scratch.modes[step], eps, grid, j,
                  scratch.nodes.data() + nodes_per_step * static_cast<std::size_t>(step) +
                      static_cast<std::size_t>(j) * grid.node_cols());
  });
  std::vector<float> cells(cells_per_step * times.size());
  const int patch_rows = grid.patch_rows();
  workers_->run(patch_rows * steps, [&](int task) {
    const int step = task / patch_rows;
    const int j = task % patch_rows;
    fill_patch_row(field_, scratch.modes[step], grid,
                   scratch.nodes.data() + nodes_per_step * static_cast<std::size_t>(step), j,
                   cells.data() + cells_per_step * static_cast<std::size_t>(step));
  });
  return cells;
}

RiskMapResult RiskMapBuilder::build(const msg::PredictionSet& predictions, const EgoState& ego) {
  ModeTracks tracks = make_mode_tracks(predictions, field_.config());
  RiskMapResult result;
  msg::RiskMap& map = result.map;
  map.ego_id = predictions.ego_id;
  map.stamp_ns = predictions.stamp_ns;
  map.capture_stamp_ns = predictions.capture_stamp_ns;
  map.ego_pose = predictions.ego_pose;
  map.origin_x_m = map_config_.origin_x_m;
  map.origin_y_m = map_config_.origin_y_m;
  map.cell_size_m = map_config_.cell_size_m;
  map.cols = map_config_.cols;
  map.rows = map_config_.rows;
  map.step_times_s = map_config_.step_times_s;
  std::vector<float> cells = fill(tracks, ego);
  if (map_config_.encoding == MapEncoding::kFloat32) {
    // encode_cells without the copy of the 1.3 MB map.
    map.encoding = msg::CellEncoding::kFloat32;
    map.scale = 1.0;
    map.cells_u16.clear();
    map.cells_f32 = std::move(cells);
  } else {
    encode_cells(cells, map_config_.encoding, map);
  }
  result.rejected = std::move(tracks.rejected);
  return result;
}

std::vector<double> reference_risk_grid(const RiskField& field, const RiskMapConfig& map,
                                        const ModeTracks& tracks, const EgoState& ego) {
  std::vector<double> cells;
  cells.reserve(static_cast<std::size_t>(map.rows) * map.cols * map.step_times_s.size());
  for (const double t : map.step_times_s) {
    std::vector<GaussianParticipant> participants;
    for (const ModeTrack& m : tracks.modes) participants.push_back(m.at(t));
    for (std::uint32_t r = 0; r < map.rows; ++r) {
      for (std::uint32_t c = 0; c < map.cols; ++c) {
        const EgoState at_cell{map.origin_x_m + (c + 0.5) * map.cell_size_m,
                               map.origin_y_m + (r + 0.5) * map.cell_size_m, ego.heading_rad,
                               ego.speed_mps};
        double sum = 0.0;
        for (std::size_t j = 0; j < participants.size(); ++j) {
          sum += tracks.modes[j].weight * field.expected_value(at_cell, participants[j]);
        }
        cells.push_back(sum);
      }
    }
  }
  return cells;
}

double truncation_error_bound(const RiskField& field, const RiskMapConfig& map,
                              const ModeTracks& tracks, const EgoState& ego, std::size_t step) {
  const double t = map.step_times_s.at(step);
  const EgoState at_origin{0.0, 0.0, ego.heading_rad, ego.speed_mps};
  double peaks = 0.0;
  for (const ModeTrack& m : tracks.modes) {
    peaks += m.weight * detail::make_setup(field.config(), at_origin, m.at(t)).amplitude;
  }
  return map.truncation_fraction * peaks / field.config().softening_m;
}

void encode_cells(std::span<const float> cells, MapEncoding encoding, msg::RiskMap& map) {
  map.cells_f32.clear();
  map.cells_u16.clear();
  if (encoding == MapEncoding::kFloat32) {
    map.encoding = msg::CellEncoding::kFloat32;
    map.scale = 1.0;
    map.cells_f32.assign(cells.begin(), cells.end());
    return;
  }
  map.encoding = msg::CellEncoding::kUint16;
  const float max_value = cells.empty() ? 0.0F : *std::max_element(cells.begin(), cells.end());
  constexpr double kLevels = std::numeric_limits<std::uint16_t>::max();
  map.scale = max_value > 0.0F ? static_cast<double>(max_value) / kLevels : 1.0;
  map.cells_u16.reserve(cells.size());
  for (const float v : cells) {
    const double level = std::clamp(std::round(static_cast<double>(v) / map.scale), 0.0, kLevels);
    map.cells_u16.push_back(static_cast<std::uint16_t>(level));
  }
}

std::vector<double> decode_cells(const msg::RiskMap& map) {
  if (map.encoding == msg::CellEncoding::kFloat32) {
    return {map.cells_f32.begin(), map.cells_f32.end()};
  }
  std::vector<double> out;
  out.reserve(map.cells_u16.size());
  for (const std::uint16_t q : map.cells_u16) out.push_back(q * map.scale);
  return out;
}

}  // namespace cooperrisk::risk
