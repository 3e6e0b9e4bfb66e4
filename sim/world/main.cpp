// cooperrisk-world: runs a scenario and publishes v2x/clock and v2x/ground_truth.
// Process contract (options, ready line, signals, exit codes): cooperrisk/cli/node_process.hpp.
#include <CLI/CLI.hpp>
#include <iostream>

#include "cooperrisk/cli/node_process.hpp"
#include "cooperrisk/core/config.hpp"
#include "cooperrisk/sim/scenario.hpp"
#include "cooperrisk/sim/world_node.hpp"
#include "cooperrisk/sim/world_process_config.hpp"

int main(int argc, char** argv) {
  using namespace cooperrisk;
  constexpr const char* kProgram = "cooperrisk-world";
  CLI::App app{"cooperrisk-world: publishes a scenario's clock and ground truth in sim time"};
  cli::NodeOptions options;
  std::string scenario_file;
  std::optional<double> duration_s, rate_hz, lock_step_timeout_s, real_time_factor;
  std::vector<std::string> lock_step;
  bool closed_loop = false;
  cli::add_node_options(app, options, "world YAML (scenario, duration_s, real_time_factor, world)",
                        false);
  app.add_option("--scenario", scenario_file, "override the config's scenario")
      ->check(CLI::ExistingFile);
  app.add_option("--duration", duration_s,
                 "sim seconds to publish (default: the scenario's duration_s)");
  app.add_option("--rate", rate_hz, "ticks per sim second");
  app.add_option("--lock-step", lock_step, "nodes that must report each tick")->delimiter(',');
  app.add_option("--lock-step-timeout", lock_step_timeout_s, "wall seconds to wait for a report");
  app.add_flag("--closed-loop", closed_loop, "CAVs follow v2x/plan");
  app.add_option("--real-time-factor", real_time_factor,
                 "sim seconds per wall second; 0 = as fast as possible");
  CLI11_PARSE(app, argc, argv);

  return cli::run_guarded(kProgram, [&] {
    cli::StopSignal stop(options.timeout_s);
    const std::string source = options.config_file.empty() ? "config" : options.config_file;
    sim::WorldProcessConfig config;
    if (!options.config_file.empty())
      config = config::load_file<sim::WorldProcessConfig>(options.config_file);
    config.scenario = scenario_file.empty() ? cli::path_beside(options.config_file, config.scenario)
                                            : scenario_file;
    if (duration_s) config.duration_s = duration_s;
    if (rate_hz) config.world.rate_hz = *rate_hz;
    if (!lock_step.empty()) config.world.lock_step_nodes = lock_step;
    if (lock_step_timeout_s) config.world.lock_step_timeout_s = *lock_step_timeout_s;
    if (closed_loop) config.world.closed_loop = true;
    if (real_time_factor) config.real_time_factor = *real_time_factor;
    if (config.scenario.empty())
      throw std::invalid_argument(source + ": scenario: required (a scenario YAML, or --scenario)");
    if (config.real_time_factor < 0.0)
      throw std::invalid_argument(source + ": real_time_factor: expected >= 0");
    if (std::string e = sim::validate(config.world); !e.empty())
      throw std::invalid_argument(source + ": " + e);
    const auto scenario = config::load_file<sim::ScenarioConfig>(config.scenario);
    std::string error;
    sim::ReplayLoadReport report;
    auto world = sim::make_world(scenario, config.scenario, &error, &report);
    if (!world) throw std::invalid_argument(config.scenario + ": " + error);
    if (report.skipped_frames > 0 || report.skipped_files > 0) {
      std::cerr << kProgram << ": " << config.scenario << ": skipped " << report.skipped_frames
                << " of " << report.frames << " frames (" << report.skipped_files
                << " bad agent files; the last good frame is held)\n";
      for (const std::string& p : report.problems) std::cerr << "  " << p << "\n";
    }
    const bus::DdsConfig dds = cli::load_dds_config(options);
    if (options.check_config) {
      cli::report_config_ok(kProgram, options);
      return cli::kExitOk;
    }
    SystemClock clock;
    auto bus = cli::make_node_bus(options, dds, config.world.node_name, clock);
    sim::WorldNode node(*bus, *world, config.world);
    cli::report_ready(kProgram, config.world.node_name, options, dds);
    const sim::RunResult result =
        sim::run_world(*bus, node, *world, config.duration_s.value_or(scenario.duration_s),
                       {config.real_time_factor, [&] { return stop.keep_running(); }});
    const sim::WorldCounters& c = node.counters();
    std::cout << "{\"scenario\": \"" << scenario.name << "\", \"ticks\": " << c.ticks
              << ", \"wall_time_s\": " << result.wall_time_s
              << ", \"plans_applied\": " << c.plans_applied
              << ", \"stale_plan_ticks\": " << c.stale_plan_ticks
              << ", \"republished\": " << c.republished
              << ", \"ok\": " << (result.ok ? "true" : "false") << "}\n";
    if (!result.ok) {
      std::cerr << kProgram << ": " << result.error << "\n";
      return cli::kExitFailure;
    }
    return cli::kExitOk;
  });
}
