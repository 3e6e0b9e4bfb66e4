// `cooperrisk eval RECORDING`: the metrics of a run from its recording alone
// (eval/recorded_run.hpp): the same metrics.json row the live run wrote, from the
// recorded ground truth, fused views, predictions, plans and status reports.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "cooperrisk/eval/recorded_run.hpp"
#include "cooperrisk/eval/run_metrics.hpp"

namespace cooperrisk::tools {
namespace {

struct EvalOptions {
  std::string recording;
  std::string output;
  bool json = false;
};

int run_eval(const EvalOptions& o) {
  auto run = eval::load_recorded_run(o.recording);
  if (!run) {
    std::cerr << "cooperrisk eval: " << run.error() << "\n";
    return 2;
  }
  eval::RunLabels labels = run->labels;
  if (labels.scenario.empty()) labels.scenario = std::filesystem::path(o.recording).stem();
  nlohmann::json metrics;
  metrics["runs"].push_back(
      eval::run_metrics_row(labels, run->result, run->closed_loop ? &run->result : nullptr));
  nlohmann::json run_config = nlohmann::json::object();
  if (const auto it = run->metadata.find("run_config"); it != run->metadata.end()) {
    run_config = nlohmann::json::parse(it->second, nullptr, false);
    if (run_config.is_discarded()) run_config = nlohmann::json::object();
  }
  metrics["config"] = eval::metrics_config(run_config);
  metrics["recording"] = {{"file", o.recording},
                          {"messages", run->messages},
                          {"unmatched_views", run->unmatched_views},
                          {"duplicate_truth_frames", run->duplicate_truth_frames},
                          {"closed_cleanly", run->metadata.count("closed_cleanly") > 0}};
  if (!o.output.empty()) {
    std::filesystem::create_directories(o.output);
    std::ofstream(std::filesystem::path(o.output) / "metrics.json") << metrics.dump(2) << "\n";
  }
  if (o.json) {
    std::cout << metrics.dump(2) << "\n";
  } else {
    std::cout << o.recording << ": " << run->messages << " messages, " << run->result.truth.size()
              << " ground-truth frames"
              << (run->metadata.count("closed_cleanly") > 0 ? "" : " (not closed cleanly)") << "\n"
              << eval::summary_table(metrics, false);
    if (!o.output.empty()) std::cout << "wrote " << o.output << "/metrics.json\n";
  }
  return 0;
}

}  // namespace

void add_eval_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<EvalOptions>();
  auto* cmd = app.add_subcommand(
      "eval", "the metrics of a run from its recording alone (AP, minADE/FDE, EPA, TOR, CR)");
  cmd->footer(
      "Example: cooperrisk run deploy/experiments/default.yaml --record run.db\n"
      "         cooperrisk eval run.db --json");
  cmd->add_option("recording", o->recording, "recording (cooperrisk record / run --record)")
      ->required();
  cmd->add_option("-o,--output", o->output, "also write DIR/metrics.json");
  cmd->add_flag("--json", o->json, "print metrics.json on stdout");
  cmd->callback([o, &exit_code] { exit_code = run_eval(*o); });
}

}  // namespace cooperrisk::tools
