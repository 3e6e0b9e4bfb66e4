// Registers the map-based multi-modal predictor as "map" (map_predictor.hpp).
#include "cooperrisk/prediction/map_predictor.hpp"
#include "cooperrisk/prediction/registration.hpp"

namespace cooperrisk::prediction {
namespace {
const PredictorRegistration<MapConfig, MapPredictor> kMap("map");
}  // namespace
}  // namespace cooperrisk::prediction
