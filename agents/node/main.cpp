// cooperrisk-agent: one CAV or roadside unit: simulated LiDAR, detection, V2X sharing.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>

#include "cooperrisk/agents/agent_node.hpp"
#include "cooperrisk/bus/bus_factory.hpp"
#include "cooperrisk/core/config.hpp"

int main(int argc, char** argv) {
  using namespace cooperrisk;
  CLI::App app{"cooperrisk-agent: a CAV or roadside unit sharing its detections over V2X"};
  std::string config_file, bus_name = "cyclone";
  std::uint32_t domain = 0;
  bool loopback = false;
  std::uint64_t ticks = 0;
  double timeout_s = 60.0;
  app.add_option("--config", config_file, "agent YAML (agent_id, scenario, detector, lidar, link)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--bus", bus_name, "fastdds or cyclone (inproc has no peers)")
      ->check(CLI::IsMember({"fastdds", "cyclone"}));
  app.add_option("--domain", domain, "DDS domain id");
  app.add_flag("--loopback", loopback, "DDS on 127.0.0.1 only, no multicast");
  app.add_option("--ticks", ticks,
                 "exit after processing this many ground-truth ticks (0 = run until --timeout)");
  app.add_option("--timeout", timeout_s, "exit after this many wall seconds");
  CLI11_PARSE(app, argc, argv);

  agents::AgentNodeConfig config;
  sim::ScenarioConfig scenario;
  try {
    config = config::load_file<agents::AgentNodeConfig>(config_file);
    std::filesystem::path scenario_path(config.scenario);
    if (scenario_path.is_relative())
      scenario_path = std::filesystem::path(config_file).parent_path() / scenario_path;
    scenario = config::load_file<sim::ScenarioConfig>(scenario_path);
  } catch (const config::ConfigError& e) {
    std::cerr << "cooperrisk-agent: " << e.what() << "\n";
    return 2;
  }
  SystemClock clock;
  auto bus = bus::make_bus(*bus::parse_bus_kind(bus_name), bus::dds_config_for(domain, loopback),
                           config.agent_id, clock);
  std::unique_ptr<agents::AgentNode> node;
  try {
    node = std::make_unique<agents::AgentNode>(*bus, config, scenario);
  } catch (const std::invalid_argument& e) {
    std::cerr << "cooperrisk-agent: " << config_file << ": " << e.what() << "\n";
    return 2;
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline &&
         (ticks == 0 || node->counters().ticks < ticks)) {
    // Wall timing: wake up in time for the next held frame (the link's timer).
    std::chrono::nanoseconds wait = std::chrono::milliseconds(10);
    if (const auto next = node->time_to_next_release()) wait = std::min(wait, *next);
    bus->spin_once(wait);
    node->release_due();
  }
  const auto& c = node->counters();
  const auto& l = node->link_counters();
  std::cout << "{\"agent_id\": \"" << config.agent_id << "\", \"ticks\": " << c.ticks
            << ", \"detections\": " << c.detections << ", \"frames_shared\": " << c.frames_shared
            << ", \"link_dropped\": " << l.dropped << ", \"rejected_inputs\": " << c.rejected_inputs
            << "}\n";
  return ticks == 0 || c.ticks >= ticks ? 0 : 1;
}
