// Map elements of the lane graph: ids, turn types, lanes, crosswalks and static
// occluders, as given to LaneGraph::create (the *Spec types) and as stored by it.
//
// Frame and units: map frame (metres, x east, y north); heights in metres above ground.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "cooperrisk/map/polyline.hpp"

namespace cooperrisk::map {

using LaneId = std::int64_t;
using CrosswalkId = std::int64_t;
using OccluderId = std::int64_t;

/// Manoeuvre a lane represents (lanes inside an intersection carry left/right).
enum class TurnType { kStraight, kLeft, kRight };

/// Input description of a lane. Predecessors are not part of the input: LaneGraph
/// derives them from the successors, so the two directions cannot disagree.
struct LaneSpec {
  LaneId id{0};
  /// Centre line in the direction of travel [m]; >= 2 distinct vertices.
  std::vector<Point2> centre;
  /// Full lane width [m], > 0.
  double width_m{0.0};
  TurnType turn{TurnType::kStraight};
  /// Lanes a vehicle can continue into at the end of this one; must exist in the graph.
  std::vector<LaneId> successors;
  /// Arc length of the stop line along the centre [m], in [0, length], if any.
  std::optional<double> stop_line_s_m;
};

/// A lane as stored in a LaneGraph.
struct Lane {
  LaneId id{0};
  Polyline centre;
  double width_m{0.0};
  TurnType turn{TurnType::kStraight};
  std::vector<LaneId> successors;
  /// Derived: every lane that lists this one as successor, in ascending id order.
  std::vector<LaneId> predecessors;
  std::optional<double> stop_line_s_m;
};

/// Input description of a crosswalk: a centre line across the road and a width.
struct CrosswalkSpec {
  CrosswalkId id{0};
  /// Centre line [m]; >= 2 distinct vertices.
  std::vector<Point2> centre;
  /// Full width along the road [m], > 0.
  double width_m{0.0};
};

/// A crosswalk as stored in a LaneGraph.
struct Crosswalk {
  CrosswalkId id{0};
  Polyline centre;
  double width_m{0.0};
};

/// A static occluder (building, parked vehicle): a simple polygon extruded to a height.
struct Occluder {
  OccluderId id{0};
  /// Vertices [m] in order (either orientation), implicitly closed; >= 3, finite.
  std::vector<Point2> polygon;
  /// Height above ground [m], > 0.
  double height_m{0.0};
};

}  // namespace cooperrisk::map
