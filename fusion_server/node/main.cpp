// cooperrisk-fusion: the roadside fusion server (late fusion + tracking per ego CAV).
// Process contract (options, ready line, signals, exit codes): cooperrisk/cli/node_process.hpp.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "cooperrisk/bus/inproc_bus.hpp"
#include "cooperrisk/cli/node_process.hpp"
#include "cooperrisk/core/config.hpp"
#include "cooperrisk/fusion/fusion_node.hpp"
#include "cooperrisk/sim/scenario.hpp"

int main(int argc, char** argv) {
  using namespace cooperrisk;
  constexpr const char* kProgram = "cooperrisk-fusion";
  CLI::App app{"cooperrisk-fusion: per-ego late fusion and tracking of the agents' detections"};
  cli::NodeOptions options;
  std::string mode;
  std::vector<std::string> wait_for, egos;
  bool print_config = false;
  std::uint64_t ticks = 0;
  cli::add_node_options(app, options, "fusion YAML (mode, egos, fusion, gate, tracker)", false);
  app.add_option("--mode", mode, "override the config's perception mode")
      ->check(CLI::IsMember({"v2x", "single", "gt"}));
  app.add_option("--egos", egos, "override the config's ego CAVs (comma-separated)")
      ->delimiter(',');
  app.add_option("--wait-for", wait_for,
                 "agents whose tick reports each tick waits for (lock-step, comma-separated)")
      ->delimiter(',');
  app.add_option("--ticks", ticks,
                 "exit after fusing this many ticks (0 = until a signal or --timeout)");
  app.add_flag("--print-config", print_config,
               "print the effective config (defaults + file + flags) as YAML and exit");
  CLI11_PARSE(app, argc, argv);

  return cli::run_guarded(kProgram, [&] {
    cli::StopSignal stop(options.timeout_s);
    const std::string source = options.config_file.empty() ? "config" : options.config_file;
    fusion::FusionNodeConfig config;
    if (!options.config_file.empty())
      config = config::load_file<fusion::FusionNodeConfig>(options.config_file);
    if (!mode.empty()) config::load_string_into(config, "mode: " + mode, "--mode");
    if (!egos.empty()) config.egos = egos;
    if (!wait_for.empty()) config.wait_for = wait_for;
    config.scenario = cli::path_beside(options.config_file, config.scenario);
    if (print_config) {
      std::cout << config::to_yaml(config);
      return cli::kExitOk;
    }
    // The scenario's buildings block views in the plausibility check.
    const auto view_blockers = [&] {
      if (config.scenario.empty()) return std::vector<geometry::Polygon>{};
      const auto scenario = config::load_file<sim::ScenarioConfig>(config.scenario);
      std::string error;
      const auto site = sim::scenario_site(scenario, &error);
      if (!site) throw std::invalid_argument("scenario " + config.scenario + ": " + error);
      return fusion::view_blockers_of(site->occluders);
    };
    const bus::DdsConfig dds = cli::load_dds_config(options);
    SystemClock clock;
    if (options.check_config) {
      bus::InProcessBus probe(clock);  // the node's own checks, without a network
      cli::naming_source(source, [&] { fusion::FusionNode check(probe, config, view_blockers()); });
      cli::report_config_ok(kProgram, options);
      return cli::kExitOk;
    }
    auto bus = cli::make_node_bus(options, dds, config.node_name, clock);
    const auto node = cli::naming_source(source, [&] {
      return std::make_unique<fusion::FusionNode>(*bus, config, view_blockers());
    });
    cli::report_ready(kProgram, config.node_name, options, dds);
    while (stop.keep_running() && (ticks == 0 || node->counters().ticks < ticks)) {
      bus->spin_once(std::chrono::milliseconds(10));
      node->poll();
    }
    node->flush(cli::kExitFlushTimeout);
    const fusion::FusionNodeCounters& c = node->counters();
    std::cout << "{\"node\": \"" << config.node_name << "\", \"ticks\": " << c.ticks
              << ", \"views\": " << c.views << ", \"frames_received\": " << c.frames_received
              << ", \"frames_rejected\": " << c.frames_rejected
              << ", \"wait_timeouts\": " << c.wait_timeouts
              << ", \"ego_frame_missing\": " << c.ego_frame_missing << "}\n";
    const bool complete = ticks == 0 || c.ticks >= ticks || stop.signal_received() != 0;
    return complete ? cli::kExitOk : cli::kExitFailure;
  });
}
