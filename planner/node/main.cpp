// cooperrisk-planner: the risk-aware MPC planner of one CAV.
// Process contract (options, ready line, signals, exit codes): cooperrisk/cli/node_process.hpp.
#include <CLI/CLI.hpp>
#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cooperrisk/cli/node_process.hpp"
#include "cooperrisk/core/config.hpp"
#include "cooperrisk/planner/planner_node.hpp"
#include "cooperrisk/planner/scenario_route.hpp"

int main(int argc, char** argv) {
  using namespace cooperrisk;
  constexpr const char* kProgram = "cooperrisk-planner";
  CLI::App app{"cooperrisk-planner: risk-aware MPC over the ego's temporal risk maps"};
  cli::NodeOptions options;
  std::string scenario_file;
  std::string ego_id;
  std::vector<std::string> wait_for;
  bool print_config = false;
  std::uint64_t ticks = 0;
  cli::add_node_options(app, options, "planner YAML (ego_id, scenario, route, mpc, ...)", false);
  app.add_option("--ego", ego_id, "override the config's ego_id");
  app.add_option("--scenario", scenario_file, "override the config's scenario (lane graph, route)")
      ->check(CLI::ExistingFile);
  app.add_option("--wait-for", wait_for,
                 "risk nodes whose tick reports each tick waits for (lock-step, comma-separated)")
      ->delimiter(',');
  app.add_option("--ticks", ticks, "exit after this many ticks (0 = until a signal or --timeout)");
  app.add_flag("--print-config", print_config,
               "print the effective config (defaults + file + flags) as YAML and exit");
  CLI11_PARSE(app, argc, argv);

  return cli::run_guarded(kProgram, [&] {
    cli::StopSignal stop(options.timeout_s);
    const std::string& config_file = options.config_file;
    const std::string source = config_file.empty() ? "config" : config_file;
    planner::PlannerNodeConfig config;
    if (!config_file.empty()) config = config::load_file<planner::PlannerNodeConfig>(config_file);
    config.scenario =
        scenario_file.empty() ? cli::path_beside(config_file, config.scenario) : scenario_file;
    if (!ego_id.empty()) config.ego_id = ego_id;
    if (!wait_for.empty()) config.wait_for = wait_for;
    if (config.node_name == "planner" && !config.ego_id.empty())
      config.node_name = "planner_" + config.ego_id;
    if (print_config) {
      std::cout << config::to_yaml(config);
      return cli::kExitOk;
    }
    if (auto e = planner::validate(config)) throw std::invalid_argument(source + ": " + *e);
    std::optional<planner::ScenarioRoute> route;
    if (!config.scenario.empty())
      route = planner::load_scenario_route(config.scenario, config.ego_id);
    const bus::DdsConfig dds = cli::load_dds_config(options);
    if (options.check_config) {
      cli::report_config_ok(kProgram, options);
      return cli::kExitOk;
    }
    SystemClock clock;
    auto bus = cli::make_node_bus(options, dds, config.node_name, clock);
    planner::PlannerNode node(*bus, config, route ? route->lanes() : nullptr,
                              route ? route->preferred_lanes : std::set<map::LaneId>{});
    cli::report_ready(kProgram, config.node_name, options, dds);
    while (stop.keep_running() && (ticks == 0 || node.counters().ticks < ticks)) {
      bus->spin_once(std::chrono::milliseconds(10));
      node.poll();
    }
    node.flush(cli::kExitFlushTimeout);
    const planner::PlannerNodeCounters& c = node.counters();
    const double plans = c.plans > 0 ? static_cast<double>(c.plans) : 1.0;
    std::cout << nlohmann::ordered_json{{"node", config.node_name},
                                        {"ego", config.ego_id},
                                        {"ticks", c.ticks},
                                        {"plans", c.plans},
                                        {"fallbacks", c.fallbacks},
                                        {"inputs", c.inputs},
                                        {"inputs_rejected", c.inputs_rejected},
                                        {"ego_missing", c.ego_missing},
                                        {"wait_timeouts", c.wait_timeouts},
                                        {"input_wait_timeouts", c.input_wait_timeouts},
                                        {"solve_ms_mean", 1e3 * c.solve_s_sum / plans},
                                        {"solve_ms_max", 1e3 * c.solve_s_max}}
                     .dump()
              << "\n";
    const bool complete = ticks == 0 || c.ticks >= ticks || stop.signal_received() != 0;
    return complete ? cli::kExitOk : cli::kExitFailure;
  });
}
