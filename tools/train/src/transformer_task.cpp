// Training the CooperRisk transformer: a unit is one scene (an ego view), padded to the
// batch's largest object count. Loss (issue 7, REFERENCE.md section 9):
//  * joint: the positive mode j* = the hypothesis with the lowest total ADE over the
//    scene's objects; Gaussian NLL of every object's mode j* + cross-entropy of the
//    scene scores against j*;
//    with object_loss_weight > 0, + that weight x the NLL of each object's own best mode
//    j*_i (the scores stay scene-level);
//    with overlap_loss_weight > 0, + that weight x the footprint overlap of the objects'
//    means within each joint mode (footprint_overlap.hpp), per object;
//  * marginal: j*_i per object (lowest ADE), NLL + cross-entropy per object;
//  * both: + the dense future regression's mean displacement [m] / kOutputScale.
#include <random>

#include "cooperrisk/prediction/learned_features.hpp"
#include "footprint_overlap.hpp"
#include "task.hpp"
#include "torch_models.hpp"

namespace cooperrisk::train {

using namespace prediction::learned;
using prediction::kFutureSteps;

namespace {

// Seeded k-means (k-means++ start) of the training futures' end points: the intention
// points of the M modes [m, agent frame].
torch::Tensor intention_points(const torch::Tensor& future, int modes, std::uint64_t seed) {
  const auto ends = future.select(1, kFutureSteps - 1).contiguous();  // A x 2
  const auto a = ends.size(0);
  std::mt19937_64 rng(seed);
  std::vector<std::int64_t> chosen{static_cast<std::int64_t>(rng() % a)};
  auto centres = ends.index_select(0, torch::tensor(chosen));
  for (int c = 1; c < modes; ++c) {
    const auto d2 = torch::cdist(ends, centres).amin(1).square();
    const double total = d2.sum().item<double>();
    std::uniform_real_distribution<double> u(0.0, total);
    double r = u(rng);
    const auto acc = d2.cumsum(0);
    const auto pick = (acc < r).sum().item<std::int64_t>();
    chosen.push_back(std::min(pick, a - 1));
    centres = ends.index_select(0, torch::tensor(chosen));
  }
  for (int it = 0; it < 30; ++it) {
    const auto label = torch::cdist(ends, centres).argmin(1);
    for (int c = 0; c < modes; ++c) {
      const auto members = ends.index({label == c});
      if (members.size(0) > 0) centres[c] = members.mean(0);
    }
  }
  return centres;
}

struct Padded {
  torch::Tensor history, scene, future, valid;  // B x N x ...
};

class TransformerTask final : public Task {
 public:
  TransformerTask(const TrainOptions& o, const Dataset& train, const Dataset& val, bool joint)
      : joint_(joint),
        object_loss_weight_(o.object_loss_weight),
        overlap_loss_weight_(o.overlap_loss_weight),
        train_(object_tensors(train)),
        val_(object_tensors(val)),
        train_begin_(train.scene_begin),
        val_begin_(val.scene_begin),
        model_(o.hidden, o.heads, o.modes, 2, 2, joint,
               intention_points(train_.future, o.modes, o.seed)) {}

  torch::nn::Module& module() override { return *model_; }
  std::int64_t train_units() const override {
    return static_cast<std::int64_t>(train_begin_.size()) - 1;
  }

  torch::Tensor loss(const std::vector<std::int64_t>& batch) override {
    const Padded p = pad(train_, train_begin_, batch);
    const auto out = model_->forward(p.history, p.scene, p.valid);
    const auto g = decode(out.raw);                                  // B N M 6 (2)
    const auto target = p.future.unsqueeze(2);                       // B N 1 6 2
    const auto nll = gaussian_nll(g, target).mean(-1);               // B N M
    const auto err = (g.mu - target).norm(2, -1).mean(-1).detach();  // B N M
    const auto w = p.valid.to(torch::kFloat32);                      // B N
    const auto count = w.sum().clamp_min(1.0);
    const auto own_best = err.argmin(2, true);  // B N 1: each object's best mode j*_i
    torch::Tensor nll_pos;
    torch::Tensor ce;
    if (joint_) {
      const auto best = (err * w.unsqueeze(-1)).sum(1).argmin(1);  // B
      nll_pos =
          nll.gather(2, best.view({-1, 1, 1}).expand({nll.size(0), nll.size(1), 1})).squeeze(-1);
      ce = torch::nn::functional::cross_entropy(out.logits, best);
      if (object_loss_weight_ > 0.0) {
        nll_pos = nll_pos + object_loss_weight_ * nll.gather(2, own_best).squeeze(-1);
      }
    } else {
      nll_pos = nll.gather(2, own_best).squeeze(-1);
      const auto logp = torch::log_softmax(out.logits, -1).gather(2, own_best).squeeze(-1);
      ce = -(logp * w).sum() / count;
    }
    const auto dense_err = (out.dense * kOutputScale - p.future).norm(2, -1).mean(-1);
    auto total = (nll_pos * w).sum() / count + ce + (dense_err * w).sum() / count / kOutputScale;
    if (overlap_loss_weight_ > 0.0) {
      total = total + overlap_loss_weight_ * mean_footprint_overlap(p.history, p.scene, g.mu, p.valid).sum() / count;
    }
    return total;
  }

