#include "cooperrisk/map/lane_graph.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <unordered_set>
#include <utility>

namespace cooperrisk::map {
namespace {

template <typename... Parts>
std::string concat(const Parts&... parts) {
  std::ostringstream os;
  (os << ... << parts);
  return os.str();
}

bool positive_finite(double v) { return std::isfinite(v) && v > 0.0; }

double angle_difference(double a_rad, double b_rad) {
  return std::abs(std::remainder(a_rad - b_rad, 2.0 * std::numbers::pi));
}

LaneGraphResult failure(std::string message) { return {std::nullopt, std::move(message)}; }

}  // namespace

LaneGraphResult LaneGraph::create(std::vector<LaneSpec> lanes,
                                  std::vector<CrosswalkSpec> crosswalks,
                                  std::vector<Occluder> occluders) {
  LaneGraph graph;

  // Lanes: per-lane checks in input order, so the reported error is the first one given.
  std::unordered_set<LaneId> lane_ids;
  for (const LaneSpec& spec : lanes) {
    if (!lane_ids.insert(spec.id).second) return failure(concat("lane ", spec.id, ": duplicate id"));
  }
  graph.lanes_.reserve(lanes.size());
  for (LaneSpec& spec : lanes) {
    auto centre = Polyline::create(std::move(spec.centre));
    if (!centre) {
      return failure(concat("lane ", spec.id,
                            ": centre line needs at least 2 distinct points with finite "
                            "coordinates (zero length)"));
    }
    if (!positive_finite(spec.width_m)) {
      return failure(concat("lane ", spec.id, ": width_m must be positive and finite (got ",
                            spec.width_m, ")"));
    }
    if (spec.stop_line_s_m &&
        !(*spec.stop_line_s_m >= 0.0 && *spec.stop_line_s_m <= centre->length_m())) {
      return failure(concat("lane ", spec.id, ": stop_line_s_m ", *spec.stop_line_s_m,
                            " is outside [0, ", centre->length_m(), "]"));
    }
    std::unordered_set<LaneId> seen;
    for (LaneId succ : spec.successors) {
      if (lane_ids.count(succ) == 0) {
        return failure(concat("lane ", spec.id, ": successor ", succ, " does not exist"));
      }
      if (!seen.insert(succ).second) {
        return failure(concat("lane ", spec.id, ": successor ", succ, " is listed twice"));
      }
    }
    graph.lanes_.push_back(Lane{spec.id, std::move(*centre), spec.width_m, spec.turn,
                                std::move(spec.successors), {}, spec.stop_line_s_m});
  }
  std::sort(graph.lanes_.begin(), graph.lanes_.end(),
            [](const Lane& a, const Lane& b) { return a.id < b.id; });
  for (std::size_t i = 0; i < graph.lanes_.size(); ++i) graph.lane_index_[graph.lanes_[i].id] = i;
  // Predecessors come only from successors (one source of truth); iterating in id order
  // keeps each predecessor list sorted.
  for (const Lane& lane : graph.lanes_) {
    for (LaneId succ : lane.successors) {
      graph.lanes_[graph.lane_index_.at(succ)].predecessors.push_back(lane.id);
    }
  }

  std::unordered_set<CrosswalkId> crosswalk_ids;
  for (CrosswalkSpec& spec : crosswalks) {
    if (!crosswalk_ids.insert(spec.id).second) {
      return failure(concat("crosswalk ", spec.id, ": duplicate id"));
    }
    auto centre = Polyline::create(std::move(spec.centre));
    if (!centre) {
      return failure(concat("crosswalk ", spec.id,
                            ": centre line needs at least 2 distinct points with finite "
                            "coordinates (zero length)"));
    }
    if (!positive_finite(spec.width_m)) {
      return failure(concat("crosswalk ", spec.id,
                            ": width_m must be positive and finite (got ", spec.width_m, ")"));
    }
    graph.crosswalks_.push_back(Crosswalk{spec.id, std::move(*centre), spec.width_m});
  }

  std::unordered_set<OccluderId> occluder_ids;
  for (const Occluder& occ : occluders) {
    if (!occluder_ids.insert(occ.id).second) {
      return failure(concat("occluder ", occ.id, ": duplicate id"));
    }
    const bool finite = std::all_of(occ.polygon.begin(), occ.polygon.end(), [](const Point2& p) {
      return std::isfinite(p.x_m) && std::isfinite(p.y_m);
    });
    if (occ.polygon.size() < 3 || !finite) {
      return failure(concat("occluder ", occ.id,
                            ": polygon needs at least 3 points with finite coordinates"));
    }
    if (!positive_finite(occ.height_m)) {
      return failure(concat("occluder ", occ.id,
                            ": height_m must be positive and finite (got ", occ.height_m, ")"));
    }
  }
  graph.occluders_ = std::move(occluders);
  return {std::move(graph), {}};
}

const Lane* LaneGraph::lane(LaneId id) const {
  const auto it = lane_index_.find(id);
  return it == lane_index_.end() ? nullptr : &lanes_[it->second];
}

std::optional<LaneMatch> LaneGraph::nearest_lane(const Point2& p, double max_distance_m,
                                                 std::optional<HeadingHint> hint) const {
  if (!std::isfinite(p.x_m) || !std::isfinite(p.y_m) || !(max_distance_m >= 0.0)) {
    return std::nullopt;
  }
  if (hint && !(std::isfinite(hint->heading_rad) && hint->tolerance_rad >= 0.0)) hint.reset();
  std::optional<LaneMatch> best;
  bool best_matches_hint = false;
  for (const Lane& lane : lanes_) {  // id order: strict comparisons keep the lower id on ties
    const Projection proj = lane.centre.project(p);
    if (proj.distance_m > max_distance_m) continue;
    const bool matches =
        hint && angle_difference(lane.centre.heading_at(proj.s_m), hint->heading_rad) <=
                    hint->tolerance_rad;
    const bool better = !best || (matches && !best_matches_hint) ||
                        (matches == best_matches_hint &&
                         proj.distance_m < best->projection.distance_m);
    if (better) {
      best = LaneMatch{lane.id, proj};
      best_matches_hint = matches;
    }
  }
  return best;
}

std::optional<Projection> LaneGraph::frenet(LaneId id, const Point2& p) const {
  const Lane* l = lane(id);
  if (l == nullptr || !std::isfinite(p.x_m) || !std::isfinite(p.y_m)) return std::nullopt;
  return l->centre.project(p);
}

std::vector<LanePath> LaneGraph::reachable_paths(LaneId id, double start_s_m,
                                                 double distance_m) const {
  std::vector<LanePath> out;
  const auto it = lane_index_.find(id);
  if (it == lane_index_.end() || !std::isfinite(distance_m) || distance_m < 0.0) return out;
  const Lane& start = lanes_[it->second];
  const double length = start.centre.length_m();
  const double s = std::isfinite(start_s_m) ? std::clamp(start_s_m, 0.0, length) : 0.0;
  std::vector<LaneId> prefix;
  collect_paths(it->second, length - s, distance_m, 0.0, prefix, out);
  return out;
}

void LaneGraph::collect_paths(std::size_t lane_index, double available_m, double remaining_m,
                              double covered_m, std::vector<LaneId>& prefix,
                              std::vector<LanePath>& out) const {
  if (out.size() >= kMaxPaths) return;
  const Lane& lane = lanes_[lane_index];
  prefix.push_back(lane.id);
  if (remaining_m <= available_m) {
    out.push_back(LanePath{prefix, covered_m + remaining_m, false});
  } else if (lane.successors.empty()) {
    out.push_back(LanePath{prefix, covered_m + available_m, true});
  } else {
    // Recursion depth is bounded by distance / shortest lane length, which also bounds
    // loops: each lap consumes the ring's length from the budget.
    for (LaneId succ : lane.successors) {
      const std::size_t next = lane_index_.at(succ);
      collect_paths(next, lanes_[next].centre.length_m(), remaining_m - available_m,
                    covered_m + available_m, prefix, out);
    }
  }
  prefix.pop_back();
}

}  // namespace cooperrisk::map
