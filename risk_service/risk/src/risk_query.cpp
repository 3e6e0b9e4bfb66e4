#include "cooperrisk/risk/risk_query.hpp"

#include <utility>

namespace cooperrisk::risk {

RiskQuery::RiskQuery(const RiskFieldConfig& config, const msg::PredictionSet& predictions)
    : RiskQuery(config, make_mode_tracks(predictions, config)) {}

RiskQuery::RiskQuery(const RiskFieldConfig& config, ModeTracks tracks)
    : field_(config), tracks_(std::move(tracks)) {}

RiskGradient RiskQuery::evaluate(const EgoState& ego, double t_s) const {
  RiskGradient sum;
  for (const ModeTrack& mode : tracks_.modes) {
    const RiskGradient g = field_.expected_value_and_gradient(ego, mode.at(t_s));
    sum.value += mode.weight * g.value;
    sum.d_x += mode.weight * g.d_x;
    sum.d_y += mode.weight * g.d_y;
    sum.d_heading += mode.weight * g.d_heading;
    sum.d_speed += mode.weight * g.d_speed;
  }
  return sum;
}

double RiskQuery::value(const EgoState& ego, double t_s) const { return evaluate(ego, t_s).value; }

}  // namespace cooperrisk::risk
