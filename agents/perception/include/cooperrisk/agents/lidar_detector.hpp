#pragma once
// LiDAR object detector: one point cloud of one sensor in, upright 3-D boxes out.
//
// Pipeline (detector_stages.hpp has each stage on its own; PCL 1.13 inside, never in
// this interface):
//  1. points to the level ground frame (sensor_in_ground), NaN/inf points skipped and
//     counted, horizontal range crop, carrier-footprint crop;
//  2. ground: RANSAC plane (PCL SACSegmentation, perpendicular-plane model) on the
//     points near the nominal ground; points within height_threshold of it are ground,
//     points above max_height are dropped. Robust for a pitched, elevated roadside unit
//     because the fit runs in the level frame;
//  3. optional static map regions (building footprints): their points are dropped;
//     then voxel-grid down-sampling (PCL VoxelGrid);
//  4. Euclidean clusters on a kd-tree (PCL), then each cluster's original points;
//  5. per cluster: heading search (L-shape closeness or area), class from size,
//     completion of partial views to the class's typical footprint away from the
//     sensor, a score in [0, 1] from the point count and completeness.
//
// Output boxes are in the SENSOR frame, in geometry/transform.hpp's convention for
// tilted frames (exact centre, unchanged sizes, yaw = azimuth of the projected heading;
// geometry::box_to_parent recovers the level box). Headings are modulo pi.
//
// Errors: a config check_lidar_detector_config() rejects throws std::invalid_argument
// in the constructor (start-up only). A non-finite sensor_in_ground gives an error
// result; bad points are skipped and counted; nothing else fails.
// Threading: immutable after construction; detect() is const and may run concurrently.

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "cooperrisk/agents/detector_stages.hpp"
#include "cooperrisk/agents/lidar_detector_config.hpp"
#include "cooperrisk/agents/point_cloud.hpp"
#include "cooperrisk/geometry/polygon.hpp"
#include "cooperrisk/msg/agent_info.hpp"
#include "cooperrisk/msg/geometry.hpp"

namespace cooperrisk::agents {

/// What one detect() call did: counts per stage, for v2x/status and tests.
struct DetectorStats {
  std::size_t input_points = 0;
  std::size_t nonfinite_points = 0;
  std::size_t out_of_range_points = 0;
  std::size_t carrier_points = 0;
  std::size_t ground_points = 0;
  std::size_t too_high_points = 0;
  std::size_t static_points = 0;  ///< on or inside a static map region
  std::size_t obstacle_points = 0;
  std::size_t voxels = 0;  ///< = obstacle_points without down-sampling
  std::size_t clusters = 0;
  std::size_t small_clusters = 0;     ///< fewer than cluster.min_points points
  std::size_t rejected_clusters = 0;  ///< by the size rules (or unknown, not reported)
  std::size_t suppressed = 0;         ///< duplicates dropped by suppress_overlaps
  bool ground_plane_fitted = false;
  GroundPlane ground_plane;
};

struct DetectionResult {
  /// Sensor frame; descending score.
  std::vector<msg::Detection> detections;
  DetectorStats stats;
  /// Empty on success; else why nothing was detected (detections then empty).
  std::string error;
  [[nodiscard]] bool ok() const { return error.empty(); }
};

class LidarDetector {
 public:
  /// Throws std::invalid_argument with check_lidar_detector_config()'s message.
  explicit LidarDetector(const LidarDetectorConfig& config);

  [[nodiscard]] const LidarDetectorConfig& config() const { return config_; }

  /// Detects objects in `sensor_points` (sensor frame). `sensor_in_ground` is the
  /// sensor's pose in a level frame whose z = 0 is the nominal ground under the carrier
  /// (AgentInfo::sensor_extrinsics; sim::LidarMount in radians). `static_regions` are
  /// optional map structures (building footprints) in that ground frame: points on and
  /// inside them are dropped before clustering (Autoware's map-based filtering); without
  /// them walls become clusters and some pass as trucks.
  [[nodiscard]] DetectionResult detect(
      const PointCloud& sensor_points, const msg::Pose3& sensor_in_ground,
      std::span<const geometry::Polygon> static_regions = {}) const;

 private:
  LidarDetectorConfig config_;
};

}  // namespace cooperrisk::agents
