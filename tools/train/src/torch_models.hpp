#pragma once
// The libtorch twins of the learned predictors' Eigen networks
// (risk_service/prediction: learned_lstm.hpp), parameter for parameter: a module's
// named_parameters() are exactly the tensor names the Eigen loader reads, so export is
// a copy (export_weights) and the parity test compares the two forward passes.
//
// Shapes: B objects (or scenes), kHistorySteps x kStepFeatures history features,
// kFutureSteps x kGaussianParams raw outputs (learned_features.hpp). Only the trainer
// and the parity test link this (libtorch is not a run-time dependency).

#include <torch/torch.h>

#include <map>
#include <string>

#include "cooperrisk/prediction/safetensors.hpp"

namespace cooperrisk::train {

/// The LSTM baseline (learned_lstm.hpp): history B x 5 x 13 -> raw B x 6 x 5.
struct LstmModelImpl : torch::nn::Module {
  explicit LstmModelImpl(int hidden);
  torch::Tensor forward(const torch::Tensor& history);

  int hidden;
  torch::nn::Linear embed{nullptr};
  torch::nn::LSTM encoder{nullptr};
  torch::nn::LSTM decoder{nullptr};
  torch::nn::Linear head1{nullptr};
  torch::nn::Linear head2{nullptr};
};
TORCH_MODULE(LstmModel);

/// Multi-head attention with separate q/k/v/out projections (learned::Attention).
/// q_in (..., Lq, D), k_in and v_in (..., Lk, D), key_valid (..., Lk) bool or undefined.
struct AttentionImpl : torch::nn::Module {
  AttentionImpl(int dim, int heads);
  torch::Tensor forward(const torch::Tensor& q_in, const torch::Tensor& k_in,
                        const torch::Tensor& v_in, const torch::Tensor& key_valid = {});
  int heads;
  torch::nn::Linear q{nullptr}, k{nullptr}, v{nullptr}, out{nullptr};
};
TORCH_MODULE(Attention);

struct EncoderLayerImpl : torch::nn::Module {
  EncoderLayerImpl(int dim, int heads);
  Attention attn{nullptr};
  torch::nn::LayerNorm norm1{nullptr}, norm2{nullptr};
  torch::nn::Linear ff1{nullptr}, ff2{nullptr};
};
TORCH_MODULE(EncoderLayer);

struct DecoderLayerImpl : torch::nn::Module {
  DecoderLayerImpl(int dim, int heads, bool joint);
  Attention agent_attn{nullptr}, cross_attn{nullptr}, scene_attn{nullptr};
  torch::nn::LayerNorm norm1{nullptr}, norm2{nullptr}, norm3{nullptr}, norm4{nullptr};
  torch::nn::Linear ff1{nullptr}, ff2{nullptr};
};
TORCH_MODULE(DecoderLayer);

/// The outputs of a batch of B scenes padded to N objects.
struct TransformerOutput {
  torch::Tensor raw;     ///< B x N x M x kFutureSteps x kGaussianParams
  torch::Tensor logits;  ///< joint: B x M (scene hypotheses); marginal: B x N x M
  torch::Tensor dense;   ///< B x N x kFutureSteps x 2 (raw, / kOutputScale)
};

/// The CooperRisk transformer (learned_transformer.hpp); `joint` = scene-level attention
/// (Eq. 3) and one softmax per scene.
struct TransformerModelImpl : torch::nn::Module {
  TransformerModelImpl(int hidden, int heads, int modes, int encoder_layers, int decoder_layers,
                       bool joint, const torch::Tensor& intention_points);
  /// history B x N x 5 x 13, scene B x N x 4, valid B x N (bool).
  TransformerOutput forward(const torch::Tensor& history, const torch::Tensor& scene,
                            const torch::Tensor& valid);

  int hidden, heads, modes;
  bool joint;
  torch::nn::Linear poly1{nullptr}, poly2{nullptr}, poly3{nullptr}, pos1{nullptr}, pos2{nullptr},
      dense{nullptr}, fuse{nullptr}, int1{nullptr}, int2{nullptr}, reg1{nullptr}, reg2{nullptr},
      score1{nullptr}, score2{nullptr};
  torch::nn::LayerNorm fuse_norm{nullptr};
  torch::nn::ModuleList encoder, decoder;
  torch::Tensor intention_points;  ///< M x 2 [m] (a buffer)
};
TORCH_MODULE(TransformerModel);

/// The raw outputs (..., kGaussianParams) decoded as in learned::decode_step: means [m],
/// clipped log sigmas and rho; each ... x 1 except mu (... x 2).
struct DecodedGaussian {
  torch::Tensor mu;         ///< (..., 2) [m]
  torch::Tensor log_sigma;  ///< (..., 2)
  torch::Tensor rho;        ///< (...)
};
[[nodiscard]] DecodedGaussian decode(const torch::Tensor& raw);

/// Bivariate Gaussian negative log-likelihood (without log 2 pi) of `target` (..., 2)
/// under `g`: one value per (...).
[[nodiscard]] torch::Tensor gaussian_nll(const DecodedGaussian& g, const torch::Tensor& target);

/// Every parameter (and buffer) of `module` as float tensors named as in the module.
[[nodiscard]] std::map<std::string, prediction::Tensor, std::less<>> export_weights(
    const torch::nn::Module& module);

}  // namespace cooperrisk::train
