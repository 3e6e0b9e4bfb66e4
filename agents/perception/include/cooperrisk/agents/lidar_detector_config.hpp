#pragma once
// Configuration of the LiDAR object detector (LidarDetector, lidar_detector.hpp).
//
// Config protocol: core/config.hpp (member initializers are the only defaults; the app
// layer loads YAML into these structs, this library never reads YAML). Distances are
// metres; heights are above the fitted ground plane; ranges are horizontal distances
// from the sensor. The defaults suit a 64 x 1024 spinning LiDAR on a car roof or on a
// 5 m roadside mast (sim/lidar's two presets).

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

namespace cooperrisk::agents {

/// Ground removal: a RANSAC plane (PCL, normal within max_slope_deg of vertical) fitted
/// to the points near the nominal ground z = 0 of the ground frame; the nominal plane
/// when too few points support one.
struct GroundConfig {
  double nominal_band_m = 0.5;
  double fit_range_m = 40.0;
  std::uint32_t fit_max_points = 3000;
  double fit_distance_m = 0.1;
  double max_slope_deg = 8.0;
  std::uint32_t max_iterations = 100;
  std::uint32_t min_inliers = 100;
  double height_threshold_m = 0.25;
  double max_height_m = 4.5;

  template <class V>
  void visit_config(V& v) {
    v("nominal_band_m", nominal_band_m,
      "fit candidates: |z| within this of the nominal ground [m]");
    v("fit_range_m", fit_range_m, "fit candidates: within this range of the sensor [m]");
    v("fit_max_points", fit_max_points, "candidates are thinned to at most this many");
    v("fit_distance_m", fit_distance_m, "RANSAC inlier distance to the plane [m]");
    v("max_slope_deg", max_slope_deg, "largest plane tilt from horizontal [deg]");
    v("max_iterations", max_iterations, "RANSAC iterations");
    v("min_inliers", min_inliers, "fewer inliers: use the nominal plane z = 0");
    v("height_threshold_m", height_threshold_m,
      "points lower than this above the plane are ground [m]");
    v("max_height_m", max_height_m, "points higher than this above the plane are dropped [m]");
  }
};

/// Euclidean clustering (PCL, kd-tree) of the down-sampled obstacle points.
struct ClusterConfig {
  double tolerance_m = 1.0;
  std::uint32_t min_points = 5;

  template <class V>
  void visit_config(V& v) {
    v("tolerance_m", tolerance_m, "largest gap between neighbours of one cluster [m]");
    v("min_points", min_points,
      "clusters with fewer LiDAR points (before down-sampling) are dropped");
  }
};

/// Criterion of the heading search of the rectangle fit (box_fit.hpp).
enum class FitCriterion : std::uint8_t {
  kCloseness,  ///< points close to the nearest edge (L-shape fitting); suits partial views
  kArea,       ///< smallest enclosing area; suits full footprints
};
constexpr auto enum_names(FitCriterion /*unused*/) {
  return std::array{std::pair{FitCriterion::kCloseness, std::string_view("closeness")},
                    std::pair{FitCriterion::kArea, std::string_view("area")}};
}

struct BoxFitConfig {
  FitCriterion criterion = FitCriterion::kCloseness;
  double coarse_step_deg = 5.0;
  double fine_step_deg = 1.0;
  double closeness_floor_m = 0.05;
  std::uint32_t max_fit_points = 300;

  template <class V>
  void visit_config(V& v) {
    v("criterion", criterion, "heading search criterion: closeness or area");
    v("coarse_step_deg", coarse_step_deg, "heading search step over [0, 90) [deg]");
    v("fine_step_deg", fine_step_deg, "refinement step around the best coarse heading [deg]");
    v("closeness_floor_m", closeness_floor_m, "closeness: distances below this count as this [m]");
    v("max_fit_points", max_fit_points, "larger clusters are thinned for the heading search");
  }
};

/// Footprint of a class: what a partially seen object is completed to.
struct ClassSize {
  double length_m = 0.0;
  double width_m = 0.0;

  template <class V>
  void visit_config(V& v) {
    v("length_m", length_m, "typical length [m]");
    v("width_m", width_m, "typical width [m]");
  }
};

/// Class from the observed size (observed length >= observed width, height = highest
/// point above the ground), tried in this order: too low, too high or too large ->
/// rejected; tall -> bus if long enough, else truck; short footprint -> pedestrian;
/// thin, short and tall -> cyclist; car-sized -> car; anything else -> unknown.
struct ClassifierConfig {
  double min_height_m = 0.4;
  double max_height_m = 4.3;
  double max_length_m = 14.0;
  double max_width_m = 3.6;
  double large_vehicle_min_height_m = 2.4;
  double bus_min_length_m = 11.0;
  double pedestrian_max_length_m = 1.0;
  double cyclist_max_length_m = 2.3;
  double cyclist_max_width_m = 1.0;
  double cyclist_min_height_m = 1.72;
  double car_max_length_m = 6.5;
  double car_max_width_m = 2.6;
  double width_axis_margin_m = 0.4;
  ClassSize car{4.6, 1.85};
  ClassSize truck{9.0, 2.5};
  ClassSize bus{12.0, 2.55};
  ClassSize cyclist{1.8, 0.7};
  ClassSize pedestrian{0.6, 0.6};

