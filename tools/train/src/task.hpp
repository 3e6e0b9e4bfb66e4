#pragma once
// What the training loop needs from a model: its module, the number of training units
// (objects or scenes), the loss of a batch of units, validation errors and the metadata
// that goes into the weights file. One Task per model family.

#include <torch/torch.h>

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "trainer.hpp"

namespace cooperrisk::train {

class Task {
 public:
  virtual ~Task() = default;
  virtual torch::nn::Module& module() = 0;
  [[nodiscard]] virtual std::int64_t train_units() const = 0;
  /// Mean loss over the training units `batch` (indices < train_units()).
  [[nodiscard]] virtual torch::Tensor loss(const std::vector<std::int64_t>& batch) = 0;
  /// minADE and minFDE [m] over the validation objects (best of the model's modes).
  [[nodiscard]] virtual std::pair<double, double> validate() = 0;
  [[nodiscard]] virtual std::map<std::string, std::string, std::less<>> metadata() const = 0;
};

/// The task of options.model; std::invalid_argument for an unknown model.
[[nodiscard]] std::unique_ptr<Task> make_task(const TrainOptions& options, const Dataset& train,
                                              const Dataset& val);

/// The per-object tensors of a dataset: history A x 5 x 13, scene A x 4, future A x 6 x 2.
struct ObjectTensors {
  torch::Tensor history, scene, future;
};
[[nodiscard]] ObjectTensors object_tensors(const Dataset& data);

[[nodiscard]] std::unique_ptr<Task> make_lstm_task(const TrainOptions& options,
                                                   const Dataset& train, const Dataset& val);
/// joint = cooperrisk (scene-level attention, scene modes), else cooperrisk_marginal.
[[nodiscard]] std::unique_ptr<Task> make_transformer_task(const TrainOptions& options,
                                                          const Dataset& train, const Dataset& val,
                                                          bool joint);

}  // namespace cooperrisk::train
