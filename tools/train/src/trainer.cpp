#include "trainer.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>

#include "cooperrisk/prediction/safetensors.hpp"
#include "task.hpp"
#include "torch_models.hpp"

namespace cooperrisk::train {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// One line on stderr, redrawn in place when stderr is a terminal; otherwise only the
// end-of-epoch lines are written (logs of background runs stay readable).
class ProgressBar {
 public:
  explicit ProgressBar(bool enabled) : tty_(enabled && ::isatty(STDERR_FILENO) != 0) {}
  void batch(int epoch, int epochs, double fraction, double loss, double last_val_ade) {
    if (!tty_) return;
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(std::lround(fraction * kWidth));
    std::fprintf(
        stderr, "\repoch %d/%d [%s%s] loss %8.4f | val minADE %s", epoch, epochs,
        std::string(static_cast<std::size_t>(filled), '#').c_str(),
        std::string(static_cast<std::size_t>(kWidth - filled), '.').c_str(), loss,
        last_val_ade > 0.0 ? (std::to_string(last_val_ade).substr(0, 6) + " m").c_str() : "-");
  }
  void epoch(const EpochStats& s, int epochs) {
    std::fprintf(stderr,
                 "%sepoch %d/%d lr %.2e loss %.4f val minADE %.4f m minFDE %.4f m (%.0f s)\n",
                 tty_ ? "\r\033[K" : "", s.epoch, epochs, s.lr, s.train_loss, s.val_min_ade_m,
                 s.val_min_fde_m, s.wall_s);
  }

 private:
  bool tty_;
};

void set_lr(torch::optim::Optimizer& opt, double lr) {
  for (auto& group : opt.param_groups()) group.options().set_lr(lr);
}

}  // namespace

std::unique_ptr<Task> make_task(const TrainOptions& o, const Dataset& train, const Dataset& val) {
  if (o.model == "lstm") return make_lstm_task(o, train, val);
  if (o.model == "cooperrisk") return make_transformer_task(o, train, val, true);
  if (o.model == "cooperrisk_marginal") return make_transformer_task(o, train, val, false);
  throw std::invalid_argument("--model \"" + o.model +
                              "\": expected lstm, cooperrisk or cooperrisk_marginal");
}

TrainReport train_model(const TrainOptions& o, const Dataset& train, const Dataset& val) {
  if (o.epochs < 1 || o.batch < 1 || o.hidden < 1 || !(o.lr > 0.0) || o.decay_every_epochs < 1) {
    throw std::invalid_argument("epochs, batch, hidden, lr and decay_every_epochs must be > 0");
  }
  for (const auto& [name, weight] : {std::pair{"object_loss_weight", o.object_loss_weight},
                                      std::pair{"overlap_loss_weight", o.overlap_loss_weight}}) {
    if (!(weight >= 0.0) || !std::isfinite(weight)) {
      throw std::invalid_argument(std::string(name) + " must be a finite number >= 0");
    }
    if (weight > 0.0 && o.model != "cooperrisk") {
      throw std::invalid_argument(std::string(name) + " applies to the cooperrisk model only");
    }
  }
  if (train.objects() == 0 || val.objects() == 0) {
    throw std::invalid_argument("the training and the validation data need objects");
  }
  torch::manual_seed(o.seed);
  at::set_num_threads(o.threads);
  const auto start = Clock::now();
  auto task = make_task(o, train, val);
  auto params = task->module().parameters();
  TrainReport report;
  for (const auto& p : params) report.parameters += p.numel();
  std::unique_ptr<torch::optim::Optimizer> opt;
  if (o.decoupled_weight_decay) {
    opt = std::make_unique<torch::optim::AdamW>(
        params, torch::optim::AdamWOptions(o.lr).weight_decay(o.weight_decay));
  } else {
    opt = std::make_unique<torch::optim::Adam>(
        params, torch::optim::AdamOptions(o.lr).weight_decay(o.weight_decay));
  }
  std::mt19937_64 rng(o.seed);
  std::vector<std::int64_t> order(static_cast<std::size_t>(task->train_units()));
  std::iota(order.begin(), order.end(), 0);
  ProgressBar bar(o.progress);
  auto best = export_weights(task->module());
  double best_ade = std::numeric_limits<double>::infinity();
  double last_ade = 0.0;
  for (int epoch = 1; epoch <= o.epochs; ++epoch) {
    const double lr = o.lr * std::pow(o.lr_decay, (epoch - 1) / o.decay_every_epochs);
    set_lr(*opt, lr);
    task->module().train();
    std::shuffle(order.begin(), order.end(), rng);
    double loss_sum = 0.0;
    int batches = 0;
    for (std::size_t b = 0; b < order.size(); b += static_cast<std::size_t>(o.batch)) {
      const std::size_t e = std::min(order.size(), b + static_cast<std::size_t>(o.batch));
      const std::vector<std::int64_t> batch(order.begin() + static_cast<std::ptrdiff_t>(b),
                                            order.begin() + static_cast<std::ptrdiff_t>(e));
      opt->zero_grad();
      const auto loss = task->loss(batch);
      loss.backward();
      torch::nn::utils::clip_grad_norm_(params, 5.0);
      opt->step();
      loss_sum += loss.item<double>();
      ++batches;
      bar.batch(epoch, o.epochs, static_cast<double>(e) / static_cast<double>(order.size()),
                loss_sum / batches, last_ade);
    }
    task->module().eval();
    const auto [ade, fde] = task->validate();
    last_ade = ade;
    EpochStats s{epoch, lr, loss_sum / std::max(1, batches), ade, fde, seconds_since(start)};
    report.epochs.push_back(s);
    bar.epoch(s, o.epochs);
    if (ade < best_ade) {
      best_ade = ade;
      best = export_weights(task->module());
      report.best_epoch = epoch;
    }
    if (s.wall_s > o.max_minutes * 60.0) break;
  }
  auto meta = task->metadata();
  meta["train_seed"] = std::to_string(o.seed);
  meta["best_epoch"] = std::to_string(report.best_epoch);
  prediction::write_safetensors(o.out, best, meta);
  report.wall_s = seconds_since(start);
  return report;
}

}  // namespace cooperrisk::train
