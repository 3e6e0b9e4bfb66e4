#pragma once
// The stages of LidarDetector::detect(), callable one by one (tests, the stage
// benchmark). Each takes plain structs and returns plain structs; PCL stays inside.
//
//   remove_ground -> remove_static_points -> voxel_downsample -> euclidean_clusters
//                 -> gather_cluster_points -> fit_object (per cluster) -> suppress_overlaps
//
// Frames: the input cloud is in the SENSOR frame; everything after remove_ground is in
// the GROUND frame: the carrier frame the sensor pose `sensor_in_ground` is given in
// (level, z up, origin on the nominal ground, e.g. a vehicle's footprint centre or a
// mast's foot), except that obstacle points carry z = height above the fitted plane.
// Threading: pure functions.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "cooperrisk/agents/lidar_detector_config.hpp"
#include "cooperrisk/agents/point_cloud.hpp"
#include "cooperrisk/geometry/polygon.hpp"
#include "cooperrisk/msg/geometry.hpp"

namespace cooperrisk::agents {

/// a x + b y + c z + d = 0 in the ground frame, (a, b, c) a unit normal with c > 0.
struct GroundPlane {
  double a = 0.0;
  double b = 0.0;
  double c = 1.0;
  double d = 0.0;
  /// Signed height of a point above the plane [m].
  [[nodiscard]] double height_of(double x, double y, double z) const {
    return a * x + b * y + c * z + d;
  }
  /// z of the plane at (x, y) [m].
  [[nodiscard]] double z_at(double x, double y) const { return -(a * x + b * y + d) / c; }
};

struct GroundStageResult {
  /// Ground frame x, y; z = height above `plane`, in (height_threshold, max_height].
  PointCloud obstacles;
  GroundPlane plane;
  bool plane_fitted = false;  ///< false: too few candidates or inliers, nominal z = 0 used
  std::size_t fit_inliers = 0;
  std::size_t nonfinite_points = 0;     ///< skipped: NaN or infinite coordinate
  std::size_t out_of_range_points = 0;  ///< horizontal range outside [min, max]
  std::size_t carrier_points = 0;       ///< inside the carrier footprint
  std::size_t ground_points = 0;        ///< at most height_threshold above the plane
  std::size_t too_high_points = 0;      ///< more than max_height above the plane
};

/// Range crop, carrier crop, RANSAC ground plane, height band. `sensor_in_ground` must
/// be finite (LidarDetector checks it).
[[nodiscard]] GroundStageResult remove_ground(const PointCloud& sensor_points,
                                              const msg::Pose3& sensor_in_ground,
                                              const LidarDetectorConfig& config);

/// Drops the obstacle points (ground frame) inside or within `margin_m` of any of
/// `regions` (static map structures in the ground frame, e.g. building footprints) and
/// returns how many it dropped. The order of the rest is kept.
std::size_t remove_static_points(PointCloud& obstacles, std::span<const geometry::Polygon> regions,
                                 double margin_m);

/// PCL voxel grid: one point (the centroid) per occupied cube of side `leaf_m` > 0.
/// Intensity is averaged too.
[[nodiscard]] PointCloud voxel_downsample(const PointCloud& points, double leaf_m);

/// Indices into the clustered cloud.
using ClusterIndices = std::vector<std::uint32_t>;

/// PCL Euclidean cluster extraction on a kd-tree: connected components of the graph
/// linking points closer than `tolerance_m` (3-D). Every point is in exactly one
/// cluster; no size filter here.
[[nodiscard]] std::vector<ClusterIndices> euclidean_clusters(const PointCloud& points,
                                                             double tolerance_m);

/// The obstacle points of each cluster of `voxels` (found by the voxel each obstacle
/// point falls in, the same cell arithmetic as PCL's grid). With leaf_m == 0 the
/// clusters index `obstacles` directly and `voxels` is unused. Clusters with fewer
/// than `min_points` points are left out.
[[nodiscard]] std::vector<PointCloud> gather_cluster_points(
    const std::vector<ClusterIndices>& clusters, const PointCloud& voxels,
    const PointCloud& obstacles, double leaf_m, std::uint32_t min_points);

/// A detected object in the ground frame.
struct ObjectHypothesis {
  msg::ObjectClass object_class = msg::ObjectClass::kUnknown;
  /// Upright box standing on the fitted plane; heading in (-pi/2, pi/2].
  msg::Box3 box;
  float score = 0.0F;
  std::size_t points = 0;
  /// The rectangle around the points before completion (length >= width).
  double observed_length_m = 0.0;
  double observed_width_m = 0.0;
};

/// Box fit, class and score of one cluster (ground frame, z = height above `plane`),
/// seen from the sensor at `sensor_xy`. nullopt when the cluster is rejected (size
/// rules, or unknown with report_unknown off).
[[nodiscard]] std::optional<ObjectHypothesis> fit_object(const PointCloud& cluster,
                                                         const GroundPlane& plane,
                                                         const geometry::Vec2& sensor_xy,
                                                         const LidarDetectorConfig& config);

/// Greedy suppression in descending score: a hypothesis whose footprint overlaps an
/// already kept one by more than `max_overlap` of the smaller footprint's area is
/// dropped. Returns the kept ones in descending score (ties keep their order).
[[nodiscard]] std::vector<ObjectHypothesis> suppress_overlaps(std::vector<ObjectHypothesis> objects,
                                                              double max_overlap);

}  // namespace cooperrisk::agents
