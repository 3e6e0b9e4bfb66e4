// cooperrisk-planner: the risk-aware MPC planner of one CAV.
#include <CLI/CLI.hpp>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cooperrisk/bus/bus_factory.hpp"
#include "cooperrisk/core/config.hpp"
#include "cooperrisk/planner/planner_node.hpp"
#include "cooperrisk/planner/scenario_route.hpp"

namespace {

// A path from the config file is relative to its folder; from the command line, as given.
std::string beside(const std::string& config_file, const std::string& path) {
  if (path.empty() || std::filesystem::path(path).is_absolute() || config_file.empty()) return path;
  return (std::filesystem::path(config_file).parent_path() / path).string();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace cooperrisk;
  CLI::App app{"cooperrisk-planner: risk-aware MPC over the ego's temporal risk maps"};
  std::string config_file;
  std::string scenario_file;
  std::string ego_id;
  std::string bus_name = "cyclone";
  std::vector<std::string> wait_for;
  std::uint32_t domain = 0;
  bool loopback = false;
  bool print_config = false;
  std::uint64_t ticks = 0;
  double timeout_s = 60.0;
  app.add_option("--config", config_file, "planner YAML (ego_id, scenario, route, mpc, ...)")
      ->check(CLI::ExistingFile);
  app.add_option("--ego", ego_id, "override the config's ego_id");
  app.add_option("--scenario", scenario_file, "override the config's scenario (lane graph, route)")
      ->check(CLI::ExistingFile);
  app.add_option("--wait-for", wait_for,
                 "risk nodes whose tick reports each tick waits for (lock-step, comma-separated)")
      ->delimiter(',');
  app.add_option("--bus", bus_name, "fastdds or cyclone")
      ->check(CLI::IsMember({"fastdds", "cyclone"}));
  app.add_option("--domain", domain, "DDS domain id");
  app.add_flag("--loopback", loopback, "DDS on 127.0.0.1 only, no multicast");
  app.add_option("--ticks", ticks, "exit after this many ticks (0 = run until --timeout)");
  app.add_option("--timeout", timeout_s, "exit after this many wall seconds");
  app.add_flag("--print-config", print_config,
               "print the effective config (defaults + file + flags) as YAML and exit");
  CLI11_PARSE(app, argc, argv);

  planner::PlannerNodeConfig config;
  const std::string source = config_file.empty() ? "config" : config_file;
  std::optional<planner::ScenarioRoute> route;
  try {
    if (!config_file.empty()) config = config::load_file<planner::PlannerNodeConfig>(config_file);
    config.scenario = scenario_file.empty() ? beside(config_file, config.scenario) : scenario_file;
    if (!ego_id.empty()) config.ego_id = ego_id;
    if (!wait_for.empty()) config.wait_for = wait_for;
    if (config.node_name == "planner" && !config.ego_id.empty())
      config.node_name = "planner_" + config.ego_id;
    if (print_config) {
      std::cout << config::to_yaml(config);
      return 0;
    }
    if (auto e = planner::validate(config)) throw std::invalid_argument(source + ": " + *e);
    if (!config.scenario.empty())
      route = planner::load_scenario_route(config.scenario, config.ego_id);
  } catch (const config::ConfigError& e) {  // names the file, key and line itself
    std::cerr << "cooperrisk-planner: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "cooperrisk-planner: " << e.what() << "\n";
    return 2;
  }
  SystemClock clock;
  auto bus = bus::make_bus(*bus::parse_bus_kind(bus_name), bus::dds_config_for(domain, loopback),
                           config.node_name, clock);
  planner::PlannerNode node(*bus, config, route ? route->lanes() : nullptr,
                            route ? route->preferred_lanes : std::set<map::LaneId>{});
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline &&
         (ticks == 0 || node.counters().ticks < ticks)) {
    bus->spin_once(std::chrono::milliseconds(10));
    node.poll();
  }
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
                                      {"solve_ms_mean", 1e3 * c.solve_s_sum / plans},
                                      {"solve_ms_max", 1e3 * c.solve_s_max}}
                   .dump()
            << "\n";
  return ticks == 0 || c.ticks >= ticks ? 0 : 1;
}
