#pragma once
// Route candidates of an ego on a lane graph (paper Figure 3: turn left or go straight):
// every path along successors from the lane the ego is on, each as a ReferencePath.
// Where lanes split (at a junction's entry every connector starts at the same point) the
// ego is on all of them: the paths from every lane as near as the nearest one (within
// 25 cm; parallel lanes are a lane width apart) and heading its way (within 45 degrees)
// are candidates, each path once.
//
// A candidate is named by its first turning lane ("left", "right"), else "straight";
// repeated names get "#2", "#3" in path order. Paths shorter than requested end where
// the map ends (ReferencePath continues straight beyond).
// Threading: pure functions.

#include <optional>
#include <set>
#include <string>
#include <vector>

#include "cooperrisk/map/lane_graph.hpp"
#include "cooperrisk/planner/reference_path.hpp"
#include "cooperrisk/planner/risk_source.hpp"

namespace cooperrisk::planner {

struct RouteCandidate {
  std::string name;
  std::vector<map::LaneId> lane_ids;
  ReferencePath path;  ///< starts at the start of the ego's lane
};

struct RouteSearch {
  /// Path length to cover ahead of the ego [m].
  double distance_m = 120.0;
  /// Largest distance of the ego from its lane's centre line [m].
  double max_lane_distance_m = 4.0;
};

/// The candidates of an ego at `ego` (heading used as a hint for the lane). Empty (and
/// `error` set) when no lane is near enough.
[[nodiscard]] std::vector<RouteCandidate> route_candidates(const map::LaneGraph& lanes,
                                                           const EgoPose& ego,
                                                           const RouteSearch& search,
                                                           std::string* error);

/// The candidate to drive: the one named `name` if given and present; else the one with
/// the most lanes of `preferred_lanes` (the scenario's route; first on ties); else the
/// first.
/// Nullopt only for an empty list.
[[nodiscard]] std::optional<std::size_t> choose_route(const std::vector<RouteCandidate>& routes,
                                                      const std::string& name,
                                                      const std::set<map::LaneId>& preferred_lanes);

}  // namespace cooperrisk::planner
