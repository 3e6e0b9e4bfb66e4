#pragma once
// "lstm": the paper's single-modal LSTM baseline (Section IV-B), trained by
// `cooperrisk-train --model lstm` (docs/models.md) and run here in Eigen.
//
// Network (per object, agent frame, learned_features.hpp):
//   embed   = ReLU(Linear(kStepFeatures -> H)) per history step
//   encoder = LSTM(H -> H) over the kHistorySteps steps, zero initial state
//   decoder = LSTM(H -> H) for kFutureSteps steps, input = the encoder's last h at every
//             step, initial state = the encoder's final (h, c)
//   head    = Linear(H -> kGaussianParams)(ReLU(Linear(H -> H))) per decoder step
// One mode (weight 1) per object; objects are independent (no interaction).
//
// Weights: a safetensors file with metadata model = "lstm", hidden = H, and the tensors
// embed.{weight,bias}, encoder.{weight_ih_l0,weight_hh_l0,bias_ih_l0,bias_hh_l0},
// decoder.{...}, head1.{weight,bias}, head2.{weight,bias}.
// Frames: input and output in the ego frame. Threading: predict() keeps no state.

#include <optional>
#include <string>
#include <string_view>

#include "cooperrisk/prediction/learned_nn.hpp"
#include "cooperrisk/prediction/predictor.hpp"

namespace cooperrisk::prediction {

/// The shipped weights' directory (deploy/models of the source tree, set by CMake).
inline constexpr const char* kModelDir = COOPERRISK_MODEL_DIR;

struct LstmConfig {
  std::string weights_file = std::string(kModelDir) + "/lstm.safetensors";

  template <class V>
  void visit_config(V& v) {
    v("weights_file", weights_file, "safetensors weights (cooperrisk-train --model lstm)");
  }
};

/// "lstm.weights_file is empty" or nullopt. The file itself is checked on loading.
[[nodiscard]] std::optional<std::string> validate(const LstmConfig& config);

namespace learned {

/// The LSTM network with its weights.
class LstmNet {
 public:
  /// Reads the network from `file`; SafetensorsError naming the file and tensor when the
  /// metadata or a tensor is missing or has the wrong shape.
  static LstmNet load(const TensorFile& file);
  /// features: N x (kHistorySteps * kStepFeatures) (history_features rows); returns the
  /// raw outputs N x (kFutureSteps * kGaussianParams) (decode_step per step).
  [[nodiscard]] Matrix forward(const Matrix& features) const;
  [[nodiscard]] int hidden() const { return hidden_; }

 private:
  int hidden_ = 0;
  Linear embed_, head1_, head2_;
  LstmLayer encoder_, decoder_;
};

}  // namespace learned

class LstmPredictor final : public Predictor {
 public:
  /// Loads config.weights_file; throws SafetensorsError (an std::invalid_argument)
  /// naming the file when it is missing, truncated or has the wrong shapes.
  explicit LstmPredictor(LstmConfig config);
  [[nodiscard]] std::string_view name() const override { return "lstm"; }
  [[nodiscard]] PredictionResult predict(const PredictionInput& input) override;

 private:
  LstmConfig config_;
  learned::LstmNet net_;
};

}  // namespace cooperrisk::prediction
