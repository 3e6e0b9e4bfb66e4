// cooperrisk-fusion: the roadside fusion server (late fusion + tracking per ego CAV).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <iostream>

#include "cooperrisk/bus/bus_factory.hpp"
#include "cooperrisk/core/config.hpp"
#include "cooperrisk/fusion/fusion_node.hpp"

int main(int argc, char** argv) {
  using namespace cooperrisk;
  CLI::App app{"cooperrisk-fusion: per-ego late fusion and tracking of the agents' detections"};
  std::string config_file, bus_name = "cyclone", mode;
  std::vector<std::string> wait_for, egos;
  std::uint32_t domain = 0;
  bool loopback = false, print_config = false;
  std::uint64_t ticks = 0;
  double timeout_s = 60.0;
  app.add_option("--config", config_file, "fusion YAML (mode, egos, fusion, gate, tracker)")
      ->check(CLI::ExistingFile);
  app.add_option("--mode", mode, "override the config's perception mode")
      ->check(CLI::IsMember({"v2x", "single", "gt"}));
  app.add_option("--egos", egos, "override the config's ego CAVs (comma-separated)")
      ->delimiter(',');
  app.add_option("--wait-for", wait_for,
                 "agents whose tick reports each tick waits for (lock-step, comma-separated)")
      ->delimiter(',');
  app.add_option("--bus", bus_name, "fastdds or cyclone")
      ->check(CLI::IsMember({"fastdds", "cyclone"}));
  app.add_option("--domain", domain, "DDS domain id");
  app.add_flag("--loopback", loopback, "DDS on 127.0.0.1 only, no multicast");
  app.add_option("--ticks", ticks, "exit after fusing this many ticks (0 = run until --timeout)");
  app.add_option("--timeout", timeout_s, "exit after this many wall seconds");
  app.add_flag("--print-config", print_config,
               "print the effective config (defaults + file + flags) as YAML and exit");
  CLI11_PARSE(app, argc, argv);

  fusion::FusionNodeConfig config;
  try {
    if (!config_file.empty()) config = config::load_file<fusion::FusionNodeConfig>(config_file);
    if (!mode.empty()) config::load_string_into(config, "mode: " + mode, "--mode");
  } catch (const config::ConfigError& e) {
    std::cerr << "cooperrisk-fusion: " << e.what() << "\n";
    return 2;
  }
  if (!egos.empty()) config.egos = egos;
  if (!wait_for.empty()) config.wait_for = wait_for;
  if (print_config) {
    std::cout << config::to_yaml(config);
    return 0;
  }
  SystemClock clock;
  auto bus = bus::make_bus(*bus::parse_bus_kind(bus_name), bus::dds_config_for(domain, loopback),
                           config.node_name, clock);
  std::unique_ptr<fusion::FusionNode> node;
  try {
    node = std::make_unique<fusion::FusionNode>(*bus, config);
  } catch (const std::invalid_argument& e) {
    std::cerr << "cooperrisk-fusion: " << (config_file.empty() ? "config" : config_file) << ": "
              << e.what() << "\n";
    return 2;
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline &&
         (ticks == 0 || node->counters().ticks < ticks)) {
    bus->spin_once(std::chrono::milliseconds(10));
    node->poll();
  }
  const fusion::FusionNodeCounters& c = node->counters();
  std::cout << "{\"node\": \"" << config.node_name << "\", \"ticks\": " << c.ticks
            << ", \"views\": " << c.views << ", \"frames_received\": " << c.frames_received
            << ", \"frames_rejected\": " << c.frames_rejected
            << ", \"wait_timeouts\": " << c.wait_timeouts
            << ", \"ego_frame_missing\": " << c.ego_frame_missing << "}\n";
  return ticks == 0 || c.ticks >= ticks ? 0 : 1;
}
