// scenario_site: occluders and agent mounts of a scenario, without its traffic.
#include <string>

#include "cooperrisk/sim/scenario.hpp"

namespace cooperrisk::sim {

std::optional<ScenarioSite> scenario_site(const ScenarioConfig& config, std::string* error) {
  auto fail = [&](std::string m) -> std::optional<ScenarioSite> {
    if (error != nullptr) *error = std::move(m);
    return std::nullopt;
  };
  ScenarioSite site;
  if (config.world == WorldKind::kGenerated) {
    LayoutResult layout = build_layout(config.layout, layout_seed(config));
    if (!layout.ok()) return fail(layout.error);
    site.occluders = layout.layout->graph.occluders();
    for (std::size_t i = 0; i < config.agents.size(); ++i) {
      const GeneratedAgentConfig& a = config.agents[i];
      AgentState s;
      s.agent_id = a.id;
      s.kind = a.kind;
      if (a.kind == AgentKind::kRsu) {
        std::string why;
        const auto pose = rsu_pose(*layout.layout, a, &why);
        if (!pose) return fail("agents[" + std::to_string(i) + "]." + why);
        s.pose = *pose;
      }
      site.agents.push_back(std::move(s));
    }
    return site;
  }
  if (config.world == WorldKind::kDataset) {
    return fail(
        "world: dataset: agents of a dataset replay its recorded point clouds (not simulated)");
  }
  // CommonRoad and tracks CSV: the recording has no static occluders we read.
  for (const ReplayAgentConfig& a : config.replay.agents) {
    AgentState s;
    s.agent_id = a.id;
    s.kind = a.kind;
    if (a.kind == AgentKind::kRsu) s.pose = {a.x_m, a.y_m, a.mast_height_m, 0.0, 0.0, a.yaw_rad};
    site.agents.push_back(std::move(s));
  }
  return site;
}

}  // namespace cooperrisk::sim
