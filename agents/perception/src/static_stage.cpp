// Static map structures: obstacle points on or inside building footprints are walls and
// roofs, not road users.
#include <algorithm>
#include <limits>
#include <vector>

#include "cooperrisk/agents/detector_stages.hpp"

namespace cooperrisk::agents {
namespace {

struct Bounds {
  double min_x = std::numeric_limits<double>::infinity();
  double min_y = std::numeric_limits<double>::infinity();
  double max_x = -std::numeric_limits<double>::infinity();
  double max_y = -std::numeric_limits<double>::infinity();
};

}  // namespace

std::size_t remove_static_points(PointCloud& obstacles, std::span<const geometry::Polygon> regions,
                                 double margin_m) {
  if (regions.empty()) return 0;
  // Bounding boxes grown by the margin: most points are far from every region and cost
  // four comparisons per region.
  std::vector<Bounds> bounds(regions.size());
  for (std::size_t r = 0; r < regions.size(); ++r) {
    for (const geometry::Vec2& v : regions[r]) {
      bounds[r].min_x = std::min(bounds[r].min_x, v.x - margin_m);
      bounds[r].min_y = std::min(bounds[r].min_y, v.y - margin_m);
      bounds[r].max_x = std::max(bounds[r].max_x, v.x + margin_m);
      bounds[r].max_y = std::max(bounds[r].max_y, v.y + margin_m);
    }
  }
  const auto is_static = [&](const PointXYZI& p) {
    const geometry::Vec2 q{p.x, p.y};
    for (std::size_t r = 0; r < regions.size(); ++r) {
      const Bounds& b = bounds[r];
      if (q.x < b.min_x || q.x > b.max_x || q.y < b.min_y || q.y > b.max_y) continue;
      if (geometry::contains(regions[r], q) ||
          geometry::distance_to_boundary(regions[r], q) <= margin_m) {
        return true;
      }
    }
    return false;
  };
  const std::size_t before = obstacles.size();
  std::erase_if(obstacles, is_static);
  return before - obstacles.size();
}

}  // namespace cooperrisk::agents
