// Reader for CommonRoad 2020a XML scenarios (lanelets and dynamic obstacles) and the
// conversion of its lanelet network into a map::LaneGraph.
//
// Frame and units: CommonRoad's Cartesian frame, used unchanged as the map frame
// (metres, x east, y north); orientations in radians, CCW from +x; velocities in m/s;
// time as integer time steps of CommonRoadScenario::time_step_s seconds.
// Errors: no function throws; failures come back as a message naming the source, the
// element (and its id) and what was expected. The XML library stays in the .cpp.
// Threading: free functions without shared state; safe to call concurrently.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cooperrisk/map/lane_graph.hpp"
#include "cooperrisk/map/polyline.hpp"

namespace cooperrisk::io {

/// Id of a CommonRoad element (lanelet or obstacle).
using CommonRoadId = std::int64_t;

/// A lateral neighbour of a lanelet (<adjacentLeft>/<adjacentRight>).
struct AdjacentLanelet {
  CommonRoadId id{0};
  /// True for drivingDir="same", false for "opposite".
  bool same_direction{true};
};

/// One <lanelet> as written in the file (references are not resolved or checked).
struct CommonRoadLanelet {
  CommonRoadId id{0};
  /// Left and right bound polylines [m], in the direction of travel.
  std::vector<map::Point2> left_bound;
  std::vector<map::Point2> right_bound;
  std::vector<CommonRoadId> successors;
  std::vector<CommonRoadId> predecessors;
  std::optional<AdjacentLanelet> adjacent_left;
  std::optional<AdjacentLanelet> adjacent_right;
  /// The first <laneletType> (e.g. "urban", "intersection"), if any.
  std::optional<std::string> lanelet_type;
};

/// A state of a dynamic obstacle. Values given as an interval are read as its midpoint.
struct TrajectoryState {
  /// Time step index (time = time_step * time_step_s).
  int time_step{0};
  /// Position of the shape's centre [m].
  double x_m{0.0};
  double y_m{0.0};
  /// Heading [rad], CCW from +x, as in the file (not wrapped).
  double orientation_rad{0.0};
  /// Speed along the heading [m/s].
  double velocity_mps{0.0};
};

/// One <dynamicObstacle> with a rectangular shape.
struct CommonRoadObstacle {
  CommonRoadId id{0};
  /// The obstacle type exactly as in the file: "car", "truck", "bus", "pedestrian",
  /// "bicycle", "motorcycle", ...; unknown types are kept as they are.
  std::string type;
  /// Rectangle length (along the heading) and width [m], > 0.
  double length_m{0.0};
  double width_m{0.0};
  /// The initial state, then the trajectory states, sorted by time step (stable).
  std::vector<TrajectoryState> states;
};

/// What the reader keeps from a scenario file.
struct CommonRoadScenario {
  /// The root's benchmarkID attribute, e.g. "USA_Peach-4_8_T-1".
  std::string benchmark_id;
  /// The root's timeStepSize attribute [s], > 0.
  double time_step_s{0.0};
  /// Top-level <lanelet> elements, in file order.
  std::vector<CommonRoadLanelet> lanelets;
  /// Top-level <dynamicObstacle> elements, in file order.
  std::vector<CommonRoadObstacle> obstacles;
};

/// A value or an error message (empty on success).
template <typename T>
struct ReadResult {
  std::optional<T> value;
  std::string error;
  [[nodiscard]] bool ok() const { return value.has_value(); }
};

/// Reads the scenario in file `path`. Errors are prefixed with the file name (without
/// directories); a missing or unreadable file is an error.
[[nodiscard]] ReadResult<CommonRoadScenario> read_commonroad_file(const std::string& path);

/// Parses `xml`; `source_name` prefixes every error message (e.g. a file name).
[[nodiscard]] ReadResult<CommonRoadScenario> read_commonroad_string(std::string_view xml,
                                                                    std::string_view source_name);

/// Largest |heading change| [rad] between the start and end of a lane's centre line
/// that still counts as straight (30 degrees); beyond it the lane turns left (> 0) or
/// right (< 0).
inline constexpr double kStraightHeadingChangeRad = 0.5235987755982988;

/// Smallest lane width [m] to_lane_graph produces (narrower or crossing bounds are
/// clamped to it, so LaneGraph's width > 0 check never fails on real data).
inline constexpr double kMinLaneWidthM = 0.1;

/// Converts the lanelets into lanes (one lane per lanelet, same id):
/// * centre = pointwise mean of left and right bound; if the bounds have different
///   point counts, both are first resampled at equal arc-length fractions to the larger
///   count;
/// * width = mean distance between the paired bound points, at least kMinLaneWidthM;
/// * turn from the heading change between the first and last centre segment (see
///   kStraightHeadingChangeRad);
/// * successors as in the file. Unknown successor ids, duplicate ids and degenerate
///   centres are reported by LaneGraph::create's own validation.
/// Obstacles, predecessors (LaneGraph derives them) and adjacency are not used.
[[nodiscard]] map::LaneGraphResult to_lane_graph(const CommonRoadScenario& scenario);

}  // namespace cooperrisk::io
