// Training the LSTM baseline: every object is one unit; loss = Gaussian NLL of its
// future under the one mode, averaged over the future steps.
#include "cooperrisk/prediction/learned_features.hpp"
#include "task.hpp"
#include "torch_models.hpp"

namespace cooperrisk::train {

using namespace prediction::learned;

ObjectTensors object_tensors(const Dataset& d) {
  const auto a = d.objects();
  const auto opts = torch::TensorOptions().dtype(torch::kFloat32);
  auto blob = [&](const std::vector<float>& v, std::vector<std::int64_t> shape) {
    return torch::from_blob(const_cast<float*>(v.data()), shape, opts).clone();
  };
  return {blob(d.history, {a, kHistorySteps, kStepFeatures}), blob(d.scene, {a, kSceneFeatures}),
          blob(d.future, {a, prediction::kFutureSteps, 2})};
}

namespace {

class LstmTask final : public Task {
 public:
  LstmTask(const TrainOptions& o, const Dataset& train, const Dataset& val)
      : model_(o.hidden), train_(object_tensors(train)), val_(object_tensors(val)) {}

  torch::nn::Module& module() override { return *model_; }
  std::int64_t train_units() const override { return train_.history.size(0); }

  torch::Tensor loss(const std::vector<std::int64_t>& batch) override {
    const auto idx = torch::tensor(batch, torch::kInt64);
    const auto raw = model_->forward(train_.history.index_select(0, idx));
    return gaussian_nll(decode(raw), train_.future.index_select(0, idx)).mean();
  }

  std::pair<double, double> validate() override {
    torch::NoGradGuard no_grad;
    double ade = 0.0;
    double fde = 0.0;
    const std::int64_t n = val_.history.size(0);
    for (std::int64_t b = 0; b < n; b += 4096) {
      const auto e = std::min(n, b + 4096);
      const auto mu = decode(model_->forward(val_.history.slice(0, b, e))).mu;
      const auto dist = (mu - val_.future.slice(0, b, e)).norm(2, -1);  // B x 6
      ade += dist.mean(1).sum().item<double>();
      fde += dist.select(1, prediction::kFutureSteps - 1).sum().item<double>();
    }
    return {ade / static_cast<double>(n), fde / static_cast<double>(n)};
  }

  std::map<std::string, std::string, std::less<>> metadata() const override {
    return {{"model", "lstm"}, {"hidden", std::to_string(model_->hidden)}};
  }

 private:
  LstmModel model_;
  ObjectTensors train_, val_;
};

}  // namespace

std::unique_ptr<Task> make_lstm_task(const TrainOptions& o, const Dataset& train,
                                     const Dataset& val) {
  return std::make_unique<LstmTask>(o, train, val);
}

}  // namespace cooperrisk::train
