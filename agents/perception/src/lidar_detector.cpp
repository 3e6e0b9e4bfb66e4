#include "cooperrisk/agents/lidar_detector.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cooperrisk/geometry/transform.hpp"

namespace cooperrisk::agents {

LidarDetector::LidarDetector(const LidarDetectorConfig& config) : config_(config) {
  if (const auto problem = check_lidar_detector_config(config_)) {
    throw std::invalid_argument(*problem);
  }
}

DetectionResult LidarDetector::detect(const PointCloud& sensor_points,
                                      const msg::Pose3& sensor_in_ground,
                                      std::span<const geometry::Polygon> static_regions) const {
  DetectionResult result;
  DetectorStats& st = result.stats;
  st.input_points = sensor_points.size();
  for (const double v :
       {sensor_in_ground.x_m, sensor_in_ground.y_m, sensor_in_ground.z_m, sensor_in_ground.roll_rad,
        sensor_in_ground.pitch_rad, sensor_in_ground.yaw_rad}) {
    if (!std::isfinite(v)) {
      result.error = "lidar detector: sensor_in_ground has a non-finite value";
      return result;
    }
  }

  GroundStageResult ground = remove_ground(sensor_points, sensor_in_ground, config_);
  st.nonfinite_points = ground.nonfinite_points;
  st.out_of_range_points = ground.out_of_range_points;
  st.carrier_points = ground.carrier_points;
  st.ground_points = ground.ground_points;
  st.too_high_points = ground.too_high_points;
  st.static_points =
      remove_static_points(ground.obstacles, static_regions, config_.static_margin_m);
  st.obstacle_points = ground.obstacles.size();
  st.ground_plane_fitted = ground.plane_fitted;
  st.ground_plane = ground.plane;

  const bool downsample = config_.voxel_leaf_m > 0.0;
  const PointCloud voxels =
      downsample ? voxel_downsample(ground.obstacles, config_.voxel_leaf_m) : PointCloud{};
  const PointCloud& clustered = downsample ? voxels : ground.obstacles;
  st.voxels = clustered.size();
  const auto clusters = euclidean_clusters(clustered, config_.cluster.tolerance_m);
  st.clusters = clusters.size();
  const auto cluster_points = gather_cluster_points(
      clusters, voxels, ground.obstacles, config_.voxel_leaf_m, config_.cluster.min_points);
  st.small_clusters = clusters.size() - cluster_points.size();

  const geometry::Transform3 ground_from_sensor = geometry::to_transform(sensor_in_ground);
  const geometry::Vec2 sensor_xy{ground_from_sensor.translation.x,
                                 ground_from_sensor.translation.y};
  std::vector<ObjectHypothesis> objects;
  objects.reserve(cluster_points.size());
  for (const PointCloud& cluster : cluster_points) {
    if (auto object = fit_object(cluster, ground.plane, sensor_xy, config_)) {
      objects.push_back(*object);
    } else {
      ++st.rejected_clusters;
    }
  }
  const std::size_t fitted = objects.size();
  objects = suppress_overlaps(std::move(objects), config_.suppression.max_overlap);
  st.suppressed = fitted - objects.size();
  result.detections.reserve(objects.size());
  for (const ObjectHypothesis& o : objects) {
    msg::Detection d;
    d.object_class = o.object_class;
    d.score = o.score;
    d.box = geometry::box_to_child(o.box, ground_from_sensor);
    result.detections.push_back(d);
  }
  return result;
}

}  // namespace cooperrisk::agents
