#include "cooperrisk/agents/lidar_detector_config.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>

namespace cooperrisk::agents {
namespace {

// Written so that NaN fails every check.
bool in_range(double x, double lo, double hi) { return x >= lo && x <= hi; }

std::string problem(const char* key, double value, const char* expected) {
  std::ostringstream s;
  s << "lidar detector config: " << key << " = " << value << ", expected " << expected;
  return s.str();
}

}  // namespace

std::optional<std::string> check_lidar_detector_config(const LidarDetectorConfig& c) {
  if (!in_range(c.min_range_m, 0.0, 1000.0))
    return problem("min_range_m", c.min_range_m, "in [0, 1000]");
  if (!(c.max_range_m > c.min_range_m && c.max_range_m <= 1000.0)) {
    return problem("max_range_m", c.max_range_m, "in (min_range_m, 1000]");
  }
  for (const auto& [key, value] : {std::pair{"carrier_length_m", c.carrier_length_m},
                                   std::pair{"carrier_width_m", c.carrier_width_m}}) {
    if (!in_range(value, 0.0, 50.0)) return problem(key, value, "in [0, 50]");
  }
  const GroundConfig& g = c.ground;
  if (!(g.nominal_band_m > 0.0 && g.nominal_band_m <= 10.0)) {
    return problem("ground.nominal_band_m", g.nominal_band_m, "in (0, 10]");
  }
  if (!(g.fit_range_m > 0.0 && g.fit_range_m <= 1000.0)) {
    return problem("ground.fit_range_m", g.fit_range_m, "in (0, 1000]");
  }
  if (g.fit_max_points < 3) return problem("ground.fit_max_points", g.fit_max_points, ">= 3");
  if (!(g.fit_distance_m > 0.0 && g.fit_distance_m <= 2.0)) {
    return problem("ground.fit_distance_m", g.fit_distance_m, "in (0, 2]");
  }
  if (!(g.max_slope_deg > 0.0 && g.max_slope_deg <= 45.0)) {
    return problem("ground.max_slope_deg", g.max_slope_deg, "in (0, 45]");
  }
  if (g.max_iterations < 1 || g.max_iterations > 100000) {
    return problem("ground.max_iterations", g.max_iterations, "in [1, 100000]");
  }
  if (g.min_inliers < 3) return problem("ground.min_inliers", g.min_inliers, ">= 3");
  if (!in_range(g.height_threshold_m, 0.0, 5.0)) {
    return problem("ground.height_threshold_m", g.height_threshold_m, "in [0, 5]");
  }
  if (!(g.max_height_m > g.height_threshold_m && g.max_height_m <= 100.0)) {
    return problem("ground.max_height_m", g.max_height_m, "in (height_threshold_m, 100]");
  }
  if (!in_range(c.static_margin_m, 0.0, 10.0)) {
    return problem("static_margin_m", c.static_margin_m, "in [0, 10]");
  }
  if (!(c.voxel_leaf_m == 0.0 || in_range(c.voxel_leaf_m, 0.02, 5.0))) {
    return problem("voxel_leaf_m", c.voxel_leaf_m, "0 (off) or in [0.02, 5]");
  }
  if (c.voxel_leaf_m > 0.0) {
    // PCL's VoxelGrid refuses (and passes the cloud through) when the grid over the
    // cloud's bounding box has more than 2^31 - 1 cells.
    const double across = 2.0 * c.max_range_m / c.voxel_leaf_m + 1.0;
    const double up = (g.max_height_m + 1.0) / c.voxel_leaf_m + 1.0;
    if (across * across * up > static_cast<double>(std::numeric_limits<std::int32_t>::max())) {
      return problem("voxel_leaf_m", c.voxel_leaf_m,
                     "a leaf large enough for PCL's grid over max_range_m and ground.max_height_m");
    }
  }
  if (!(c.cluster.tolerance_m > 0.0 && c.cluster.tolerance_m <= 5.0)) {
    return problem("cluster.tolerance_m", c.cluster.tolerance_m, "in (0, 5]");
  }
  if (c.cluster.min_points < 1) return problem("cluster.min_points", c.cluster.min_points, ">= 1");
  const BoxFitConfig& b = c.box_fit;
  if (!(b.coarse_step_deg >= 0.1 && b.coarse_step_deg <= 90.0)) {
    return problem("box_fit.coarse_step_deg", b.coarse_step_deg, "in [0.1, 90]");
  }
  if (!(b.fine_step_deg >= 0.01 && b.fine_step_deg <= b.coarse_step_deg)) {
    return problem("box_fit.fine_step_deg", b.fine_step_deg, "in [0.01, coarse_step_deg]");
  }
  if (!(b.closeness_floor_m > 0.0 && b.closeness_floor_m <= 10.0)) {
    return problem("box_fit.closeness_floor_m", b.closeness_floor_m, "in (0, 10]");
  }
  if (b.max_fit_points < 2) return problem("box_fit.max_fit_points", b.max_fit_points, ">= 2");
  const ClassifierConfig& k = c.classes;
  for (const auto& [key, value] :
       {std::pair{"classes.min_height_m", k.min_height_m},
        std::pair{"classes.max_height_m", k.max_height_m},
        std::pair{"classes.max_length_m", k.max_length_m},
        std::pair{"classes.max_width_m", k.max_width_m},
        std::pair{"classes.large_vehicle_min_height_m", k.large_vehicle_min_height_m},
        std::pair{"classes.bus_min_length_m", k.bus_min_length_m},
        std::pair{"classes.pedestrian_max_length_m", k.pedestrian_max_length_m},
        std::pair{"classes.cyclist_max_length_m", k.cyclist_max_length_m},
        std::pair{"classes.cyclist_max_width_m", k.cyclist_max_width_m},
        std::pair{"classes.cyclist_min_height_m", k.cyclist_min_height_m},
        std::pair{"classes.car_max_length_m", k.car_max_length_m},
        std::pair{"classes.car_max_width_m", k.car_max_width_m},
        std::pair{"classes.width_axis_margin_m", k.width_axis_margin_m}}) {
    if (!in_range(value, 0.0, 100.0)) return problem(key, value, "in [0, 100]");
  }
  if (!(k.max_height_m > k.min_height_m)) {
    return problem("classes.max_height_m", k.max_height_m, "> classes.min_height_m");
  }
  for (const auto& [key, size] :
       {std::pair{"classes.car", k.car}, std::pair{"classes.truck", k.truck},
        std::pair{"classes.bus", k.bus}, std::pair{"classes.cyclist", k.cyclist},
        std::pair{"classes.pedestrian", k.pedestrian}}) {
    if (!(in_range(size.length_m, 0.01, 100.0) && in_range(size.width_m, 0.01, 100.0))) {
      return problem(key, size.length_m, "length_m and width_m in [0.01, 100]");
    }
  }
  if (!(c.score.points_scale > 0.0 && c.score.points_scale <= 1e6)) {
    return problem("score.points_scale", c.score.points_scale, "in (0, 1e6]");
  }
  if (!in_range(c.score.unknown_scale, 0.0, 1.0)) {
    return problem("score.unknown_scale", c.score.unknown_scale, "in [0, 1]");
  }
  if (!in_range(c.suppression.max_overlap, 0.0, 1.0)) {
    return problem("suppression.max_overlap", c.suppression.max_overlap, "in [0, 1]");
  }
  return std::nullopt;
}

}  // namespace cooperrisk::agents
