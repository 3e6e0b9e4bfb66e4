#include "cooperrisk/fusion/bev_nms.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "cooperrisk/geometry/bev_iou.hpp"

namespace cooperrisk::fusion {
namespace {

bool usable(const msg::Box3& b, float score) {
  return !std::isnan(score) && std::isfinite(b.x_m) && std::isfinite(b.y_m) &&
         std::isfinite(b.yaw_rad) && std::isfinite(b.length_m) && std::isfinite(b.width_m) &&
         b.length_m >= 0.0 && b.width_m >= 0.0;
}

// Per box, what the cheap rejects need.
struct Footprint {
  double x_m;
  double y_m;
  double radius_m;  // bounding circle, as bev_iou's own reject
  double area_m2;
};

Footprint footprint(const msg::Box3& b) {
  return {b.x_m, b.y_m, 0.5 * std::hypot(b.length_m, b.width_m), b.length_m * b.width_m};
}

constexpr std::size_t kNone = static_cast<std::size_t>(-1);

// Kept boxes in a uniform grid over the candidates' centres, one intrusive list per
// cell (no allocation per cell). Cells are at least twice the largest bounding radius,
// so a candidate's possible overlaps lie in the 3 x 3 cells around it. A grid, not a
// sort-by-x sweep: at an intersection half the boxes share one x band (the cross
// street), which a sweep would scan for every candidate.
class KeptGrid {
 public:
  KeptGrid(std::span<const Footprint> boxes, std::span<const std::size_t> usable)
      : boxes_(boxes), next_(boxes.size(), kNone) {
    double max_x = -std::numeric_limits<double>::infinity();
    double max_y = max_x;
    min_x_ = std::numeric_limits<double>::infinity();
    min_y_ = min_x_;
    for (const std::size_t i : usable) {
      const Footprint& b = boxes[i];
      min_x_ = std::min(min_x_, b.x_m);
      min_y_ = std::min(min_y_, b.y_m);
      max_x = std::max(max_x, b.x_m);
      max_y = std::max(max_y, b.y_m);
      max_radius_m_ = std::max(max_radius_m_, b.radius_m);
    }
    if (usable.empty()) return;
    // Far-apart outliers must not make the grid huge: then cells grow instead.
    const double extent = std::max(max_x - min_x_, max_y - min_y_);
    cell_m_ = std::max({2.0 * max_radius_m_, extent / kMaxCellsPerAxis, 1e-3});
    nx_ = cells_for(max_x - min_x_);
    ny_ = cells_for(max_y - min_y_);
    head_.assign(nx_ * ny_, kNone);
  }

  // True when a kept box overlaps `candidate` by IoU > threshold.
  [[nodiscard]] bool overlaps(std::span<const msg::Box3> boxes, std::size_t candidate,
                              double iou_threshold) const {
    const Footprint& c = boxes_[candidate];
    const double reach = c.radius_m + max_radius_m_;
    const std::size_t x0 = cell(c.x_m - reach, min_x_, nx_);
    const std::size_t x1 = cell(c.x_m + reach, min_x_, nx_);
    const std::size_t y0 = cell(c.y_m - reach, min_y_, ny_);
    const std::size_t y1 = cell(c.y_m + reach, min_y_, ny_);
    for (std::size_t iy = y0; iy <= y1; ++iy) {
      for (std::size_t ix = x0; ix <= x1; ++ix) {
        for (std::size_t k = head_[iy * nx_ + ix]; k != kNone; k = next_[k]) {
          if (may_exceed(boxes_[k], c, iou_threshold) &&
              geometry::bev_iou(boxes[k], boxes[candidate]) > iou_threshold) {
            return true;
          }
        }
      }
    }
    return false;
  }

  void add(std::size_t index) {
    const Footprint& b = boxes_[index];
    const std::size_t at = cell(b.y_m, min_y_, ny_) * nx_ + cell(b.x_m, min_x_, nx_);
    next_[index] = head_[at];
    head_[at] = index;
  }

 private:
  static constexpr double kMaxCellsPerAxis = 64.0;

  // Also safe when the extent overflowed to infinity (then everything is in cell 0).
  [[nodiscard]] std::size_t cells_for(double span_m) const {
    const double n = span_m / cell_m_;
    return n < kMaxCellsPerAxis ? static_cast<std::size_t>(n) + 1
                                : static_cast<std::size_t>(kMaxCellsPerAxis) + 1;
  }

  [[nodiscard]] std::size_t cell(double v, double min, std::size_t n) const {
    const double i = std::floor((v - min) / cell_m_);
    if (!(i > 0.0)) return 0;
    return std::min(static_cast<std::size_t>(i), n - 1);
  }

  // Exact rejects before bev_iou: bounding circles apart (bev_iou's own test, without
  // the square root), or areas so different that even containment gives IoU =
  // min/max area <= threshold (a pedestrian against a car). The factor keeps pairs
  // whose bound is within rounding of the threshold for the exact computation.
  static bool may_exceed(const Footprint& a, const Footprint& b, double iou_threshold) {
    const double dx = a.x_m - b.x_m;
    const double dy = a.y_m - b.y_m;
    const double r = a.radius_m + b.radius_m;
    if (dx * dx + dy * dy > r * r) return false;
    const double small = std::min(a.area_m2, b.area_m2);
    const double large = std::max(a.area_m2, b.area_m2);
    return small >= iou_threshold * large * (1.0 - 1e-9);
  }

  std::span<const Footprint> boxes_;
  std::vector<std::size_t> next_;
  std::vector<std::size_t> head_;
  double min_x_ = 0.0;
  double min_y_ = 0.0;
  double max_radius_m_ = 0.0;
  double cell_m_ = 1.0;
  std::size_t nx_ = 1;
  std::size_t ny_ = 1;
};

}  // namespace

std::vector<std::size_t> bev_nms(std::span<const msg::Box3> boxes, std::span<const float> scores,
                                 double iou_threshold) {
  if (boxes.size() != scores.size()) {
    throw std::invalid_argument("bev_nms: " + std::to_string(boxes.size()) + " boxes but " +
                                std::to_string(scores.size()) + " scores");
  }
  std::vector<std::size_t> order;
  order.reserve(boxes.size());
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    if (usable(boxes[i], scores[i])) order.push_back(i);
  }
  // NaN scores are gone, so this is a strict weak order; the index makes it total.
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return scores[a] != scores[b] ? scores[a] > scores[b] : a < b;
  });

  std::vector<Footprint> footprints(boxes.size());
  for (const std::size_t i : order) footprints[i] = footprint(boxes[i]);
  KeptGrid grid(footprints, order);
  std::vector<std::size_t> kept;
  kept.reserve(order.size());
  for (const std::size_t i : order) {
    if (grid.overlaps(boxes, i, iou_threshold)) continue;
    grid.add(i);
    kept.push_back(i);
  }
  return kept;
}

}  // namespace cooperrisk::fusion
