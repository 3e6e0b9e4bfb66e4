#pragma once
// "cooperrisk" and "cooperrisk_marginal": the paper's scene-consistent transformer
// predictor (Section III-B, Eq. 1-3), trained by `cooperrisk-train --model cooperrisk`
// (docs/models.md) and run here in Eigen. N objects of one ego view, D features, M
// modes, agent-frame features (learned_features.hpp):
//
//  Scene context encoder
//   polyline  PointNet over the history steps: p = ReLU(poly1(step)); g = max over valid
//             steps; q = ReLU(poly2([p, g])); a = poly3(max over valid steps of q)
//   P_c       pos2(ReLU(pos1(scene features)))  (ego-frame pose of every object)
//   encoder   L_enc layers across objects: x = LN(x + MHSA(x + P_c, x + P_c, x));
//             x = LN(x + FFN(x))
//   dense     future positions d = dense(x) (kFutureSteps x 2, agent frame), fused:
//             F_c = LN(x + fuse([x, d]))
//  Multi-modal multi-agent decoder, intention queries I_ij = F_c,i with position
//  embeddings P_I,ij = E_j + P_c,i (E = MLP of the M intention points: k-means of the
//  training futures' end points, agent frame), per layer:
//   Eq. 1     F1 = LN(I + MHSA over the M intentions of each object)
//   Eq. 2     F2 = LN(F1 + MHCA(F1 + P_I -> F_c + P_c, values F_c)) over the N objects
//   Eq. 3     F3 = LN(F2' + MHSA over the N objects within each mode)   (joint only)
//             I  = LN(F3 + FFN(F3))
//  Heads      GMM per step (reg: kFutureSteps x kGaussianParams) and a score per (i, j):
//             joint: one softmax over the M scene hypotheses of the mean scores (mode j
//             of every object is hypothesis j, same weight); marginal: softmax per object.
//
// Weights: a safetensors file with metadata model = "cooperrisk" or
// "cooperrisk_marginal", hidden, heads, modes, encoder_layers, decoder_layers, and the
// tensors named in learned_transformer.cpp (= the trainer's module).
// Frames: input and output in the ego frame. Threading: predict() keeps no state.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cooperrisk/prediction/learned_lstm.hpp"
#include "cooperrisk/prediction/learned_nn.hpp"
#include "cooperrisk/prediction/predictor.hpp"

namespace cooperrisk::prediction {

struct CooperRiskConfig {
  std::string weights_file = std::string(kModelDir) + "/cooperrisk.safetensors";

  template <class V>
  void visit_config(V& v) {
    v("weights_file", weights_file, "safetensors weights (cooperrisk-train --model cooperrisk)");
  }
};

struct CooperRiskMarginalConfig {
  std::string weights_file = std::string(kModelDir) + "/cooperrisk_marginal.safetensors";

  template <class V>
  void visit_config(V& v) {
    v("weights_file", weights_file,
      "safetensors weights (cooperrisk-train --model cooperrisk_marginal)");
  }
};

[[nodiscard]] std::optional<std::string> validate(const CooperRiskConfig& config);
[[nodiscard]] std::optional<std::string> validate(const CooperRiskMarginalConfig& config);

namespace learned {

/// The outputs of one scene: raw GMM parameters and mode weights.
struct SceneOutput {
  /// (N * M) x (kFutureSteps * kGaussianParams), row i * M + j = object i, mode j.
  Matrix raw;
  /// N x M mode probabilities (joint: every row the same).
  Matrix weights;
  /// N x (kFutureSteps * 2): the dense future regression (raw, / kOutputScale).
  Matrix dense;
};

class TransformerNet {
 public:
  /// Reads the network from `file`; `expected_model` is "cooperrisk" or
  /// "cooperrisk_marginal". SafetensorsError naming the file and tensor on problems.
  static TransformerNet load(const TensorFile& file, std::string_view expected_model);
  /// history: N x (kHistorySteps * kStepFeatures), scene: N x kSceneFeatures (N >= 1).
  [[nodiscard]] SceneOutput forward(const Matrix& history, const Matrix& scene) const;
  [[nodiscard]] bool joint() const { return joint_; }
  [[nodiscard]] int modes() const { return modes_; }

 private:
  struct EncoderLayer {
    Attention attn;
    LayerNorm norm1, norm2;
    Linear ff1, ff2;
  };
  struct DecoderLayer {
    Attention agent_attn, cross_attn, scene_attn;
    LayerNorm norm1, norm2, norm3, norm4;
    Linear ff1, ff2;
  };
  [[nodiscard]] Matrix polyline(const Matrix& history) const;

  bool joint_ = true;
  int hidden_ = 0, heads_ = 0, modes_ = 0;
  Linear poly1_, poly2_, poly3_, pos1_, pos2_, dense_, fuse_, int1_, int2_, reg1_, reg2_, score1_,
      score2_;
  LayerNorm fuse_norm_;
  Matrix intention_points_;  ///< M x 2 [m], agent frame
  std::vector<EncoderLayer> encoder_;
  std::vector<DecoderLayer> decoder_;
};

}  // namespace learned

/// Both variants: `joint` selects the registry name and the expected weights.
class TransformerPredictor : public Predictor {
 public:
  TransformerPredictor(const std::string& weights_file, bool joint);
  [[nodiscard]] std::string_view name() const override {
    return net_.joint() ? "cooperrisk" : "cooperrisk_marginal";
  }
  [[nodiscard]] PredictionResult predict(const PredictionInput& input) override;

 private:
  learned::TransformerNet net_;
};

class CooperRiskPredictor final : public TransformerPredictor {
 public:
  explicit CooperRiskPredictor(CooperRiskConfig c) : TransformerPredictor(c.weights_file, true) {}
};
class CooperRiskMarginalPredictor final : public TransformerPredictor {
 public:
  explicit CooperRiskMarginalPredictor(CooperRiskMarginalConfig c)
      : TransformerPredictor(c.weights_file, false) {}
};

}  // namespace cooperrisk::prediction
