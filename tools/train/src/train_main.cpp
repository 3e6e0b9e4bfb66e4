// cooperrisk-train: trains a learned predictor on simulator samples and exports its
// weights (docs/models.md). Built only when libtorch is found; the predictors run the
// weights in Eigen, so no other binary links libtorch.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cooperrisk/core/enum_name.hpp"
#include "trainer.hpp"
#include "training_data.hpp"

namespace {

using cooperrisk::train::Dataset;

using cooperrisk::fusion::PerceptionMode;
using cooperrisk::train::WorldSpec;

struct DataOptions {
  std::string train_suite;
  std::string val_suite;
  std::vector<std::string> train_commonroad;
  std::vector<std::string> train_tracks_csv;
  std::string cache_dir;
  double duration_s = 0.0;
  PerceptionMode histories = PerceptionMode::kGroundTruth;
};

// The data of `worlds`: from `cache` when it holds exactly these worlds (with these
// histories), else built (and cached).
Dataset data_of(const std::vector<WorldSpec>& worlds, const std::string& cache, double duration,
                PerceptionMode histories, const char* what) {
  std::vector<std::string> labels;
  for (const WorldSpec& w : worlds) labels.push_back(cooperrisk::train::data_label(w, histories));
  Dataset d;
  if (!cache.empty() && cooperrisk::train::load_dataset(cache, d)) {
    if (d.worlds == labels) {
      std::fprintf(stderr, "%s data: %s (cached, %zu worlds, %lld scenes, %lld objects)\n", what,
                   cache.c_str(), d.worlds.size(), static_cast<long long>(d.scenes()),
                   static_cast<long long>(d.objects()));
      return d;
    }
    std::fprintf(stderr, "%s data: %s holds other worlds, rebuilding it\n", what, cache.c_str());
  }
  const auto start = std::chrono::steady_clock::now();
  // The per-world count only on a terminal: in a log it would be one line of \r-joined
  // counts.
  const bool tty = ::isatty(STDERR_FILENO) == 1;
  d = cooperrisk::train::build_dataset(
      worlds, duration,
      [&](std::size_t done, std::size_t n) {
        if (tty) std::fprintf(stderr, "\r%s data: world %zu/%zu", what, done, n);
      },
      histories);
  std::fprintf(stderr, "%s%s data: %zu worlds, %lld scenes, %lld objects (%.0f s)\n",
               tty ? "\r" : "", what, d.worlds.size(), static_cast<long long>(d.scenes()),
               static_cast<long long>(d.objects()),
               std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  if (!cache.empty()) cooperrisk::train::save_dataset(d, cache);
  return d;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "cooperrisk-train: train a learned predictor (lstm, cooperrisk, cooperrisk_marginal)"};
  cooperrisk::train::TrainOptions o;
  DataOptions data;
  std::string report_path;
  app.add_option("--model", o.model, "lstm, cooperrisk or cooperrisk_marginal")
      ->check(CLI::IsMember({"lstm", "cooperrisk", "cooperrisk_marginal"}));
  app.add_option("--out", o.out, "weights file to write (safetensors)")->required();
  app.add_option("--train-suite", data.train_suite, "scenario suite of the training worlds")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--val-suite", data.val_suite, "scenario suite of the validation worlds")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--train-commonroad", data.train_commonroad,
                 "CommonRoad XML files added to the training worlds (repeatable)")
      ->check(CLI::ExistingFile);
  app.add_option("--train-tracks-csv", data.train_tracks_csv,
                 "tracks CSV files whose every scene is added to the training worlds (repeatable)")
      ->check(CLI::ExistingFile);
  std::string histories = "gt";
  app.add_option("--histories", histories,
                 "gt (ground truth, default), or v2x / single: the fusion server's tracks of "
                 "the scenario's agents in that mode (detector and tracker noise)")
      ->check(CLI::IsMember({"gt", "v2x", "single"}));
  app.add_option("--duration", data.duration_s, "seconds of each world (default: scenario's)");
  app.add_option("--cache-dir", data.cache_dir,
                 "keep the samples here (train[_v2x|_single].safetensors, val[...]); made if missing");
  app.add_option("--seed", o.seed, "seed of initialisation and shuffling");
  app.add_option("--epochs", o.epochs, "epochs at most");
  app.add_option("--max-minutes", o.max_minutes, "wall-time budget");
  app.add_option("--lr", o.lr, "initial learning rate (paper: 1e-4)");
  app.add_option("--weight-decay", o.weight_decay, "Adam weight decay (paper: 0.01)");
  app.add_flag("--adamw", o.decoupled_weight_decay, "decoupled weight decay (AdamW)");
  app.add_option("--lr-decay", o.lr_decay, "LambdaLR factor (paper: 0.5)");
  app.add_option("--decay-every", o.decay_every_epochs, "epochs between lr decays");
  app.add_option("--batch", o.batch, "objects (lstm) or scenes per step");
  app.add_option("--hidden", o.hidden, "feature dimension D");
  app.add_option("--heads", o.heads, "attention heads");
  app.add_option("--modes", o.modes, "modes M");
  app.add_option("--threads", o.threads, "intra-op threads");
  app.add_option("--object-loss-weight", o.object_loss_weight,
                 "cooperrisk: weight of a per-object positive-mode NLL beside the scene-level "
                 "one (default 0: the paper's joint loss)");
  app.add_option("--overlap-loss-weight", o.overlap_loss_weight,
                 "cooperrisk: weight of the overlap of the objects' predicted footprints within "
                 "each joint mode [1/m^2] (default 0: the paper's joint loss)");
  app.add_option("--report", report_path, "write the training report (JSON) here");
  bool quiet = false;
  app.add_flag("--no-progress", quiet, "no progress bar");
  CLI11_PARSE(app, argc, argv);
  o.progress = !quiet;
  for (const auto& [mode, name] : enum_names(PerceptionMode{})) {
    if (name == histories) data.histories = mode;
  }
  try {
    const auto train_worlds = cooperrisk::train::suite_worlds(data.train_suite);
    const auto val_worlds = cooperrisk::train::suite_worlds(data.val_suite);
    if (const auto e = cooperrisk::train::shared_world(train_worlds, val_worlds); !e.empty()) {
      std::cerr << "cooperrisk-train: " << e << "\n";
      return 2;
    }
    if (!data.cache_dir.empty()) std::filesystem::create_directories(data.cache_dir);
    const std::string suffix = data.histories == PerceptionMode::kGroundTruth
                                   ? std::string()
                                   : "_" + std::string(cooperrisk::enum_name(data.histories));
    const auto cache = [&](const char* f) {
      return data.cache_dir.empty() ? std::string()
                                    : data.cache_dir + "/" + f + suffix + ".safetensors";
    };
    auto train_all = train_worlds;
    for (auto& w : cooperrisk::train::recorded_worlds(data.train_commonroad, data.train_tracks_csv)) {
      train_all.push_back(std::move(w));
    }
    const Dataset train = data_of(train_all, cache("train"), data.duration_s,
                                  data.histories, "train");
    const Dataset val =
        data_of(val_worlds, cache("val"), data.duration_s, data.histories, "val");
    const auto report = cooperrisk::train::train_model(o, train, val);
    nlohmann::json j;
    j["model"] = o.model;
    j["out"] = o.out;
    j["seed"] = o.seed;
    j["histories"] = std::string(cooperrisk::enum_name(data.histories));
    j["train_worlds"] = train.worlds;
    if (o.model == "cooperrisk") {
      j["object_loss_weight"] = o.object_loss_weight;
      j["overlap_loss_weight"] = o.overlap_loss_weight;
    }
    j["parameters"] = report.parameters;
    j["train_objects"] = train.objects();
    j["val_objects"] = val.objects();
    j["best_epoch"] = report.best_epoch;
    j["wall_s"] = report.wall_s;
    for (const auto& e : report.epochs) {
      j["epochs"].push_back({{"epoch", e.epoch},
                             {"lr", e.lr},
                             {"loss", e.train_loss},
                             {"val_min_ade", e.val_min_ade_m},
                             {"val_min_fde", e.val_min_fde_m},
                             {"wall_s", e.wall_s}});
    }
    std::cout << j.dump(2) << "\n";
    if (!report_path.empty()) {
      std::FILE* f = std::fopen(report_path.c_str(), "w");
      if (f != nullptr) {
        std::fputs((j.dump(2) + "\n").c_str(), f);
        std::fclose(f);
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "cooperrisk-train: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
