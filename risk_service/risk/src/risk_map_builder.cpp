#include "cooperrisk/risk/risk_map_builder.hpp"

#include <algorithm>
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
using detail::MapMode;
using detail::Vec2;

// Rows per task: small enough for two threads to balance 160 rows x 7 steps, large
// enough that handing out a task costs nothing next to filling it.
constexpr int kRowsPerTask = 4;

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

// The configured expectation over [begin, end) of one row.
void add_expectation(const RiskField& field, const MapMode& mode, Vec2 z_first, Vec2 z_step,
                     ColumnSpan span, float* row) {
  const double eps = field.config().softening_m;
  const auto eps2 = static_cast<float>(eps * eps);
  const int n = span.end - span.begin;
  if (n <= 0) return;
  const Vec2 z0{z_first.x + span.begin * z_step.x, z_first.y + span.begin * z_step.y};
  if (field.config().expectation == ExpectationMethod::kFast) {
    // Every Gauss-Hermite point is the whole row shifted by a constant z offset.
    for (std::size_t k = 0; k < mode.hermite_offsets.size(); ++k) {
      const Vec2& o = mode.hermite_offsets[k];
      detail::accumulate_inverse_distance_row(
          row + span.begin, n, static_cast<float>(z0.x + o.x), static_cast<float>(z0.y + o.y),
          static_cast<float>(z_step.x), static_cast<float>(z_step.y), eps2,
          static_cast<float>(mode.gain * mode.hermite_weights[k]));
    }
    return;
  }
  for (int i = 0; i < n; ++i) {
    const Vec2 z{z0.x + i * z_step.x, z0.y + i * z_step.y};
    row[span.begin + i] +=
        static_cast<float>(mode.gain * detail::exact_inverse_distance_z(z, mode.z_covariance, eps,
                                                                        field.quadrature_rule()));
  }
}

// V at the mode mean over [begin, end) of one row.
void add_at_mean(const MapMode& mode, double eps, Vec2 z_first, Vec2 z_step, ColumnSpan span,
                 float* row) {
  const int n = span.end - span.begin;
  if (n <= 0) return;
  detail::accumulate_inverse_distance_row(
      row + span.begin, n, static_cast<float>(z_first.x + span.begin * z_step.x),
      static_cast<float>(z_first.y + span.begin * z_step.y), static_cast<float>(z_step.x),
      static_cast<float>(z_step.y), static_cast<float>(eps * eps), static_cast<float>(mode.gain));
}

void fill_row(const RiskField& field, const MapMode& mode, const detail::GridGeometry& grid, int r,
              float* row) {
  const double y = grid.origin_y_m + (r + 0.5) * grid.cell_size_m;
  const double x = grid.origin_x_m + 0.5 * grid.cell_size_m;
  const Vec2 z_first = z_at(mode, x, y);
  const Vec2 z_step{mode.m_col_x.x * grid.cell_size_m, mode.m_col_x.y * grid.cell_size_m};
  const ColumnSpan reach = detail::columns_within(z_first, z_step, mode.skip_radius, grid.cols);
  if (reach.begin >= reach.end) return;
  ColumnSpan near = detail::columns_within(z_first, z_step, mode.near_radius, grid.cols);
  near.begin = std::clamp(near.begin, reach.begin, reach.end);
  near.end = std::clamp(near.end, near.begin, reach.end);
  const double eps = field.config().softening_m;
  add_at_mean(mode, eps, z_first, z_step, {reach.begin, near.begin}, row);
  add_expectation(field, mode, z_first, z_step, near, row);
  add_at_mean(mode, eps, z_first, z_step, {near.end, reach.end}, row);
}

void fill_rows(const RiskField& field, const std::vector<MapMode>& modes,
               const detail::GridGeometry& grid, int row_begin, int row_end, float* step_cells) {
  for (const MapMode& mode : modes) {
    const int begin = std::max(row_begin, mode.row_begin);
    const int end = std::min(row_end, mode.row_end);
    for (int r = begin; r < end; ++r) {
      fill_row(field, mode, grid, r, step_cells + static_cast<std::size_t>(r) * grid.cols);
    }
  }
}

}  // namespace

class RiskMapBuilder::Workers : public detail::WorkerPool {
 public:
  using detail::WorkerPool::WorkerPool;
};

RiskMapBuilder::RiskMapBuilder(const RiskFieldConfig& field, const RiskMapConfig& map)
    : field_(field),
      map_config_(checked(map)),
      workers_(std::make_unique<Workers>(map_config_.threads)) {}

RiskMapBuilder::~RiskMapBuilder() = default;

std::vector<float> RiskMapBuilder::fill(const ModeTracks& tracks, const EgoState& ego) {
  const detail::GridGeometry grid = geometry_of(map_config_);
  const std::size_t cells_per_step = static_cast<std::size_t>(grid.rows) * grid.cols;
  const std::vector<double>& times = map_config_.step_times_s;
  std::vector<float> cells(cells_per_step * times.size(), 0.0F);
  std::vector<std::vector<MapMode>> modes;
  modes.reserve(times.size());
  for (const double t : times) {
    modes.push_back(
        detail::prepare_map_modes(field_, tracks, ego, t, map_config_.truncation_fraction, grid));
  }
  const int blocks = (grid.rows + kRowsPerTask - 1) / kRowsPerTask;
  const int tasks = blocks * static_cast<int>(times.size());
  workers_->run(tasks, [&](int task) {
    const int step = task / blocks;
    const int row_begin = (task % blocks) * kRowsPerTask;
    const int row_end = std::min(row_begin + kRowsPerTask, grid.rows);
    fill_rows(field_, modes[step], grid, row_begin, row_end,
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
  map.origin_x_m = map_config_.origin_x_m;
  map.origin_y_m = map_config_.origin_y_m;
  map.cell_size_m = map_config_.cell_size_m;
  map.cols = map_config_.cols;
  map.rows = map_config_.rows;
  map.step_times_s = map_config_.step_times_s;
  encode_cells(fill(tracks, ego), map_config_.encoding, map);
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
