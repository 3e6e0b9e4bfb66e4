// LaneGraph: a validated, immutable lane graph with nearest-lane, Frenet and reachability
// queries. Used by the simulator, the map-based predictor and the planner.
//
// Frame and units: map frame (metres, x east, y north); headings in radians, CCW from +x.
// Threading: immutable after create(); all queries are const and safe to call concurrently.
// Errors: create() reports invalid input as a message; queries never throw and return
// std::nullopt / an empty result for unknown ids or non-finite arguments.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "cooperrisk/map/map_elements.hpp"
#include "cooperrisk/map/polyline.hpp"

namespace cooperrisk::map {

struct LaneGraphResult;

/// A lane matched to a point.
struct LaneMatch {
  LaneId lane_id{0};
  /// The point's projection onto the lane's centre line.
  Projection projection;
};

/// Optional heading hint for nearest_lane (e.g. the vehicle's yaw).
struct HeadingHint {
  /// Heading [rad], CCW from +x, any range (wrapped internally).
  double heading_rad{0.0};
  /// Largest |lane heading - heading_rad| [rad] that counts as matching.
  double tolerance_rad{0.7853981633974483};  // 45 degrees
};

/// One path through the graph from a start lane along successors.
struct LanePath {
  /// Start lane first, then each successor taken.
  std::vector<LaneId> lane_ids;
  /// Length covered from the start s [m]: the requested distance, or less if the path
  /// ends at a lane without successors.
  double length_m{0.0};
  /// True if the path stopped at a lane with no successors before covering the distance.
  bool dead_end{false};
};

class LaneGraph {
 public:
  /// Upper bound on the number of paths reachable_paths returns (protects against the
  /// exponential growth of dense graphs with short lanes).
  static constexpr std::size_t kMaxPaths = 4096;

  /// Validates and builds a graph. Errors (the first one found is reported): duplicate
  /// id (per element kind), a centre line with < 2 distinct points or non-finite
  /// coordinates, non-positive or non-finite width, a successor that does not exist,
  /// a stop line outside [0, length], an occluder polygon with < 3 points or a
  /// non-positive height.
  [[nodiscard]] static LaneGraphResult create(std::vector<LaneSpec> lanes,
                                              std::vector<CrosswalkSpec> crosswalks = {},
                                              std::vector<Occluder> occluders = {});

  /// All lanes, in ascending id order.
  [[nodiscard]] const std::vector<Lane>& lanes() const { return lanes_; }
  [[nodiscard]] const std::vector<Crosswalk>& crosswalks() const { return crosswalks_; }
  [[nodiscard]] const std::vector<Occluder>& occluders() const { return occluders_; }

  /// The lane with `id`, or nullptr if there is none. The pointer lives as long as the graph.
  [[nodiscard]] const Lane* lane(LaneId id) const;

  /// The lane whose centre line is closest to `p` [m], if that distance is at most
  /// `max_distance_m` [m]. With a hint, lanes whose heading at the foot point is within
  /// the hint's tolerance are preferred: the closest matching lane is returned even if a
  /// non-matching lane is closer; only if no lane matches does the closest lane win.
  /// Exact ties go to the lower lane id. Linear in the number of segments of the map.
  [[nodiscard]] std::optional<LaneMatch> nearest_lane(
      const Point2& p, double max_distance_m,
      std::optional<HeadingHint> hint = std::nullopt) const;

  /// (s, l) of `p` [m] relative to lane `id`'s centre line, or nullopt for an unknown id.
  [[nodiscard]] std::optional<Projection> frenet(LaneId id, const Point2& p) const;

  /// Every path that starts on lane `id` at arc length `start_s_m` [m] (clamped to the
  /// lane) and follows successors until `distance_m` [m] is covered; all branches, in
  /// depth-first order with successors in their listed order. A path ends early at a lane
  /// without successors; a successor is entered only if budget is left past the end of
  /// the current lane. Loops (roundabouts) terminate because every lane has positive
  /// length and consumes budget; a lane may appear more than once on a looping path.
  /// Empty for an unknown id, a negative or non-finite distance. At most kMaxPaths paths.
  [[nodiscard]] std::vector<LanePath> reachable_paths(LaneId id, double start_s_m,
                                                      double distance_m) const;

 private:
  LaneGraph() = default;

  // Enters lane `lane_index` with `available_m` of it ahead and `remaining_m` budget.
  void collect_paths(std::size_t lane_index, double available_m, double remaining_m,
                     double covered_m, std::vector<LaneId>& prefix,
                     std::vector<LanePath>& out) const;

  std::vector<Lane> lanes_;
  std::unordered_map<LaneId, std::size_t> lane_index_;
  std::vector<Crosswalk> crosswalks_;
  std::vector<Occluder> occluders_;
};

/// Outcome of LaneGraph::create: a graph, or a message naming the offending element.
struct LaneGraphResult {
  std::optional<LaneGraph> graph;
  /// Empty on success, e.g. "lane 7: successor 99 does not exist".
  std::string error;

  [[nodiscard]] bool ok() const { return graph.has_value(); }
};

}  // namespace cooperrisk::map
