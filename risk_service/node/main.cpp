// cooperrisk-risk: the risk service (multi-modal prediction and temporal risk maps per ego).
// Process contract (options, ready line, signals, exit codes): cooperrisk/cli/node_process.hpp.
#include <CLI/CLI.hpp>
#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cooperrisk/cli/node_process.hpp"
#include "cooperrisk/core/config.hpp"
#include "cooperrisk/prediction/registry.hpp"
#include "cooperrisk/risk/risk_node.hpp"
#include "cooperrisk/sim/scenario.hpp"

namespace {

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
  constexpr const char* kProgram = "cooperrisk-risk";
  CLI::App app{"cooperrisk-risk: predictions and temporal risk maps for every ego view"};
  cli::NodeOptions options;
  std::string scenario_file;
  std::string predictor_name;
  std::vector<std::string> wait_for;
  std::vector<std::string> egos;
  bool print_config = false;
  std::uint64_t ticks = 0;
  cli::add_node_options(app, options, "risk YAML (scenario, predictor, risk, risk_map, ...)",
                        false);
  app.add_option("--scenario", scenario_file, "override the config's scenario (its lane graph)")
      ->check(CLI::ExistingFile);
  app.add_option("--predictor", predictor_name, "override the config's predictor")
      ->check(CLI::IsMember(prediction::predictor_names()));
  app.add_option("--egos", egos, "override the config's egos (comma-separated)")->delimiter(',');
  app.add_option("--wait-for", wait_for,
                 "fusion nodes whose tick reports each tick waits for (lock-step, comma-separated)")
      ->delimiter(',');
  app.add_option("--ticks", ticks,
                 "exit after reporting this many ticks (0 = until a signal or --timeout)");
  app.add_flag("--print-config", print_config,
               "print the effective config (defaults + file + flags) as YAML and exit");
  CLI11_PARSE(app, argc, argv);

  return cli::run_guarded(kProgram, [&] {
    cli::StopSignal stop(options.timeout_s);
    const std::string& config_file = options.config_file;
    const std::string source = config_file.empty() ? "config" : config_file;
    risk::RiskNodeConfig config;
    if (!config_file.empty()) config = config::load_file<risk::RiskNodeConfig>(config_file);
    config.scenario =
        scenario_file.empty() ? cli::path_beside(config_file, config.scenario) : scenario_file;
    config.predictor_config = cli::path_beside(config_file, config.predictor_config);
    if (!predictor_name.empty()) config.predictor = predictor_name;
    if (!egos.empty()) config.egos = egos;
    if (!wait_for.empty()) config.wait_for = wait_for;
    if (print_config) {
      std::cout << config::to_yaml(config);
      return cli::kExitOk;
    }
    if (auto e = risk::validate(config)) throw std::invalid_argument(source + ": " + *e);
    auto predictor =
        prediction::make_predictor_from_file(config.predictor, config.predictor_config, source);
    std::unique_ptr<sim::WorldSource> world;  // owns the lane graph
    if (!config.scenario.empty()) {
      const auto scenario = config::load_file<sim::ScenarioConfig>(config.scenario);
      std::string error;
      world = sim::make_world(scenario, config.scenario, &error);
      if (!world) throw std::invalid_argument(config.scenario + ": " + error);
    }
    const bus::DdsConfig dds = cli::load_dds_config(options);
    if (options.check_config) {
      cli::report_config_ok(kProgram, options);
      return cli::kExitOk;
    }
    SystemClock clock;
    auto bus = cli::make_node_bus(options, dds, config.node_name, clock);
    risk::RiskNode node(*bus, config, std::move(predictor), world ? world->lane_graph() : nullptr);
    cli::report_ready(kProgram, config.node_name, options, dds);
    while (stop.keep_running() && (ticks == 0 || node.counters().ticks < ticks)) {
      bus->spin_once(std::chrono::milliseconds(10));
      node.poll();
    }
    node.flush(cli::kExitFlushTimeout);
    std::cout << summary(node, config.node_name).dump() << "\n";
    const bool complete =
        ticks == 0 || node.counters().ticks >= ticks || stop.signal_received() != 0;
    return complete ? cli::kExitOk : cli::kExitFailure;
  });
}
