#pragma once
// A top-view SVG picture of a world: lanes, crosswalks, buildings, participants, agents.
#include <string>
#include <vector>

#include "cooperrisk/map/lane_graph.hpp"
#include "cooperrisk/msg/simulation.hpp"
#include "cooperrisk/sim/world_source.hpp"

namespace cooperrisk::tools {

/// The SVG document (metres scaled to `pixels_per_m`, north up) of the area within
/// `half_extent_m` of the origin. `outlines` (world frame) are drawn over the scene as
/// unfilled boxes, e.g. one ego's fused tracks.
[[nodiscard]] std::string scene_svg(const map::LaneGraph& graph,
                                    const std::vector<msg::GroundTruthObject>& objects,
                                    const std::vector<sim::AgentState>& agents,
                                    double half_extent_m, double pixels_per_m,
                                    const std::string& title,
                                    const std::vector<msg::Box3>& outlines = {});

}  // namespace cooperrisk::tools
