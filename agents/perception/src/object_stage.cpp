// One cluster -> one object hypothesis: rectangle, class, completion, score.
#include <algorithm>
#include <cmath>
#include <vector>

#include "cooperrisk/agents/box_fit.hpp"
#include "cooperrisk/agents/detector_stages.hpp"
#include "cooperrisk/geometry/bev_iou.hpp"

namespace cooperrisk::agents {

std::optional<ObjectHypothesis> fit_object(const PointCloud& cluster, const GroundPlane& plane,
                                           const geometry::Vec2& sensor_xy,
                                           const LidarDetectorConfig& config) {
  if (cluster.empty()) return std::nullopt;
  std::vector<geometry::Vec2> footprint;
  footprint.reserve(cluster.size());
  double height = 0.0;
  for (const PointXYZI& p : cluster) {
    footprint.push_back({p.x, p.y});
    height = std::max(height, static_cast<double>(p.z));
  }
  const RectangleFit fit = fit_rectangle(footprint, config.box_fit);
  const double observed_length = std::max(fit.extent_u(), fit.extent_v());
  const double observed_width = std::min(fit.extent_u(), fit.extent_v());
  const auto cls = classify_by_size(observed_length, observed_width, height, config.classes);
  if (!cls) return std::nullopt;
  const bool unknown = *cls == msg::ObjectClass::kUnknown;
  if (unknown && !config.score.report_unknown) return std::nullopt;

  const CompletedFootprint completed = complete_footprint(fit, *cls, sensor_xy, config.classes);
  ObjectHypothesis h;
  h.object_class = *cls;
  h.box = completed.box;
  // Standing on the plane: the lowest points were cut off as ground.
  h.box.height_m = height;
  h.box.z_m = plane.z_at(h.box.x_m, h.box.y_m) + 0.5 * height;
  h.points = cluster.size();
  h.observed_length_m = observed_length;
  h.observed_width_m = observed_width;
  const double from_points =
      1.0 - std::exp(-static_cast<double>(cluster.size()) / config.score.points_scale);
  const double score = from_points * (0.5 + 0.5 * completed.completeness) *
                       (unknown ? config.score.unknown_scale : 1.0);
  h.score = static_cast<float>(std::clamp(score, 0.0, 1.0));
  return h;
}

std::vector<ObjectHypothesis> suppress_overlaps(std::vector<ObjectHypothesis> objects,
                                                double max_overlap) {
  std::stable_sort(
      objects.begin(), objects.end(),
      [](const ObjectHypothesis& a, const ObjectHypothesis& b) { return a.score > b.score; });
  if (max_overlap >= 1.0) return objects;
  std::vector<ObjectHypothesis> kept;
  kept.reserve(objects.size());
  for (ObjectHypothesis& o : objects) {
    const double area = o.box.length_m * o.box.width_m;
    const bool duplicate = std::any_of(kept.begin(), kept.end(), [&](const ObjectHypothesis& k) {
      const double smaller = std::min(area, k.box.length_m * k.box.width_m);
      return smaller > 0.0 && geometry::bev_intersection_area(o.box, k.box) > max_overlap * smaller;
    });
    if (!duplicate) kept.push_back(std::move(o));
  }
  return kept;
}

}  // namespace cooperrisk::agents
