// cooperrisk-world: runs a scenario and publishes v2x/clock and v2x/ground_truth.
#include <CLI/CLI.hpp>
#include <iostream>

#include "cooperrisk/bus/bus_factory.hpp"
#include "cooperrisk/core/config.hpp"
#include "cooperrisk/sim/scenario.hpp"
#include "cooperrisk/sim/world_node.hpp"

int main(int argc, char** argv) {
  using namespace cooperrisk;
  CLI::App app{"cooperrisk-world: publishes a scenario's clock and ground truth in sim time"};
  std::string scenario_file;
  sim::WorldNodeConfig node_config;
  std::string bus_name = "cyclone";
  std::uint32_t domain = 0;
  bool loopback = false;
  std::optional<double> duration_s;
  double real_time_factor = 0.0;
  app.add_option("--scenario", scenario_file, "scenario YAML (deploy/scenarios/*.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--bus", bus_name, "inproc, fastdds or cyclone")
      ->check(CLI::IsMember({"inproc", "fastdds", "cyclone"}));
  app.add_option("--domain", domain, "DDS domain id");
  app.add_flag("--loopback", loopback, "DDS on 127.0.0.1 only, no multicast (tests, one host)");
  app.add_option("--duration", duration_s,
                 "sim seconds to publish (default: the scenario's duration_s)");
  app.add_option("--rate", node_config.rate_hz, "ticks per sim second");
  app.add_option("--lock-step", node_config.lock_step_nodes, "nodes that must report each tick")
      ->delimiter(',');
  app.add_option("--lock-step-timeout", node_config.lock_step_timeout_s,
                 "wall seconds to wait for a report");
  app.add_flag("--closed-loop", node_config.closed_loop, "CAVs follow v2x/plan");
  app.add_option("--real-time-factor", real_time_factor,
                 "sim seconds per wall second; 0 = as fast as possible");
  CLI11_PARSE(app, argc, argv);

  sim::ScenarioConfig scenario;
  try {
    scenario = config::load_file<sim::ScenarioConfig>(scenario_file);
  } catch (const config::ConfigError& e) {
    std::cerr << "cooperrisk-world: " << e.what() << "\n";
    return 2;
  }
  if (std::string e = sim::validate(node_config); !e.empty()) {
    std::cerr << "cooperrisk-world: " << e << "\n";
    return 2;
  }
  std::string error;
  sim::ReplayLoadReport report;
  auto source = sim::make_world(scenario, scenario_file, &error, &report);
  if (!source) {
    std::cerr << "cooperrisk-world: " << scenario_file << ": " << error << "\n";
    return 2;
  }
  if (report.skipped_frames > 0 || report.skipped_files > 0) {
    std::cerr << "cooperrisk-world: " << scenario_file << ": skipped " << report.skipped_frames
              << " of " << report.frames << " frames (" << report.skipped_files
              << " bad agent files; the last good frame is held)\n";
    for (const std::string& p : report.problems) std::cerr << "  " << p << "\n";
  }
  SystemClock clock;
  auto bus = bus::make_bus(*bus::parse_bus_kind(bus_name), bus::dds_config_for(domain, loopback),
                           node_config.node_name, clock);
  sim::WorldNode node(*bus, *source, node_config);
  const sim::RunResult result = sim::run_world(
      *bus, node, *source, duration_s.value_or(scenario.duration_s), {real_time_factor, {}});
  const sim::WorldCounters& c = node.counters();
  std::cout << "{\"scenario\": \"" << scenario.name << "\", \"ticks\": " << c.ticks
            << ", \"wall_time_s\": " << result.wall_time_s
            << ", \"plans_applied\": " << c.plans_applied
            << ", \"stale_plan_ticks\": " << c.stale_plan_ticks
            << ", \"republished\": " << c.republished
            << ", \"ok\": " << (result.ok ? "true" : "false") << "}\n";
  if (!result.ok) {
    std::cerr << "cooperrisk-world: " << result.error << "\n";
    return 1;
  }
  return 0;
}
