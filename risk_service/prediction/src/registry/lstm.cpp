// Registers the LSTM baseline as "lstm" (learned_lstm.hpp).
#include "cooperrisk/prediction/learned_lstm.hpp"
#include "cooperrisk/prediction/registration.hpp"

namespace cooperrisk::prediction {
namespace {
const PredictorRegistration<LstmConfig, LstmPredictor> kLstm("lstm");
}  // namespace
}  // namespace cooperrisk::prediction
