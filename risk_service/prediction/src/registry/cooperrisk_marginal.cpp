// Registers the transformer without scene-level attention (per-object modes) as
// "cooperrisk_marginal" (learned_transformer.hpp): the ablation behind the TOR
// claim.
#include "cooperrisk/prediction/learned_transformer.hpp"
#include "cooperrisk/prediction/registration.hpp"

namespace cooperrisk::prediction {
namespace {
const PredictorRegistration<CooperRiskMarginalConfig, CooperRiskMarginalPredictor> kMarginal(
    "cooperrisk_marginal");
}  // namespace
}  // namespace cooperrisk::prediction