  std::pair<double, double> validate() override {
    torch::NoGradGuard no_grad;
    double ade = 0.0;
    double fde = 0.0;
    double objects = 0.0;
    const auto scenes = static_cast<std::int64_t>(val_begin_.size()) - 1;
    for (std::int64_t s = 0; s < scenes; s += 64) {
      std::vector<std::int64_t> batch;
      for (std::int64_t k = s; k < std::min(scenes, s + 64); ++k) batch.push_back(k);
      const Padded p = pad(val_, val_begin_, batch);
      const auto mu = decode(model_->forward(p.history, p.scene, p.valid).raw).mu;
      const auto dist = (mu - p.future.unsqueeze(2)).norm(2, -1);  // B N M 6
      const auto w = p.valid.to(torch::kFloat32);
      ade += (dist.mean(-1).amin(-1) * w).sum().item<double>();
      fde += (dist.select(-1, kFutureSteps - 1).amin(-1) * w).sum().item<double>();
      objects += w.sum().item<double>();
    }
    return {ade / objects, fde / objects};
  }

  std::map<std::string, std::string, std::less<>> metadata() const override {
    return {{"model", joint_ ? "cooperrisk" : "cooperrisk_marginal"},
            {"hidden", std::to_string(model_->hidden)},
            {"heads", std::to_string(model_->heads)},
            {"modes", std::to_string(model_->modes)},
            {"encoder_layers", std::to_string(model_->encoder->size())},
            {"decoder_layers", std::to_string(model_->decoder->size())}};
  }

 private:
  // The scenes `batch` gathered into B x N_max tensors (padding rows are zero, invalid).
  static Padded pad(const ObjectTensors& t, const std::vector<std::int64_t>& begin,
                    const std::vector<std::int64_t>& batch) {
    std::int64_t n_max = 1;
    for (const auto s : batch) {
      n_max = std::max(n_max,
                       begin[static_cast<std::size_t>(s) + 1] - begin[static_cast<std::size_t>(s)]);
    }
    const auto b = static_cast<std::int64_t>(batch.size());
    std::vector<std::int64_t> index(static_cast<std::size_t>(b * n_max), 0);
    std::vector<std::uint8_t> valid(static_cast<std::size_t>(b * n_max), 0);
    for (std::int64_t i = 0; i < b; ++i) {
      const auto s = static_cast<std::size_t>(batch[static_cast<std::size_t>(i)]);
      for (std::int64_t k = 0; k < begin[s + 1] - begin[s]; ++k) {
        index[static_cast<std::size_t>(i * n_max + k)] = begin[s] + k;
        valid[static_cast<std::size_t>(i * n_max + k)] = 1;
      }
    }
    const auto idx = torch::tensor(index, torch::kInt64);
    const auto v = torch::from_blob(valid.data(), {b, n_max}, torch::kUInt8).to(torch::kBool);
    const auto vf = v.to(torch::kFloat32);
    const auto take = [&](const torch::Tensor& x) {
      auto shape = x.sizes().vec();
      shape[0] = n_max;
      shape.insert(shape.begin(), b);
      auto g = x.index_select(0, idx).reshape(shape);
      auto mask_shape = std::vector<std::int64_t>{b, n_max};
      mask_shape.resize(shape.size(), 1);
      return g * vf.reshape(mask_shape);
    };
    return {take(t.history), take(t.scene), take(t.future), v};
  }

  bool joint_;
  double object_loss_weight_;
  double overlap_loss_weight_;
  ObjectTensors train_, val_;
  std::vector<std::int64_t> train_begin_, val_begin_;
  TransformerModel model_;
};

}  // namespace

std::unique_ptr<Task> make_transformer_task(const TrainOptions& o, const Dataset& train,
                                            const Dataset& val, bool joint) {
  return std::make_unique<TransformerTask>(o, train, val, joint);
}

}  // namespace cooperrisk::train
