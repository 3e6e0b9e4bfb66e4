#pragma once
// Built-in intersection layouts: a four-way crossroad (signalised or all-way stop), a
// T-junction (stop-controlled minor road) and a four-arm roundabout, generated as a
// map::LaneGraph plus what the traffic simulation needs on top of it: which lanes are
// approaches, exits or internal (inside the junction), the movement each internal lane
// belongs to, the conflicts between internal lanes and who yields in each, where lanes
// cross crosswalks, the signal plan, and corner poses for roadside units.
//
// Frame and units: map frame, metres, x east, y north, origin at the junction centre;
// headings in radians CCW from +x. Right-hand traffic (vehicles keep right; roundabouts
// run counter-clockwise). One lane per direction on every arm.
// Errors: build_layout() validates its config and returns a message naming the key.
// Threading: pure functions; a Layout is immutable after build_layout().

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cooperrisk/map/lane_graph.hpp"

namespace cooperrisk::sim {

enum class LayoutKind { kCrossroad, kTJunction, kRoundabout };
constexpr auto enum_names(LayoutKind) {
  return std::array{std::pair{LayoutKind::kCrossroad, std::string_view("crossroad")},
                    std::pair{LayoutKind::kTJunction, std::string_view("t_junction")},
                    std::pair{LayoutKind::kRoundabout, std::string_view("roundabout")}};
}

/// Right-of-way control at a crossroad (T-junctions always have a stop sign on the minor
/// road, roundabouts always yield on entry).
enum class JunctionControl { kSignal, kAllWayStop };
constexpr auto enum_names(JunctionControl) {
  return std::array{std::pair{JunctionControl::kSignal, std::string_view("signal")},
                    std::pair{JunctionControl::kAllWayStop, std::string_view("all_way_stop")}};
}

/// Fixed-time two-phase signal plan (north-south, then east-west). Left turns are
/// permissive: they yield to oncoming traffic during their green.
struct SignalPlan {
  double green_s = 20.0;
  double yellow_s = 3.0;
  double all_red_s = 2.0;
  /// Time into the cycle at t = 0 [s]; scenarios usually draw it from their seed.
  double offset_s = 0.0;

  template <class V>
  void visit_config(V& v) {
    v("green_s", green_s, "green time of each phase [s]");
    v("yellow_s", yellow_s, "yellow time after each green [s]");
    v("all_red_s", all_red_s, "all-red clearance after each yellow [s]");
    v("offset_s", offset_s, "time into the cycle at t = 0 [s]");
  }
  [[nodiscard]] double cycle_s() const { return 2.0 * (green_s + yellow_s + all_red_s); }
};

struct LayoutConfig {
  LayoutKind kind = LayoutKind::kCrossroad;
  JunctionControl control = JunctionControl::kSignal;
  SignalPlan signal;
  /// Length of every approach and exit lane, measured outward from the junction [m].
  double approach_length_m = 120.0;
  double lane_width_m = 3.5;
  /// Crossroad and T-junction: distance from the centre to where the arm lanes end and
  /// the junction's internal lanes begin [m].
  double junction_half_size_m = 10.0;
  /// Roundabout: radius of the circulating lane's centre line [m].
  double roundabout_radius_m = 14.0;
  /// Roundabout: distance from the centre to where the arm lanes end [m].
  double roundabout_arm_start_m = 26.0;
  /// Height of the roundabout's central island (planting, a monument) [m]; 0 = none.
  double island_height_m = 2.0;
  /// Corner buildings: gap between the road edge and the facade [m], side length [m],
  /// height range [m] (each building draws its height from the layout seed).
  double building_setback_m = 4.0;
  double building_size_m = 35.0;
  double building_min_height_m = 8.0;
  double building_max_height_m = 25.0;
  /// Parked cars on the kerb of approach lanes (static occluders 4.6 x 1.9 x 1.5 m).
  int parked_cars = 4;
  /// Crosswalk width along the road [m] (one crosswalk across every arm).
  double crosswalk_width_m = 4.0;

