// cooperrisk-agent: one CAV or roadside unit: simulated LiDAR, detection, V2X sharing.
// Process contract (options, ready line, signals, exit codes): cooperrisk/cli/node_process.hpp.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <iostream>
#include <memory>

#include "cooperrisk/agents/agent_node.hpp"
#include "cooperrisk/cli/node_process.hpp"
#include "cooperrisk/bus/inproc_bus.hpp"
#include "cooperrisk/core/config.hpp"

int main(int argc, char** argv) {
  using namespace cooperrisk;
  constexpr const char* kProgram = "cooperrisk-agent";
  CLI::App app{"cooperrisk-agent: a CAV or roadside unit sharing its detections over V2X"};
  cli::NodeOptions options;
  std::uint64_t ticks = 0;
  cli::add_node_options(app, options, "agent YAML (agent_id, scenario, detector, lidar, link)",
                        true);
  app.add_option("--ticks", ticks,
                 "exit after processing this many ground-truth ticks (0 = until a signal or "
                 "--timeout)");
  CLI11_PARSE(app, argc, argv);

  return cli::run_guarded(kProgram, [&] {
    cli::StopSignal stop(options.timeout_s);
    const auto config = config::load_file<agents::AgentNodeConfig>(options.config_file);
    const std::string scenario_path = cli::path_beside(options.config_file, config.scenario);
    const auto scenario = config::load_file<sim::ScenarioConfig>(scenario_path);
    const bus::DdsConfig dds = cli::load_dds_config(options);
    SystemClock clock;
    if (options.check_config) {
      bus::InProcessBus probe(clock);  // the node's own checks, without a network
      cli::naming_source(options.config_file, [&] { agents::AgentNode check(probe, config, scenario); });
      cli::report_config_ok(kProgram, options);
      return cli::kExitOk;
    }
    auto bus = cli::make_node_bus(options, dds, config.agent_id, clock);
    const auto node_ptr = cli::naming_source(options.config_file, [&] {
      return std::make_unique<agents::AgentNode>(*bus, config, scenario);
    });
    agents::AgentNode& node = *node_ptr;
    cli::report_ready(kProgram, config.agent_id, options, dds);
    while (stop.keep_running() && (ticks == 0 || node.counters().ticks < ticks)) {
      // Wall timing: wake up in time for the next held frame (the link's timer).
      std::chrono::nanoseconds wait = std::chrono::milliseconds(10);
      if (const auto next = node.time_to_next_release()) wait = std::min(wait, *next);
      bus->spin_once(wait);
      node.release_due();
    }
    node.flush(cli::kExitFlushTimeout);
    const auto& c = node.counters();
    const auto& l = node.link_counters();
    std::cout << "{\"agent_id\": \"" << config.agent_id << "\", \"ticks\": " << c.ticks
              << ", \"detections\": " << c.detections
              << ", \"frames_shared\": " << c.frames_shared << ", \"link_dropped\": " << l.dropped
              << ", \"rejected_inputs\": " << c.rejected_inputs << "}\n";
    const bool complete = ticks == 0 || c.ticks >= ticks || stop.signal_received() != 0;
    return complete ? cli::kExitOk : cli::kExitFailure;
  });
}
