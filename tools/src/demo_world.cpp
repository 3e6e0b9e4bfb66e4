#include "demo_world.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "cooperrisk/bus/inproc_bus.hpp"
#include "cooperrisk/core/config.hpp"
#include "cooperrisk/sim/scenario.hpp"
#include "cooperrisk/sim/world_node.hpp"
#include "default_scenario.hpp"
#include "scene_svg.hpp"

namespace cooperrisk::tools {

const char* default_scenario_yaml() { return kDefaultScenarioYaml; }

nlohmann::json run_demo_world(const std::string& output_dir, double sim_seconds) {
  const auto scenario = config::load_string<sim::ScenarioConfig>(kDefaultScenarioYaml,
                                                                 "embedded crossroad_signal.yaml");
  std::string error;
  auto world = sim::make_generated_world(scenario, &error);
  if (!world) throw std::runtime_error("default scenario: " + error);
  SystemClock clock;
  bus::InProcessBus bus(clock);
  std::uint64_t truths = 0;
  std::size_t most = 0;
  auto sub =
      bus.subscribe<msg::GroundTruth>("v2x/ground_truth", bus::QoS::reliable(),
                                      [&](const msg::GroundTruth& g, const bus::SampleInfo&) {
                                        ++truths;
                                        most = std::max(most, g.objects.size());
                                      });
  sim::WorldNode node(bus, *world, {});
  const sim::RunResult run = sim::run_world(bus, node, *world, sim_seconds, {});
  while (bus.spin_once(std::chrono::milliseconds(1)) > 0) {
  }
  std::filesystem::create_directories(output_dir);
  const auto svg_path = std::filesystem::path(output_dir) / "world.svg";
  const auto objects = world->objects();
  std::ofstream(svg_path) << scene_svg(
      *world->lane_graph(), objects, world->agents(), 75.0, 5.0,
      scenario.name + " at t = " + std::to_string(world->time_s()).substr(0, 4) + " s");
  return {{"scenario", scenario.name},       {"ticks", node.counters().ticks},
          {"ground_truth_received", truths}, {"sim_seconds", sim_seconds},
          {"wall_seconds", run.wall_time_s}, {"participants_now", objects.size()},
          {"most_participants", most},       {"agents", scenario.agents.size()},
          {"picture", svg_path.string()},    {"ok", run.ok && truths == node.counters().ticks}};
}

}  // namespace cooperrisk::tools
