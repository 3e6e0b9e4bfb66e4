#include "cooperrisk/geometry/bev_iou.hpp"

#include <algorithm>
#include <cmath>

#include "cooperrisk/geometry/polygon.hpp"

namespace cooperrisk::geometry {
namespace {

bool valid(const msg::Box3& b) {
  return std::isfinite(b.x_m) && std::isfinite(b.y_m) && std::isfinite(b.yaw_rad) &&
         std::isfinite(b.length_m) && std::isfinite(b.width_m) && b.length_m >= 0.0 &&
         b.width_m >= 0.0;
}

// Both boxes valid. The footprints are built around a's centre so that world
// coordinates (hundreds of metres) do not cost digits in the clipping.
double intersection(const msg::Box3& a, const msg::Box3& b) {
  const double dx = b.x_m - a.x_m;
  const double dy = b.y_m - a.y_m;
  const double ra = 0.5 * std::hypot(a.length_m, a.width_m);
  const double rb = 0.5 * std::hypot(b.length_m, b.width_m);
  if (std::hypot(dx, dy) > ra + rb) return 0.0;  // bounding circles apart
  msg::Box3 local_a = a;
  local_a.x_m = 0.0;
  local_a.y_m = 0.0;
  msg::Box3 local_b = b;
  local_b.x_m = dx;
  local_b.y_m = dy;
  return polygon_area(clip_convex(box_polygon(local_b), box_polygon(local_a)));
}

}  // namespace

double bev_intersection_area(const msg::Box3& a, const msg::Box3& b) {
  if (!valid(a) || !valid(b)) return 0.0;
  return intersection(a, b);
}

double bev_iou(const msg::Box3& a, const msg::Box3& b) {
  if (!valid(a) || !valid(b)) return 0.0;
  const double inter = intersection(a, b);
  const double uni = a.length_m * a.width_m + b.length_m * b.width_m - inter;
  if (!(uni > 0.0)) return 0.0;
  return std::clamp(inter / uni, 0.0, 1.0);
}

}  // namespace cooperrisk::geometry
