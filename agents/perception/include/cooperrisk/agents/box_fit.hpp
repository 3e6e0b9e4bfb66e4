#pragma once
// Oriented box fitting of one cluster in the bird's-eye view: the heading search
// (L-shape fitting), the class from the observed size, and the completion of a
// partially seen object to its class's typical footprint, away from the sensor.
//
// Frame: the detector's ground frame (level, z up; see lidar_detector.hpp), metres,
// radians. Threading: pure functions.

#include <optional>
#include <span>

#include "cooperrisk/agents/lidar_detector_config.hpp"
#include "cooperrisk/geometry/polygon.hpp"
#include "cooperrisk/msg/geometry.hpp"

namespace cooperrisk::agents {

/// A rectangle aligned with heading_rad: u along (cos, sin) of the heading, v along
/// its left normal; the points' projections span [min_u, max_u] x [min_v, max_v].
struct RectangleFit {
  double heading_rad = 0.0;  ///< in [0, pi/2): a rectangle repeats every quarter turn
  double min_u = 0.0;
  double max_u = 0.0;
  double min_v = 0.0;
  double max_v = 0.0;
  [[nodiscard]] double extent_u() const { return max_u - min_u; }
  [[nodiscard]] double extent_v() const { return max_v - min_v; }
};

/// Searches headings over [0, 90 deg) in coarse steps, then around the best one in fine
/// steps, and returns the rectangle the criterion likes best:
///  * kCloseness (Zhang et al.'s L-shape criterion): maximise sum over points of
///    1 / max(d, floor), d = distance to the nearest of the rectangle's edges in the
///    nearer of the two axes; the visible sides of a partly seen object hug two edges.
///  * kArea: minimise the area of the enclosing rectangle.
/// At most `config.max_fit_points` points (an even stride) take part in the search;
/// the extents use all of them. Empty input gives a zero rectangle at the origin.
[[nodiscard]] RectangleFit fit_rectangle(std::span<const geometry::Vec2> points,
                                         const BoxFitConfig& config);

/// The class of an object with observed footprint length >= width and height
/// (ClassifierConfig's rules); nullopt = rejected (not a road user: too low, too high,
/// too large).
[[nodiscard]] std::optional<msg::ObjectClass> classify_by_size(double observed_length_m,
                                                               double observed_width_m,
                                                               double height_m,
                                                               const ClassifierConfig& config);

/// Typical footprint of a class; unknown (and classes without a size) give 0 x 0.
[[nodiscard]] ClassSize typical_size(msg::ObjectClass object_class, const ClassifierConfig& config);

/// A completed footprint: the box (z and height left 0) and how much of it was seen.
struct CompletedFootprint {
  msg::Box3 box;  ///< heading in (-pi/2, pi/2] (a footprint has no front)
  /// Observed half-perimeter / completed half-perimeter, in [0, 1].
  double completeness = 1.0;
};

/// Turns `fit` into a box of `object_class`: the observed rectangle's long side is the
/// length unless neither side is longer than the typical width + width_axis_margin_m;
/// then a front or rear face (across the line of sight) and at most a short piece of
/// side were seen, and the length is the axis closer to the line of sight from the
/// sensor to the rectangle's centre. Each side shorter than the
/// typical size is extended to it, keeping the edge nearer to the sensor at `sensor_xy`
/// (the far side was not seen); with the sensor between the two edges, about the
/// centre. Sides longer than typical are kept as observed; unknown objects are not
/// extended.
[[nodiscard]] CompletedFootprint complete_footprint(const RectangleFit& fit,
                                                    msg::ObjectClass object_class,
                                                    const geometry::Vec2& sensor_xy,
                                                    const ClassifierConfig& config);

}  // namespace cooperrisk::agents
