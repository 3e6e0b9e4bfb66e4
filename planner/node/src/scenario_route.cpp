#include "cooperrisk/planner/scenario_route.hpp"

#include <stdexcept>

#include "cooperrisk/core/config.hpp"
#include "cooperrisk/sim/layout.hpp"
#include "cooperrisk/sim/scenario.hpp"

namespace cooperrisk::planner {

const map::LaneGraph* ScenarioRoute::lanes() const { return world ? world->lane_graph() : nullptr; }

std::set<map::LaneId> scenario_route_lanes(const sim::ScenarioConfig& scenario,
                                           const std::string& ego_id) {
  std::set<map::LaneId> out;
  if (scenario.world != sim::WorldKind::kGenerated) return out;
  for (const sim::GeneratedAgentConfig& a : scenario.agents) {
    if (a.id != ego_id || a.kind != sim::AgentKind::kCav) continue;
    const sim::LayoutResult layout = sim::build_layout(scenario.layout, sim::layout_seed(scenario));
    if (!layout.ok()) throw std::invalid_argument(scenario.name + ": " + layout.error);
    const auto lanes = layout.layout->route(layout.layout->arm_index(a.from_arm),
                                            layout.layout->arm_index(a.to_arm));
    out.insert(lanes.begin(), lanes.end());
  }
  return out;
}

ScenarioRoute load_scenario_route(const std::string& scenario_file, const std::string& ego_id) {
  const auto scenario = config::load_file<sim::ScenarioConfig>(scenario_file);
  std::string error;
  ScenarioRoute out;
  out.world = sim::make_world(scenario, scenario_file, &error);
  if (!out.world) throw std::invalid_argument(scenario_file + ": " + error);
  out.preferred_lanes = scenario_route_lanes(scenario, ego_id);
  return out;
}

}  // namespace cooperrisk::planner
