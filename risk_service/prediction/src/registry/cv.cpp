// Registers the constant-velocity predictor as "cv" (cv_predictor.hpp).
#include "cooperrisk/prediction/cv_predictor.hpp"
#include "cooperrisk/prediction/registration.hpp"

namespace cooperrisk::prediction {
namespace {
const PredictorRegistration<CvConfig, CvPredictor> kCv("cv");
}  // namespace
}  // namespace cooperrisk::prediction
