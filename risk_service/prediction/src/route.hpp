#pragma once
// Internal: a path through the lane graph (or along a crosswalk) as one centre line that
// starts at the object's foot point (s = 0), with what the speed profiles need: the next
// stop line and the curve speed ahead. Beyond its end the route continues straight.

#include <optional>
#include <vector>

#include "cooperrisk/map/lane_graph.hpp"
#include "forecast.hpp"

namespace cooperrisk::prediction::detail {

class Route {
 public:
  /// The path's lanes joined, starting at arc length `start_s_m` of its first lane.
  /// nullopt when the geometry degenerates (less than 0.1 m left).
  [[nodiscard]] static std::optional<Route> from_lanes(const map::LaneGraph& graph,
                                                       const map::LanePath& path, double start_s_m);
  /// A polyline walked from arc length `start_s_m`, forwards or (reverse) backwards.
  [[nodiscard]] static std::optional<Route> from_polyline(const map::Polyline& line,
                                                          double start_s_m, bool reverse);

  [[nodiscard]] Vec2 point_at(double s_m) const;
  [[nodiscard]] double heading_at(double s_m) const;
  /// Position `s_m` along the route, `lateral_m` to its left.
  [[nodiscard]] Vec2 offset_point(double s_m, double lateral_m) const;
  /// Arc length of the first stop line ahead of s = 0, if the route has one.
  [[nodiscard]] std::optional<double> stop_line_s_m() const { return stop_line_s_m_; }
  /// The first turn on the route (kStraight when it has none).
  [[nodiscard]] map::TurnType turn() const { return turn_; }
  /// Highest speed at `s_m` that still allows braking at `decel_mps2` to the curve speed
  /// sqrt(lateral_accel * R) of every point ahead [m/s] (+inf on straight routes).
  [[nodiscard]] double curve_speed_envelope(double s_m, double lateral_accel_mps2,
                                            double decel_mps2) const;

 private:
  Route(map::Polyline line, std::optional<double> stop_s, map::TurnType turn);

  map::Polyline line_;
  std::optional<double> stop_line_s_m_;
  map::TurnType turn_;
  /// Curvature samples (s, kappa) every kCurvatureStepM along the route [m, 1/m].
  std::vector<std::pair<double, double>> curvature_;
};

}  // namespace cooperrisk::prediction::detail