  template <class V>
  void visit_config(V& v) {
    v("min_height_m", min_height_m, "lower clusters are rejected (kerbs, debris) [m]");
    v("max_height_m", max_height_m, "taller clusters are rejected (walls, poles) [m]");
    v("max_length_m", max_length_m, "longer observed footprints are rejected [m]");
    v("max_width_m", max_width_m, "wider observed footprints are rejected [m]");
    v("large_vehicle_min_height_m", large_vehicle_min_height_m,
      "truck or bus from this height [m]");
    v("bus_min_length_m", bus_min_length_m, "a large vehicle this long is a bus [m]");
    v("pedestrian_max_length_m", pedestrian_max_length_m, "pedestrian up to this length [m]");
    v("cyclist_max_length_m", cyclist_max_length_m, "cyclist up to this length [m]");
    v("cyclist_max_width_m", cyclist_max_width_m, "cyclist up to this width [m]");
    v("cyclist_min_height_m", cyclist_min_height_m, "cyclist from this height (lower: car) [m]");
    v("car_max_length_m", car_max_length_m, "car up to this length [m]");
    v("car_max_width_m", car_max_width_m, "car up to this width [m]");
    v("width_axis_margin_m", width_axis_margin_m,
      "neither side longer than the typical width + this: the length runs along the line "
      "of sight [m]");
    v("car", car, "typical car footprint");
    v("truck", truck, "typical truck footprint");
    v("bus", bus, "typical bus footprint");
    v("cyclist", cyclist, "typical cyclist footprint");
    v("pedestrian", pedestrian, "typical pedestrian footprint");
  }
};

/// Suppression of duplicates: of two detections whose footprints overlap by more than
/// this fraction of the smaller one, the lower-scored goes (fragments of one object
/// completed into boxes that cover each other).
struct SuppressionConfig {
  double max_overlap = 0.2;

  template <class V>
  void visit_config(V& v) {
    v("max_overlap", max_overlap,
      "largest footprint overlap / smaller footprint two detections may keep, 0-1; 1 = off");
  }
};

/// score = (1 - exp(-points / points_scale)) * (0.5 + 0.5 * completeness), completeness =
/// observed half-perimeter / completed half-perimeter; times unknown_scale if unknown.
struct ScoreConfig {
  double points_scale = 30.0;
  double unknown_scale = 0.3;
  bool report_unknown = true;

  template <class V>
  void visit_config(V& v) {
    v("points_scale", points_scale, "point count at which the score reaches 63 % of its maximum");
    v("unknown_scale", unknown_scale, "score factor of unknown-class objects, 0-1");
    v("report_unknown", report_unknown, "report unknown-class objects at all");
  }
};

struct LidarDetectorConfig {
  double min_range_m = 1.5;
  double max_range_m = 80.0;
  /// Footprint of the carrier centred on the ground-frame origin; points inside it are
  /// the vehicle itself and are dropped. 0 = off (the simulator hides the carrier).
  double carrier_length_m = 0.0;
  double carrier_width_m = 0.0;
  GroundConfig ground;
  /// Obstacle points inside or this close to a static map region (building footprints
  /// passed to detect()) are dropped [m].
  double static_margin_m = 0.3;
  /// Voxel-grid (PCL) leaf before clustering [m]; 0 = cluster every point.
  double voxel_leaf_m = 0.4;
  ClusterConfig cluster;
  BoxFitConfig box_fit;
  ClassifierConfig classes;
  ScoreConfig score;
  SuppressionConfig suppression;

  template <class V>
  void visit_config(V& v) {
    v("min_range_m", min_range_m,
      "closer points (horizontal range from the sensor) are dropped [m]");
    v("max_range_m", max_range_m, "farther points are dropped [m]");
    v("carrier_length_m", carrier_length_m, "own-vehicle footprint to drop, length [m]; 0 = off");
    v("carrier_width_m", carrier_width_m, "own-vehicle footprint to drop, width [m]; 0 = off");
    v("ground", ground, "ground removal");
    v("static_margin_m", static_margin_m,
      "points this close to a static map region are dropped [m]");
    v("voxel_leaf_m", voxel_leaf_m, "voxel-grid leaf before clustering [m]; 0 = none");
    v("cluster", cluster, "Euclidean clustering");
    v("box_fit", box_fit, "oriented box fitting");
    v("classes", classes, "class from size, typical sizes");
    v("score", score, "confidence score");
    v("suppression", suppression, "duplicate suppression");
  }
};

/// The first problem with `config` as a message naming the key, the value and the
/// allowed range, or std::nullopt when the config is usable.
[[nodiscard]] std::optional<std::string> check_lidar_detector_config(
    const LidarDetectorConfig& config);

}  // namespace cooperrisk::agents
