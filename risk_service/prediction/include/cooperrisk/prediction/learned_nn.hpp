#pragma once
// The layers of the learned predictors' Eigen inference (float, row-major: one row per
// token). Each mirrors the libtorch module the trainer uses (tools/train) and loads its
// parameters from a safetensors file under the same names, so
// `encoder.weight_ih_l0` in the file is exactly torch's parameter of that name.
//
// Threading: layers are immutable after loading; forward functions allocate their
// results and may be called from several threads at once.

#include <Eigen/Core>
#include <string>

#include "cooperrisk/prediction/safetensors.hpp"

namespace cooperrisk::prediction::learned {

using Matrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowVector = Eigen::RowVectorXf;

/// A view of a loaded tensor as a matrix (rows x cols); SafetensorsError on a shape mismatch.
[[nodiscard]] Matrix load_matrix(const TensorFile& file, const std::string& name, int rows,
                                 int cols);
[[nodiscard]] RowVector load_vector(const TensorFile& file, const std::string& name, int size);

/// torch::nn::Linear: y = x W^T + b (W: out x in).
struct Linear {
  Matrix weight;
  RowVector bias;
  static Linear load(const TensorFile& file, const std::string& prefix, int in, int out);
  [[nodiscard]] Matrix operator()(const Matrix& x) const {
    return (x * weight.transpose()).rowwise() + bias;
  }
};

/// torch::nn::LayerNorm over the last dimension (eps 1e-5).
struct LayerNorm {
  RowVector weight;
  RowVector bias;
  static LayerNorm load(const TensorFile& file, const std::string& prefix, int size);
  [[nodiscard]] Matrix operator()(const Matrix& x) const;
};

/// Element-wise max(x, 0).
[[nodiscard]] inline Matrix relu(const Matrix& x) { return x.cwiseMax(0.0F); }

/// One layer of torch::nn::LSTM (gates i, f, g, o; both biases).
struct LstmLayer {
  Matrix weight_ih;  ///< 4H x in
  Matrix weight_hh;  ///< 4H x H
  RowVector bias;    ///< bias_ih + bias_hh
  int hidden = 0;
  static LstmLayer load(const TensorFile& file, const std::string& prefix, int in, int hidden);
  /// One step for a batch: x (B x in), h and c (B x H) updated in place.
  void step(const Matrix& x, Matrix& h, Matrix& c) const;
};

/// Multi-head attention with separate q/k/v/out projections (the trainer's
/// `Attention` module): softmax(Q K^T / sqrt(d_head)) V per head, then the output
/// projection. `query` (Lq x D) and `key` (Lk x D) already carry their position
/// embeddings; `value` (Lk x D) does not.
struct Attention {
  Linear q, k, v, out;
  int heads = 1;
  static Attention load(const TensorFile& file, const std::string& prefix, int dim, int heads);
  [[nodiscard]] Matrix operator()(const Matrix& query, const Matrix& key,
                                  const Matrix& value) const;
};

}  // namespace cooperrisk::prediction::learned