  template <class V>
  void visit_config(V& v) {
    v("kind", kind, "layout: crossroad, t_junction or roundabout");
    v("control", control, "crossroad control: signal or all_way_stop");
    v("signal", signal, "signal plan (crossroad with control: signal)");
    v("approach_length_m", approach_length_m, "length of every approach and exit lane [m]");
    v("lane_width_m", lane_width_m, "lane width [m]");
    v("junction_half_size_m", junction_half_size_m,
      "crossroad/T-junction: centre to the end of the arm lanes [m]");
    v("roundabout_radius_m", roundabout_radius_m, "roundabout: ring centre-line radius [m]");
    v("roundabout_arm_start_m", roundabout_arm_start_m,
      "roundabout: centre to the end of the arm lanes [m]");
    v("island_height_m", island_height_m, "roundabout: central island height [m], 0 = none");
    v("building_setback_m", building_setback_m, "road edge to building facade [m]");
    v("building_size_m", building_size_m, "side length of the corner buildings [m]");
    v("building_min_height_m", building_min_height_m, "lowest building height [m]");
    v("building_max_height_m", building_max_height_m, "highest building height [m]");
    v("parked_cars", parked_cars, "parked cars on approach kerbs (static occluders)");
    v("crosswalk_width_m", crosswalk_width_m, "crosswalk width along the road [m]");
  }
};

/// What a lane is for the traffic model.
enum class LaneRole {
  kApproach,  ///< an arm lane towards the junction; ends at its stop line
  kExit,      ///< an arm lane away from the junction; ends at the edge of the map
  kInternal,  ///< inside the junction: a turn connector, a ring segment, an entry or exit
};

/// One arm of the junction.
struct Arm {
  /// Compass name: "east", "north", "west", "south".
  std::string name;
  /// Direction from the centre out along the arm [rad].
  double direction_rad = 0.0;
  map::LaneId approach_lane = 0;
  map::LaneId exit_lane = 0;
  /// The minor road of a T-junction (stop sign); false everywhere else.
  bool minor = false;
  /// Signal phase of this arm's approach (0 north-south, 1 east-west); crossroad only.
  int phase = 0;
};

/// Where a pair of internal lanes interact.
enum class ConflictKind {
  kCrossing,  ///< the centre lines cross inside both lanes
  kMerge,     ///< both lanes flow into the same successor
  kDiverge,   ///< both lanes leave the same predecessor
};

/// The conflict of internal lane `lane` with internal lane `other`, seen from `lane`.
struct Conflict {
  map::LaneId other = 0;
  ConflictKind kind = ConflictKind::kCrossing;
  /// Arc length of the conflict point along `lane` and along `other` [m]: the crossing
  /// point, the end of both lanes (merge), or 0 (diverge).
  double s_m = 0.0;
  double other_s_m = 0.0;
  /// Half length of the zone around s_m (and other_s_m) a vehicle must not share with a
  /// vehicle of the other lane [m]. Diverge: the length over which the lanes are still
  /// closer than a vehicle width.
  double half_zone_m = 0.0;
  /// True if a vehicle on `lane` must give way to one on `other` (signal phases aside).
  bool yields = false;
};

/// A lane crossing a crosswalk.
struct CrosswalkCrossing {
  map::LaneId lane = 0;
  map::CrosswalkId crosswalk = 0;
  /// Arc length along the lane of the crosswalk's centre line [m].
  double lane_s_m = 0.0;
  /// Arc length along the crosswalk of the lane's centre line [m].
  double crosswalk_s_m = 0.0;
};

/// A sensor mounting point at a corner of the junction.
struct CornerPose {
  /// "ne", "nw", "sw", "se" (T-junction: "sw", "se", "n").
  std::string name;
  double x_m = 0.0;
  double y_m = 0.0;
  /// Facing the junction centre [rad].
  double yaw_rad = 0.0;
};

/// Everything the traffic model knows about one lane beyond the graph.
struct LaneInfo {
  LaneRole role = LaneRole::kInternal;
  /// Arm of an approach or exit lane; for internal lanes the arm the movement comes from.
  int arm = -1;
  /// Smallest radius of curvature along the lane [m]; +infinity when straight.
  double min_radius_m = 0.0;
  /// The roundabout entry lane (yields to the ring).
  bool roundabout_entry = false;
  std::vector<Conflict> conflicts;
};

/// A built junction. Lane ids are dense from 1; `lane_info` is indexed by id.
struct Layout {
  LayoutConfig config;
  map::LaneGraph graph;
  std::vector<Arm> arms;
  /// Index = lane id (entry 0 unused).
  std::vector<LaneInfo> lane_info;
  std::vector<CrosswalkCrossing> crosswalk_crossings;
  std::vector<CornerPose> corners;
  /// Radius of the disc that contains every lane [m] (for plots and sensor ranges).
  double extent_m = 0.0;

  [[nodiscard]] const LaneInfo& info(map::LaneId id) const {
    return lane_info.at(static_cast<std::size_t>(id));
  }
  /// The arm with this compass name, or -1.
  [[nodiscard]] int arm_index(std::string_view name) const;
  /// The internal lanes leading from arm `from` to arm `to` (several on a roundabout),
  /// followed by the exit lane; empty if there is no such movement.
  [[nodiscard]] std::vector<map::LaneId> route(int from, int to) const;
  /// Every arm reachable from arm `from` (never `from` itself: no U-turns).
  [[nodiscard]] std::vector<int> destinations(int from) const;
};

struct LayoutResult {
  std::optional<Layout> layout;
  /// Empty on success, e.g. "layout.lane_width_m: must be in [2.5, 5] (got 9)".
  std::string error;
  [[nodiscard]] bool ok() const { return layout.has_value(); }
};

/// Builds the layout. `seed` only varies the building heights and where the parked cars
/// stand. Deterministic.
[[nodiscard]] LayoutResult build_layout(const LayoutConfig& config, std::uint64_t seed);

/// Signal state of an approach at time t.
enum class SignalState { kGreen, kYellow, kRed };

/// Signal state for `phase` (0 or 1) at time `t_s` under `plan`.
[[nodiscard]] SignalState signal_state(const SignalPlan& plan, int phase, double t_s);

}  // namespace cooperrisk::sim
