#include "cooperrisk/planner/routes.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>

#include "angle.hpp"

namespace cooperrisk::planner {
namespace {

/// A lane counts as heading the ego's way within 45 degrees (the nearest-lane hint).
constexpr double kHeadingToleranceRad = std::numbers::pi / 4.0;
/// Lanes within this much of the nearest one's distance are as near [m].
constexpr double kSplitToleranceM = 0.25;

}  // namespace

std::vector<RouteCandidate> route_candidates(const map::LaneGraph& lanes, const EgoPose& ego,
                                             const RouteSearch& search, std::string* error) {
  const auto match = lanes.nearest_lane({ego.x_m, ego.y_m}, search.max_lane_distance_m,
                                        map::HeadingHint{ego.yaw_rad, kHeadingToleranceRad});
  if (!match) {
    if (error != nullptr)
      *error = "no lane within " + std::to_string(search.max_lane_distance_m) + " m of the ego";
    return {};
  }
  // Where lanes split (a junction's entry: every connector starts at the same point) the
  // nearest lane is ambiguous; search from every lane as near as the match (within
  // kSplitToleranceM) and heading the same way, so every branch is a candidate.
  std::vector<std::pair<map::LaneId, double>> starts;  // lane, s on it
  for (const map::Lane& lane : lanes.lanes()) {
    const map::Projection p = lane.centre.project({ego.x_m, ego.y_m});
    if (p.distance_m > match->projection.distance_m + kSplitToleranceM) continue;
    const double heading = lane.centre.heading_at(std::clamp(p.s_m, 0.0, lane.centre.length_m()));
    if (std::abs(detail::wrap_angle(heading - ego.yaw_rad)) > kHeadingToleranceRad &&
        lane.id != match->lane_id)
      continue;
    starts.emplace_back(lane.id, std::max(0.0, p.s_m));
  }
  std::vector<RouteCandidate> out;
  std::map<std::string, int> seen;
  std::set<std::vector<map::LaneId>> paths_seen;
  for (const auto& [start_lane, s] : starts) {
    for (const map::LanePath& lane_path : lanes.reachable_paths(start_lane, s, search.distance_m)) {
      if (!paths_seen.insert(lane_path.lane_ids).second) continue;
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
