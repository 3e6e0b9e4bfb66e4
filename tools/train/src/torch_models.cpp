#include "torch_models.hpp"

#include <cmath>
#include <limits>

#include "cooperrisk/prediction/learned_features.hpp"

namespace cooperrisk::train {

using prediction::learned::kGaussianParams;
using prediction::learned::kStepFeatures;

LstmModelImpl::LstmModelImpl(int hidden_size) : hidden(hidden_size) {
  embed = register_module("embed", torch::nn::Linear(kStepFeatures, hidden));
  encoder = register_module(
      "encoder", torch::nn::LSTM(torch::nn::LSTMOptions(hidden, hidden).batch_first(true)));
  decoder = register_module(
      "decoder", torch::nn::LSTM(torch::nn::LSTMOptions(hidden, hidden).batch_first(true)));
  head1 = register_module("head1", torch::nn::Linear(hidden, hidden));
  head2 = register_module("head2", torch::nn::Linear(hidden, kGaussianParams));
}

torch::Tensor LstmModelImpl::forward(const torch::Tensor& history) {
  const auto x = torch::relu(embed(history));
  const auto [enc_out, state] = encoder(x);
  (void)enc_out;
  const auto context = std::get<0>(state).squeeze(0);  // B x H
  const auto steps =
      context.unsqueeze(1).expand({context.size(0), prediction::kFutureSteps, context.size(1)});
  const auto [dec_out, dec_state] = decoder(steps.contiguous(), state);
  (void)dec_state;
  return head2(torch::relu(head1(dec_out)));
}

AttentionImpl::AttentionImpl(int dim, int heads_) : heads(heads_) {
  q = register_module("q", torch::nn::Linear(dim, dim));
  k = register_module("k", torch::nn::Linear(dim, dim));
  v = register_module("v", torch::nn::Linear(dim, dim));
  out = register_module("out", torch::nn::Linear(dim, dim));
}

torch::Tensor AttentionImpl::forward(const torch::Tensor& q_in, const torch::Tensor& k_in,
                                     const torch::Tensor& v_in, const torch::Tensor& key_valid) {
  const auto lead = q_in.sizes().slice(0, q_in.dim() - 2).vec();
  const auto lq = q_in.size(-2);
  const auto lk = k_in.size(-2);
  const auto dim = q_in.size(-1);
  const auto dh = dim / heads;
  const auto split = [&](const torch::Tensor& t, std::int64_t len) {
    return t.reshape({-1, len, heads, dh}).transpose(1, 2);  // Bf x H x L x dh
  };
  const auto qh = split(q(q_in), lq);
  const auto kh = split(k(k_in), lk);
  const auto vh = split(v(v_in), lk);
  auto logits = torch::matmul(qh, kh.transpose(-1, -2)) / std::sqrt(static_cast<double>(dh));
  if (key_valid.defined()) {
    logits = logits.masked_fill(key_valid.reshape({-1, 1, 1, lk}).logical_not(),
                                -std::numeric_limits<float>::infinity());
  }
  const auto mixed =
      torch::matmul(torch::softmax(logits, -1), vh).transpose(1, 2).reshape({-1, lq, dim});
  auto shape = lead;
  shape.push_back(lq);
  shape.push_back(dim);
  return out(mixed).reshape(shape);
}

EncoderLayerImpl::EncoderLayerImpl(int dim, int heads) {
  attn = register_module("attn", Attention(dim, heads));
  norm1 = register_module("norm1", torch::nn::LayerNorm(torch::nn::LayerNormOptions({dim})));
  norm2 = register_module("norm2", torch::nn::LayerNorm(torch::nn::LayerNormOptions({dim})));
  ff1 = register_module("ff1", torch::nn::Linear(dim, 2 * dim));
  ff2 = register_module("ff2", torch::nn::Linear(2 * dim, dim));
}

DecoderLayerImpl::DecoderLayerImpl(int dim, int heads, bool joint) {
  const auto norm = [&] { return torch::nn::LayerNorm(torch::nn::LayerNormOptions({dim})); };
  agent_attn = register_module("agent_attn", Attention(dim, heads));
  cross_attn = register_module("cross_attn", Attention(dim, heads));
  norm1 = register_module("norm1", norm());
  norm2 = register_module("norm2", norm());
  if (joint) {
    scene_attn = register_module("scene_attn", Attention(dim, heads));
    norm3 = register_module("norm3", norm());
  }
  norm4 = register_module("norm4", norm());
  ff1 = register_module("ff1", torch::nn::Linear(dim, 2 * dim));
  ff2 = register_module("ff2", torch::nn::Linear(2 * dim, dim));
}

TransformerModelImpl::TransformerModelImpl(int hidden_, int heads_, int modes_, int encoder_layers,
                                           int decoder_layers, bool joint_,
                                           const torch::Tensor& points)
    : hidden(hidden_), heads(heads_), modes(modes_), joint(joint_) {
  using prediction::kFutureSteps;
  using prediction::learned::kSceneFeatures;
  const int d = hidden;
  const int dense_out = kFutureSteps * 2;
  poly1 = register_module("poly1", torch::nn::Linear(kStepFeatures, d));
  poly2 = register_module("poly2", torch::nn::Linear(2 * d, d));
  poly3 = register_module("poly3", torch::nn::Linear(d, d));
  pos1 = register_module("pos1", torch::nn::Linear(kSceneFeatures, d));
  pos2 = register_module("pos2", torch::nn::Linear(d, d));
  encoder = register_module("encoder", torch::nn::ModuleList());
  for (int l = 0; l < encoder_layers; ++l) encoder->push_back(EncoderLayer(d, heads));
  dense = register_module("dense", torch::nn::Linear(d, dense_out));
  fuse = register_module("fuse", torch::nn::Linear(d + dense_out, d));
  fuse_norm = register_module("fuse_norm", torch::nn::LayerNorm(torch::nn::LayerNormOptions({d})));
  intention_points = register_buffer("intention_points", points.clone());
  int1 = register_module("int1", torch::nn::Linear(2, d));
  int2 = register_module("int2", torch::nn::Linear(d, d));
  decoder = register_module("decoder", torch::nn::ModuleList());
  for (int l = 0; l < decoder_layers; ++l) decoder->push_back(DecoderLayer(d, heads, joint));
  reg1 = register_module("reg1", torch::nn::Linear(d, d));
  reg2 = register_module("reg2", torch::nn::Linear(d, kFutureSteps * kGaussianParams));
  score1 = register_module("score1", torch::nn::Linear(d, d));
  score2 = register_module("score2", torch::nn::Linear(d, 1));
}

namespace {

// Max over the valid history steps (dim 2); the current step is always valid.
torch::Tensor masked_step_max(const torch::Tensor& x, const torch::Tensor& step_valid) {
  return x
      .masked_fill(step_valid.unsqueeze(-1).logical_not(), -std::numeric_limits<float>::infinity())
      .amax(2);
}

}  // namespace

TransformerOutput TransformerModelImpl::forward(const torch::Tensor& history,
                                                const torch::Tensor& scene,
                                                const torch::Tensor& valid) {
  using prediction::kFutureSteps;
  const auto b = history.size(0);
  const auto n = history.size(1);
  const auto m = static_cast<std::int64_t>(modes);
  const auto d = static_cast<std::int64_t>(hidden);
  // Padded objects have no valid step; give them one so the max stays finite.
  auto step_valid = history.select(-1, kStepFeatures - 1) > 0.5;  // B x N x 5
  step_valid.select(-1, prediction::learned::kHistorySteps - 1).logical_or_(valid.logical_not());
  const auto p = torch::relu(poly1(history));
  const auto g = masked_step_max(p, step_valid);
  const auto cat = torch::cat({p, g.unsqueeze(2).expand_as(p)}, -1);
  const auto a = poly3(masked_step_max(torch::relu(poly2(cat)), step_valid));  // B x N x D
  const auto pc = pos2(torch::relu(pos1(scene)));
  auto x = a;
  for (const auto& module : *encoder) {
    auto* l = module->as<EncoderLayerImpl>();
    const auto xp = x + pc;
    x = l->norm1(x + l->attn(xp, xp, x, valid));
    x = l->norm2(x + l->ff2(torch::relu(l->ff1(x))));
  }
  TransformerOutput out;
  out.dense = dense(x);
  const auto fc = fuse_norm(x + fuse(torch::cat({x, out.dense}, -1)));
  out.dense = out.dense.reshape({b, n, kFutureSteps, 2});
  const auto e = int2(torch::relu(int1(intention_points / prediction::learned::kOutputScale)));
  const auto pi = e.view({1, 1, m, d}) + pc.unsqueeze(2);  // B x N x M x D
  auto q = fc.unsqueeze(2).expand({b, n, m, d}).contiguous();
  const auto keys = fc + pc;
  for (const auto& module : *decoder) {
    auto* l = module->as<DecoderLayerImpl>();
    const auto qp = q + pi;
    q = l->norm1(q + l->agent_attn(qp, qp, q));  // Eq. 1, over M per object
    const auto cross = l->cross_attn((q + pi).reshape({b, n * m, d}), keys, fc, valid);
    q = l->norm2(q + cross.reshape({b, n, m, d}));  // Eq. 2
    if (joint) {                                    // Eq. 3, over N per mode
      const auto view = q.permute({0, 2, 1, 3});    // B x M x N x D
      const auto vp = (q + pi).permute({0, 2, 1, 3});
      const auto s = l->scene_attn(vp, vp, view, valid.unsqueeze(1).expand({b, m, n}));
      q = l->norm3(q + s.permute({0, 2, 1, 3}));
    }
    q = l->norm4(q + l->ff2(torch::relu(l->ff1(q))));
  }
  out.raw = reg2(torch::relu(reg1(q))).reshape({b, n, m, kFutureSteps, kGaussianParams});
  const auto score = score2(torch::relu(score1(q))).squeeze(-1);  // B x N x M
  if (joint) {
    const auto w = valid.to(torch::kFloat32).unsqueeze(-1);
    out.logits = (score * w).sum(1) / w.sum(1).clamp_min(1.0);
  } else {
    out.logits = score;
  }
  return out;
}

DecodedGaussian decode(const torch::Tensor& raw) {
  using namespace prediction::learned;
  return {raw.slice(-1, 0, 2) * kOutputScale, raw.slice(-1, 2, 4).clamp(kLogSigmaMin, kLogSigmaMax),
          raw.select(-1, 4).clamp(-kRhoMax, kRhoMax)};
}

torch::Tensor gaussian_nll(const DecodedGaussian& g, const torch::Tensor& target) {
  const auto d = target - g.mu;
  const auto sx = g.log_sigma.select(-1, 0).exp();
  const auto sy = g.log_sigma.select(-1, 1).exp();
  const auto dx = d.select(-1, 0) / sx;
  const auto dy = d.select(-1, 1) / sy;
  const auto one_minus = 1.0 - g.rho * g.rho;
  const auto z = dx * dx + dy * dy - 2.0 * g.rho * dx * dy;
  return g.log_sigma.select(-1, 0) + g.log_sigma.select(-1, 1) + 0.5 * one_minus.log() +
         z / (2.0 * one_minus);
}

std::map<std::string, prediction::Tensor, std::less<>> export_weights(
    const torch::nn::Module& module) {
  std::map<std::string, prediction::Tensor, std::less<>> out;
  const auto add = [&](const std::string& name, const torch::Tensor& t) {
    const auto c = t.detach().to(torch::kFloat32).contiguous().cpu();
    prediction::Tensor tensor;
    tensor.shape.assign(c.sizes().begin(), c.sizes().end());
    tensor.values.assign(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
    out.emplace(name, std::move(tensor));
  };
  for (const auto& p : module.named_parameters(true)) add(p.key(), p.value());
  for (const auto& b : module.named_buffers(true)) add(b.key(), b.value());
  return out;
}

}  // namespace cooperrisk::train
