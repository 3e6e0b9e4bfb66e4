#pragma once
// The planner's view of the risk (paper Eq. 10 at its own trajectory points): the
// expected risk of the ego at (x, y, heading, speed) at time t, summed over every object
// and mode with the mode weights, and its analytic gradient with respect to the ego
// state. The objects are sampled at t by ModeTrack::at (linear interpolation between the
// predicted steps, held beyond the last one), so the value is continuous in t.
//
// Frame: the ego frame of the PredictionSet; t is seconds after its stamp. A RiskQuery
// is immutable after construction and safe to call from several threads.

#include <string>
#include <vector>

#include "cooperrisk/msg/prediction_set.hpp"
#include "cooperrisk/risk/mode_tracks.hpp"
#include "cooperrisk/risk/risk_field.hpp"

namespace cooperrisk::risk {

class RiskQuery {
 public:
  /// Throws std::invalid_argument for a bad config. Bad objects are left out and listed
  /// in rejected().
  RiskQuery(const RiskFieldConfig& config, const msg::PredictionSet& predictions);
  RiskQuery(const RiskFieldConfig& config, ModeTracks tracks);

  /// sum_ij w_ij E[V(ego | object i, mode j at t_s)] and its gradient.
  [[nodiscard]] RiskGradient evaluate(const EgoState& ego, double t_s) const;
  /// The value alone (the same sum; the fast method costs the same either way).
  [[nodiscard]] double value(const EgoState& ego, double t_s) const;

  [[nodiscard]] const std::vector<std::string>& rejected() const { return tracks_.rejected; }
  [[nodiscard]] const ModeTracks& tracks() const { return tracks_; }

 private:
  RiskField field_;
  ModeTracks tracks_;
};

}  // namespace cooperrisk::risk
