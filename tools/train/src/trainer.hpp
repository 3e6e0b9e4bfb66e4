#pragma once
// The training loop of the learned predictors (docs/models.md): Adam with weight decay,
// a LambdaLR-style step decay (lr = lr0 * decay^floor(epoch / decay_every_epochs)),
// seeded shuffling and initialisation, a progress bar with the loss and the validation
// minADE, a wall-time budget, and export of the best-validation weights to safetensors.

#include <cstdint>
#include <string>
#include <vector>

#include "training_data.hpp"

namespace cooperrisk::train {

struct TrainOptions {
  std::string model = "lstm";  ///< lstm, cooperrisk or cooperrisk_marginal
  std::string out;             ///< safetensors file written at the end
  std::uint64_t seed = 1;
  int epochs = 30;
  double max_minutes = 60.0;  ///< stop after the epoch that crosses this wall time
  double lr = 1e-4;
  double weight_decay = 0.01;
  bool decoupled_weight_decay = false;  ///< AdamW instead of Adam's L2 term
  double lr_decay = 0.5;
  int decay_every_epochs = 10;
  int batch = 256;  ///< objects (lstm) or scenes (transformers) per step
  int hidden = 64;
  int heads = 4;
  int modes = 6;
  /// cooperrisk: weight of a per-object positive-mode NLL beside the scene-level one
  /// (0 = the paper's joint loss).
  double object_loss_weight = 0.0;
  /// cooperrisk: weight of the footprint overlap of the objects' means within each joint
  /// mode [1/m^2] (footprint_overlap.hpp; 0 = the paper's joint loss).
  double overlap_loss_weight = 0.0;
  int threads = 1;
  bool progress = true;  ///< the progress bar on stderr (when it is a terminal)
};

struct EpochStats {
  int epoch = 0;
  double lr = 0.0;
  double train_loss = 0.0;  ///< mean over the epoch's batches
  double val_min_ade_m = 0.0;
  double val_min_fde_m = 0.0;
  double wall_s = 0.0;  ///< since the start of training
};

struct TrainReport {
  std::vector<EpochStats> epochs;
  int best_epoch = 0;  ///< the epoch whose weights were exported
  std::int64_t parameters = 0;
  double wall_s = 0.0;
};

/// Trains options.model on `train`, validates on `val` after every epoch and writes the
/// best-validation weights to options.out. Throws std::invalid_argument on bad options.
[[nodiscard]] TrainReport train_model(const TrainOptions& options, const Dataset& train,
                                      const Dataset& val);

}  // namespace cooperrisk::train
