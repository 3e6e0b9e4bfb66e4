#include "cooperrisk/planner/scenario_route.hpp"

#include <stdexcept>

#include "cooperrisk/core/config.hpp"
#include "cooperrisk/sim/layout.hpp"
#include "cooperrisk/sim/scenario.hpp"

namespace cooperrisk::planner {

const map::LaneGraph* ScenarioRoute::lanes() const { return world ? world->lane_graph() : nullptr; }

ScenarioRoute load_scenario_route(const std::string& scenario_file, const std::string& ego_id) {
  const auto scenario = config::load_file<sim::ScenarioConfig>(scenario_file);
  std::string error;
  ScenarioRoute out;
  out.world = sim::make_world(scenario, scenario_file, &error);
  if (!out.world) throw std::invalid_argument(scenario_file + ": " + error);
  if (scenario.world != sim::WorldKind::kGenerated) return out;
  for (const sim::GeneratedAgentConfig& a : scenario.agents) {
    if (a.id != ego_id || a.kind != sim::AgentKind::kCav) continue;
    const sim::LayoutResult layout = sim::build_layout(scenario.layout, sim::layout_seed(scenario));
    if (!layout.ok()) throw std::invalid_argument(scenario_file + ": " + layout.error);
    const auto lanes = layout.layout->route(layout.layout->arm_index(a.from_arm),
                                            layout.layout->arm_index(a.to_arm));
    out.preferred_lanes.insert(lanes.begin(), lanes.end());
  }
  return out;
}

}  // namespace cooperrisk::planner
