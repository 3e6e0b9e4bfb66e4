#pragma once
// Rotated-box intersection over union in the bird's-eye view (BEV): the footprints of
// two upright boxes (centre x/y, length, width, yaw; z and height are ignored) are
// intersected exactly as convex polygons. Used by detector evaluation (AP@0.5,
// REFERENCE.md section 4), late-fusion NMS and the metrics.
//
// Frame: both boxes in the same frame (any: world, ego, sensor); metres, radians.
// Threading: pure functions, safe from any thread. Cost: a bounding-circle reject,
// then one convex clip of a quadrilateral by a quadrilateral (~0.3 us with
// overlap, BM_BevIou in tests/bench/perception_bench.cpp).

#include "cooperrisk/msg/geometry.hpp"

namespace cooperrisk::geometry {

/// Area [m^2] of the intersection of the two footprints. 0 when either box has a
/// non-finite field or a negative length or width.
[[nodiscard]] double bev_intersection_area(const msg::Box3& a, const msg::Box3& b);

/// intersection / (area a + area b - intersection), in [0, 1]. 0 when the union is
/// empty (both footprints degenerate) or either box is invalid (as above).
[[nodiscard]] double bev_iou(const msg::Box3& a, const msg::Box3& b);

}  // namespace cooperrisk::geometry
