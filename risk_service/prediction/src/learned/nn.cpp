#include <cmath>

#include "cooperrisk/prediction/learned_nn.hpp"

namespace cooperrisk::prediction::learned {

Matrix load_matrix(const TensorFile& file, const std::string& name, int rows, int cols) {
  const Tensor& t = file.require(name, {rows, cols});
  return Eigen::Map<const Matrix>(t.values.data(), rows, cols);
}

RowVector load_vector(const TensorFile& file, const std::string& name, int size) {
  const Tensor& t = file.require(name, {size});
  return Eigen::Map<const RowVector>(t.values.data(), size);
}

Linear Linear::load(const TensorFile& file, const std::string& prefix, int in, int out) {
  return {load_matrix(file, prefix + ".weight", out, in), load_vector(file, prefix + ".bias", out)};
}

LayerNorm LayerNorm::load(const TensorFile& file, const std::string& prefix, int size) {
  return {load_vector(file, prefix + ".weight", size), load_vector(file, prefix + ".bias", size)};
}

Matrix LayerNorm::operator()(const Matrix& x) const {
  Matrix y(x.rows(), x.cols());
  for (Eigen::Index r = 0; r < x.rows(); ++r) {
    const float mean = x.row(r).mean();
    const float var = (x.row(r).array() - mean).square().mean();
    const float inv = 1.0F / std::sqrt(var + 1e-5F);
    y.row(r) = ((x.row(r).array() - mean) * inv * weight.array() + bias.array()).matrix();
  }
  return y;
}

LstmLayer LstmLayer::load(const TensorFile& file, const std::string& prefix, int in, int hidden) {
  LstmLayer l;
  l.hidden = hidden;
  l.weight_ih = load_matrix(file, prefix + ".weight_ih_l0", 4 * hidden, in);
  l.weight_hh = load_matrix(file, prefix + ".weight_hh_l0", 4 * hidden, hidden);
  l.bias = load_vector(file, prefix + ".bias_ih_l0", 4 * hidden) +
           load_vector(file, prefix + ".bias_hh_l0", 4 * hidden);
  return l;
}

void LstmLayer::step(const Matrix& x, Matrix& h, Matrix& c) const {
  const int n = hidden;
  Matrix gates = (x * weight_ih.transpose() + h * weight_hh.transpose()).rowwise() + bias;
  const auto sigmoid = [](float v) { return 1.0F / (1.0F + std::exp(-v)); };
  const auto tanh = [](float v) { return std::tanh(v); };
  const Matrix i = gates.middleCols(0, n).unaryExpr(sigmoid);
  const Matrix f = gates.middleCols(n, n).unaryExpr(sigmoid);
  const Matrix g = gates.middleCols(2 * n, n).unaryExpr(tanh);
  const Matrix o = gates.middleCols(3 * n, n).unaryExpr(sigmoid);
  c = f.cwiseProduct(c) + i.cwiseProduct(g);
  h = o.cwiseProduct(c.unaryExpr(tanh));
}

Attention Attention::load(const TensorFile& file, const std::string& prefix, int dim, int heads) {
  return {Linear::load(file, prefix + ".q", dim, dim), Linear::load(file, prefix + ".k", dim, dim),
          Linear::load(file, prefix + ".v", dim, dim),
          Linear::load(file, prefix + ".out", dim, dim), heads};
}

Matrix Attention::operator()(const Matrix& query, const Matrix& key, const Matrix& value) const {
  const Matrix qp = q(query);
  const Matrix kp = k(key);
  const Matrix vp = v(value);
  const Eigen::Index dim = qp.cols();
  const Eigen::Index dh = dim / heads;
  const float scale = 1.0F / std::sqrt(static_cast<float>(dh));
  Matrix mixed(qp.rows(), dim);
  for (int h = 0; h < heads; ++h) {
    Matrix logits = qp.middleCols(h * dh, dh) * kp.middleCols(h * dh, dh).transpose() * scale;
    for (Eigen::Index r = 0; r < logits.rows(); ++r) {
      const float m = logits.row(r).maxCoeff();
      logits.row(r) = (logits.row(r).array() - m).exp().matrix();
      logits.row(r) /= logits.row(r).sum();
    }
    mixed.middleCols(h * dh, dh) = logits * vp.middleCols(h * dh, dh);
  }
  return out(mixed);
}

}  // namespace cooperrisk::prediction::learned
