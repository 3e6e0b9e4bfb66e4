#include "cooperrisk/planner/routes.hpp"

#include <algorithm>
#include <map>

namespace cooperrisk::planner {

std::vector<RouteCandidate> route_candidates(const map::LaneGraph& lanes, const EgoPose& ego,
                                             const RouteSearch& search, std::string* error) {
  const auto match = lanes.nearest_lane({ego.x_m, ego.y_m}, search.max_lane_distance_m,
                                        map::HeadingHint{ego.yaw_rad, 0.7853981633974483});
  if (!match) {
    if (error != nullptr)
      *error = "no lane within " + std::to_string(search.max_lane_distance_m) + " m of the ego";
    return {};
  }
  const double s = std::max(0.0, match->projection.s_m);
  std::vector<RouteCandidate> out;
  std::map<std::string, int> seen;
  for (const map::LanePath& lane_path :
       lanes.reachable_paths(match->lane_id, s, search.distance_m)) {
    std::vector<map::Point2> points;
    std::string name = "straight";
    for (const map::LaneId id : lane_path.lane_ids) {
      const map::Lane* lane = lanes.lane(id);
      if (lane == nullptr) continue;
      if (name == "straight" && lane->turn != map::TurnType::kStraight)
        name = lane->turn == map::TurnType::kLeft ? "left" : "right";
      const auto& p = lane->centre.points();
      points.insert(points.end(), p.begin(), p.end());
    }
    if (const int n = ++seen[name]; n > 1) name += "#" + std::to_string(n);
    std::string why;
    auto path = ReferencePath::create(points, &why);
    if (!path) continue;  // a lane graph's centre lines are valid; nothing to drive here
    out.push_back({std::move(name), lane_path.lane_ids, std::move(*path)});
  }
  if (out.empty() && error != nullptr) *error = "no path along the ego's lane";
  return out;
}

std::optional<std::size_t> choose_route(const std::vector<RouteCandidate>& routes,
                                        const std::string& name,
                                        const std::set<map::LaneId>& preferred_lanes) {
  if (routes.empty()) return std::nullopt;
  for (std::size_t i = 0; i < routes.size() && !name.empty(); ++i)
    if (routes[i].name == name) return i;
  std::size_t best = 0, best_count = 0;
  for (std::size_t i = 0; i < routes.size(); ++i) {
    const auto count = static_cast<std::size_t>(
        std::count_if(routes[i].lane_ids.begin(), routes[i].lane_ids.end(),
                      [&](map::LaneId id) { return preferred_lanes.contains(id); }));
    if (count > best_count) best = i, best_count = count;
  }
  return best;
}

}  // namespace cooperrisk::planner
