#pragma once
// Risk maps (paper Eq. 10): for each map time t, the expected risk of an ego placed at
// every cell centre of the ego-frame grid, summed over objects and modes with their
// weights, as a msg::RiskMap ([step][row][col], float32 or uint16).
//
// The ego at a cell keeps its CURRENT heading and speed (RiskMapBuilder::build's `ego`;
// in the ego frame the heading is normally 0): a map shows where it would be dangerous
// to be at time t when driving as now, so Delta-v (Eq. 5) and the paper-form rotation
// (Eq. 8) use those. Cell (row, col) is evaluated at its centre
// (origin_x + (col + 0.5) cell, origin_y + (row + 0.5) cell).
//
// Speed (README.md, truncation): per mode and step, by the distance |m| of a cell from the
// mode centre in the scaled offset space z, the configured expectation near the centre,
// a cheap model beyond (fast: its second-order Taylor expansion about the mean; exact:
// V at the mean), and where a whole 4 x 4-cell patch is far enough, the bilinear
// interpolant of the model from a lattice of nodes every 4 cells (one lattice for all
// modes). Each replacement changes the mode's contribution by at most
// truncation_fraction * w (c0 dv^2 + c1) / eps, so a cell differs from the untruncated
// map by at most truncation_fraction * sum over modes of that peak.
// Cells are computed in float; rows are split over `threads` threads, every cell sums
// its modes in the same order whatever the thread count (the result is deterministic).
//
// Threading: a RiskMapBuilder is used from one thread at a time (it owns its workers).

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "cooperrisk/msg/prediction_set.hpp"
#include "cooperrisk/msg/risk_map.hpp"
#include "cooperrisk/risk/mode_tracks.hpp"
#include "cooperrisk/risk/risk_field.hpp"

namespace cooperrisk::risk {

struct RiskMapResult {
  msg::RiskMap map;  ///< ego_id and stamps copied from the predictions
  /// Objects left out of the map, one message each (ModeTracks::rejected).
  std::vector<std::string> rejected;
};

class RiskMapBuilder {
 public:
  /// Throws std::invalid_argument with the validate() message of a bad config.
  RiskMapBuilder(const RiskFieldConfig& field, const RiskMapConfig& map);
  ~RiskMapBuilder();
  RiskMapBuilder(const RiskMapBuilder&) = delete;
  RiskMapBuilder& operator=(const RiskMapBuilder&) = delete;

  /// The encoded map of `predictions` for an ego with `ego`'s heading and speed (its
  /// x and y are replaced by each cell centre).
  [[nodiscard]] RiskMapResult build(const msg::PredictionSet& predictions, const EgoState& ego);
  /// The cell values before encoding, [step][row][col].
  [[nodiscard]] std::vector<float> fill(const ModeTracks& tracks, const EgoState& ego);

  [[nodiscard]] const RiskMapConfig& map_config() const { return map_config_; }
  [[nodiscard]] const RiskField& field() const { return field_; }

 private:
  class Workers;
  struct Scratch;
  RiskField field_;
  RiskMapConfig map_config_;
  std::unique_ptr<Workers> workers_;
  std::unique_ptr<Scratch> scratch_;
};

/// The straightforward map for comparison (benchmark baseline, test oracle): every cell
/// times every mode through RiskField::expected_value in double, no truncation, one
/// thread. [step][row][col].
[[nodiscard]] std::vector<double> reference_risk_grid(const RiskField& field,
                                                      const RiskMapConfig& map,
                                                      const ModeTracks& tracks,
                                                      const EgoState& ego);

/// The bound on |fill() - reference_risk_grid()| of every cell at step `step` from the
/// truncation alone: truncation_fraction * sum_modes w (c0 dv^2 + c1) / eps.
[[nodiscard]] double truncation_error_bound(const RiskField& field, const RiskMapConfig& map,
                                            const ModeTracks& tracks, const EgoState& ego,
                                            std::size_t step);

/// Writes `cells` into map.cells_f32, or quantised into map.cells_u16 with
/// scale = max / 65535 (1 for an all-zero map), so |decoded - value| <= scale / 2.
void encode_cells(std::span<const float> cells, MapEncoding encoding, msg::RiskMap& map);
/// The cell values of either encoding.
[[nodiscard]] std::vector<double> decode_cells(const msg::RiskMap& map);

}  // namespace cooperrisk::risk
