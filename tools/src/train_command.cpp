// `cooperrisk train ...`: the front end of the training tool cooperrisk-train
// (tools/train, docs/models.md). The trainer links libtorch, which nothing else in the
// project does, so it is a separate executable built only when libtorch is found; this
// command finds it next to `cooperrisk` (installed: the same directory; build tree:
// tools/train/) or on PATH and replaces this process with it, passing every argument on.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "subprocess.hpp"

namespace cooperrisk::tools {
namespace {

constexpr const char* kTrainer = "cooperrisk-train";

std::string find_trainer() {
  const std::filesystem::path self_dir = std::filesystem::path(self_executable()).parent_path();
  for (const auto& candidate : {self_dir / kTrainer, self_dir / "train" / kTrainer}) {
    if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  if (const char* path = std::getenv("PATH")) {
    std::string dirs = path;
    for (std::size_t start = 0; start <= dirs.size();) {
      const std::size_t end = std::min(dirs.find(':', start), dirs.size());
      const std::filesystem::path candidate =
          std::filesystem::path(dirs.substr(start, end - start)) / kTrainer;
      if (end > start && ::access(candidate.c_str(), X_OK) == 0) return candidate.string();
      start = end + 1;
    }
  }
  return {};
}

int run_train(const std::vector<std::string>& args) {
  const std::string trainer = find_trainer();
  if (trainer.empty()) {
    std::cerr << "cooperrisk train: the training tool " << kTrainer
              << " is not built: it needs libtorch (Debian package libtorch-dev, installed by "
                 "scripts/install-deps.sh); install it and rebuild. The shipped weights in "
                 "deploy/models do not need it.\n";
    return 2;
  }
  std::vector<char*> argv;
  std::string name = kTrainer;
  argv.push_back(name.data());
  std::vector<std::string> copy = args;
  for (std::string& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  ::execv(trainer.c_str(), argv.data());
  std::cerr << "cooperrisk train: cannot run " << trainer << ": " << std::strerror(errno) << "\n";
  return 1;
}

}  // namespace

void add_train_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "train", "train a learned predictor (runs cooperrisk-train; needs libtorch): lstm, cooperrisk");
  cmd->footer("Every argument goes to cooperrisk-train: cooperrisk train --help shows its own.\n"
              "Example: cooperrisk train --model cooperrisk --train-suite "
              "deploy/models/train_seeds.yaml\n"
              "           --val-suite deploy/models/validation_seeds.yaml --out model.safetensors");
  cmd->prefix_command();  // everything after `train` is the trainer's
  cmd->set_help_flag();   // --help too
  cmd->callback([cmd, &exit_code] { exit_code = run_train(cmd->remaining()); });
}

}  // namespace cooperrisk::tools
