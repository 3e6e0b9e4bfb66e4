#pragma once
// The planner's view of a scenario file: its lane graph and the ego's configured route
// (a generated world's CAV entry: from_arm -> to_arm, as lanes). Kept out of the node so
// the node needs no simulator types.

#include <memory>
#include <set>
#include <string>

#include "cooperrisk/map/lane_graph.hpp"

namespace cooperrisk::sim {
class WorldSource;
struct ScenarioConfig;
}  // namespace cooperrisk::sim

namespace cooperrisk::planner {

struct ScenarioRoute {
  std::shared_ptr<sim::WorldSource> world;  // owns the lane graph
  /// The ego's route lanes (after its approach lane); empty if the scenario has none.
  std::set<map::LaneId> preferred_lanes;
  [[nodiscard]] const map::LaneGraph* lanes() const;
};

/// The route lanes of CAV `ego_id` in a generated world (its from_arm -> to_arm after
/// the approach lane); empty for other worlds or agents. Throws std::invalid_argument if
/// the layout cannot be built.
[[nodiscard]] std::set<map::LaneId> scenario_route_lanes(const sim::ScenarioConfig& scenario,
                                                         const std::string& ego_id);

/// Loads the scenario's world and the route of `ego_id`. Throws std::invalid_argument
/// (or config::ConfigError) naming the file and what is wrong.
[[nodiscard]] ScenarioRoute load_scenario_route(const std::string& scenario_file,
                                                const std::string& ego_id);

}  // namespace cooperrisk::planner
