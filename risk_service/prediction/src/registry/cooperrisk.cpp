// Registers the scene-consistent transformer as "cooperrisk"
// (learned_transformer.hpp).
#include "cooperrisk/prediction/learned_transformer.hpp"
#include "cooperrisk/prediction/registration.hpp"

namespace cooperrisk::prediction {
namespace {
const PredictorRegistration<CooperRiskConfig, CooperRiskPredictor> kCooperRisk("cooperrisk");
}  // namespace
}  // namespace cooperrisk::prediction
