// Ground removal: crop, RANSAC plane in the level ground frame, height band.
#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "cooperrisk/agents/detector_stages.hpp"
#include "cooperrisk/geometry/transform.hpp"
#include "pcl_convert.hpp"

namespace cooperrisk::agents {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// RANSAC over the candidates; nullopt when it finds no plane with enough support.
std::optional<GroundPlane> fit_plane(const PointCloud& candidates, const GroundConfig& config,
                                     std::size_t& inliers_out) {
  if (candidates.size() < config.min_inliers || candidates.size() < 3) return std::nullopt;
  const auto cloud = detail::to_pcl_xyz(candidates);
  pcl::SACSegmentation<pcl::PointXYZ> seg(/*random=*/false);  // fixed seed: same cloud, same plane
  seg.setModelType(pcl::SACMODEL_PERPENDICULAR_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setAxis(Eigen::Vector3f::UnitZ());
  seg.setEpsAngle(config.max_slope_deg * kDegToRad);
  seg.setDistanceThreshold(config.fit_distance_m);
  seg.setMaxIterations(static_cast<int>(config.max_iterations));
  seg.setOptimizeCoefficients(true);
  seg.setInputCloud(cloud);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  seg.segment(inliers, coefficients);
  inliers_out = inliers.indices.size();
  if (inliers.indices.size() < config.min_inliers || coefficients.values.size() != 4) {
    return std::nullopt;
  }
  const auto& v = coefficients.values;
  const double norm = std::sqrt(double{v[0]} * v[0] + double{v[1]} * v[1] + double{v[2]} * v[2]);
  if (!(norm > 0.0) || !std::isfinite(v[3])) return std::nullopt;
  const double sign = v[2] < 0.0F ? -1.0 : 1.0;  // normal up
  GroundPlane plane{sign * v[0] / norm, sign * v[1] / norm, sign * v[2] / norm, sign * v[3] / norm};
  // The refit on all inliers may leave the cone RANSAC searched; do not accept that.
  if (plane.c < std::cos(config.max_slope_deg * kDegToRad)) return std::nullopt;
  return plane;
}

}  // namespace

GroundStageResult remove_ground(const PointCloud& sensor_points, const msg::Pose3& sensor_in_ground,
                                const LidarDetectorConfig& config) {
  const GroundConfig& gc = config.ground;
  const geometry::Transform3 t = geometry::to_transform(sensor_in_ground);
  const double sx = t.translation.x;
  const double sy = t.translation.y;
  const double half_length = 0.5 * config.carrier_length_m;
  const double half_width = 0.5 * config.carrier_width_m;
  const bool crop_carrier = half_length > 0.0 && half_width > 0.0;
  const double min_range2 = config.min_range_m * config.min_range_m;
  const double max_range2 = config.max_range_m * config.max_range_m;
  const double fit_range2 = gc.fit_range_m * gc.fit_range_m;

  enum class Kind { kSkip, kKeep, kCandidate };
  GroundStageResult out;
  // The point in the ground frame and what the crops make of it (counted when `count`).
  const auto classify = [&](const PointXYZI& p, geometry::Vec3& g, bool count) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      if (count) ++out.nonfinite_points;
      return Kind::kSkip;
    }
    g = t.apply({p.x, p.y, p.z});
    const double range2 = (g.x - sx) * (g.x - sx) + (g.y - sy) * (g.y - sy);
    if (!(range2 >= min_range2 && range2 <= max_range2)) {
      if (count) ++out.out_of_range_points;
      return Kind::kSkip;
    }
    if (crop_carrier && std::abs(g.x) <= half_length && std::abs(g.y) <= half_width) {
      if (count) ++out.carrier_points;
      return Kind::kSkip;
    }
    return std::abs(g.z) <= gc.nominal_band_m && range2 <= fit_range2 ? Kind::kCandidate
                                                                      : Kind::kKeep;
  };

  // Three passes over the input instead of one copy of it: transforming a point again
  // is cheaper than writing and re-reading a ground-frame copy of the whole scan. Pass
  // 1 counts the fit candidates, pass 2 takes every k-th of them (an even stride keeps
  // them spread over the fit area), pass 3 sorts every point against the plane.
  geometry::Vec3 g;
  std::size_t candidate_count = 0;
  for (const PointXYZI& p : sensor_points) {
    candidate_count += classify(p, g, false) == Kind::kCandidate ? 1 : 0;
  }
  const std::size_t limit = std::max<std::size_t>(gc.fit_max_points, 3);
  const std::size_t stride = std::max<std::size_t>((candidate_count + limit - 1) / limit, 1);
  PointCloud candidates;
  candidates.reserve(std::min(candidate_count, limit));
  std::size_t seen = 0;
  for (const PointXYZI& p : sensor_points) {
    if (classify(p, g, false) != Kind::kCandidate) continue;
    if (seen++ % stride == 0) {
      candidates.push_back(
          {static_cast<float>(g.x), static_cast<float>(g.y), static_cast<float>(g.z), p.intensity});
    }
  }
  if (const auto plane = fit_plane(candidates, gc, out.fit_inliers)) {
    out.plane = *plane;
    out.plane_fitted = true;
  }

  for (const PointXYZI& p : sensor_points) {
    if (classify(p, g, true) == Kind::kSkip) continue;
    const double h = out.plane.height_of(g.x, g.y, g.z);
    if (h <= gc.height_threshold_m) {
      ++out.ground_points;
    } else if (h > gc.max_height_m) {
      ++out.too_high_points;
    } else {
      out.obstacles.push_back(
          {static_cast<float>(g.x), static_cast<float>(g.y), static_cast<float>(h), p.intensity});
    }
  }
  return out;
}

}  // namespace cooperrisk::agents
