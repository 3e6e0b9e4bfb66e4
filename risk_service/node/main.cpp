// cooperrisk-risk: the risk service (multi-modal prediction and temporal risk maps per ego).
#include <CLI/CLI.hpp>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cooperrisk/bus/bus_factory.hpp"
#include "cooperrisk/core/config.hpp"
#include "cooperrisk/prediction/registry.hpp"
#include "cooperrisk/risk/risk_node.hpp"
#include "cooperrisk/sim/scenario.hpp"

namespace {

// A path from the config file is relative to its folder; from the command line, as given.
std::string beside(const std::string& config_file, const std::string& path) {
  if (path.empty() || std::filesystem::path(path).is_absolute() || config_file.empty()) return path;
  return (std::filesystem::path(config_file).parent_path() / path).string();
}

nlohmann::ordered_json summary(const cooperrisk::risk::RiskNode& node, const std::string& name) {
  const cooperrisk::risk::RiskNodeCounters& c = node.counters();
  nlohmann::ordered_json j = {{"node", name},
                              {"ticks", c.ticks},
                              {"views", c.views},
                              {"predictions", c.predictions},
                              {"maps", c.maps},
                              {"objects_predicted", c.objects_predicted},
                              {"objects_rejected", c.objects_rejected},
                              {"prediction_errors", c.prediction_errors},
                              {"predictions_rejected", c.predictions_rejected},
                              {"wait_timeouts", c.wait_timeouts},
                              {"ego_speed_unknown", c.ego_speed_unknown},
                              {"publish_failed", c.publish_failed},
                              {"egos", nlohmann::ordered_json::object()}};
  for (const auto& [ego, e] : node.ego_counters()) {
    const double views = e.views > 0 ? static_cast<double>(e.views) : 1.0;
    const double maps = e.maps > 0 ? static_cast<double>(e.maps) : 1.0;
    j["egos"][ego] = {{"views", e.views},
                      {"predictions", e.predictions},
                      {"maps", e.maps},
                      {"predict_ms_mean", 1e3 * e.predict_s_sum / views},
                      {"predict_ms_max", 1e3 * e.predict_s_max},
                      {"risk_map_ms_mean", 1e3 * e.risk_map_s_sum / maps},
                      {"risk_map_ms_max", 1e3 * e.risk_map_s_max}};
  }
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace cooperrisk;
  CLI::App app{"cooperrisk-risk: predictions and temporal risk maps for every ego view"};
  std::string config_file;
  std::string scenario_file;
  std::string predictor_name;
  std::string bus_name = "cyclone";
  std::vector<std::string> wait_for;
  std::vector<std::string> egos;
  std::uint32_t domain = 0;
  bool loopback = false;
  bool print_config = false;
  std::uint64_t ticks = 0;
  double timeout_s = 60.0;
  app.add_option("--config", config_file, "risk YAML (scenario, predictor, risk, risk_map, ...)")
      ->check(CLI::ExistingFile);
  app.add_option("--scenario", scenario_file, "override the config's scenario (its lane graph)")
      ->check(CLI::ExistingFile);
  app.add_option("--predictor", predictor_name, "override the config's predictor")
      ->check(CLI::IsMember(prediction::predictor_names()));
  app.add_option("--egos", egos, "override the config's egos (comma-separated)")->delimiter(',');
  app.add_option("--wait-for", wait_for,
                 "fusion nodes whose tick reports each tick waits for (lock-step, comma-separated)")
      ->delimiter(',');
  app.add_option("--bus", bus_name, "fastdds or cyclone")
      ->check(CLI::IsMember({"fastdds", "cyclone"}));
  app.add_option("--domain", domain, "DDS domain id");
  app.add_flag("--loopback", loopback, "DDS on 127.0.0.1 only, no multicast");
  app.add_option("--ticks", ticks,
                 "exit after reporting this many ticks (0 = run until --timeout)");
  app.add_option("--timeout", timeout_s, "exit after this many wall seconds");
  app.add_flag("--print-config", print_config,
               "print the effective config (defaults + file + flags) as YAML and exit");
  CLI11_PARSE(app, argc, argv);

  risk::RiskNodeConfig config;
  const std::string source = config_file.empty() ? "config" : config_file;
  std::unique_ptr<prediction::Predictor> predictor;
  std::unique_ptr<sim::WorldSource> world;  // owns the lane graph
  try {
    if (!config_file.empty()) config = config::load_file<risk::RiskNodeConfig>(config_file);
    config.scenario = scenario_file.empty() ? beside(config_file, config.scenario) : scenario_file;
    config.predictor_config = beside(config_file, config.predictor_config);
    if (!predictor_name.empty()) config.predictor = predictor_name;
    if (!egos.empty()) config.egos = egos;
    if (!wait_for.empty()) config.wait_for = wait_for;
    if (print_config) {
      std::cout << config::to_yaml(config);
      return 0;
    }
    if (auto e = risk::validate(config)) throw std::invalid_argument(source + ": " + *e);
    predictor =
        prediction::make_predictor_from_file(config.predictor, config.predictor_config, source);
    if (!config.scenario.empty()) {
      const auto scenario = config::load_file<sim::ScenarioConfig>(config.scenario);
      std::string error;
      world = sim::make_world(scenario, config.scenario, &error);
      if (!world) throw std::invalid_argument(config.scenario + ": " + error);
    }
  } catch (const config::ConfigError& e) {  // names the file, key and line itself
    std::cerr << "cooperrisk-risk: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "cooperrisk-risk: " << e.what() << "\n";
    return 2;
  }
  SystemClock clock;
  auto bus = bus::make_bus(*bus::parse_bus_kind(bus_name), bus::dds_config_for(domain, loopback),
                           config.node_name, clock);
  risk::RiskNode node(*bus, config, std::move(predictor), world ? world->lane_graph() : nullptr);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline &&
         (ticks == 0 || node.counters().ticks < ticks)) {
    bus->spin_once(std::chrono::milliseconds(10));
    node.poll();
  }
  std::cout << summary(node, config.node_name).dump() << "\n";
  return ticks == 0 || node.counters().ticks >= ticks ? 0 : 1;
}
