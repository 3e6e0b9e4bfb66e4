#pragma once
// Class-agnostic non-maximum suppression (NMS) of upright boxes by rotated BEV IoU
// (geometry::bev_iou): the duplicate merge of late fusion, usable on its own.
//
// Greedy, as OpenCOOD's late fusion does it: boxes are visited in descending score
// (ties: lower index first, so the result is deterministic and the caller controls
// precedence by the order of its input); a box is kept unless its IoU with an already
// kept box is strictly greater than the threshold.
//
// Cost: one sort, then each box is compared only with kept boxes in the neighbouring
// cells of a uniform grid, and exact IoU runs only for pairs whose bounding circles
// touch and whose areas allow IoU above the threshold. Measured: the 347 boxes of a
// 4-agent intersection tick in tens of microseconds (README, BM_BevNms).
// Frame: any, as long as all boxes share it. Threading: a pure function.

#include <cstddef>
#include <span>
#include <vector>

#include "cooperrisk/msg/geometry.hpp"

namespace cooperrisk::fusion {

/// Indices of the boxes NMS keeps, in visiting order (descending score, ties by index).
/// A box is suppressed when bev_iou(kept, box) > iou_threshold. Entries with a NaN
/// score, a non-finite centre, yaw, length or width, or a negative length or width
/// (boxes bev_iou refuses) are never kept and never suppress. Throws std::invalid_argument when the
/// spans differ in size.
[[nodiscard]] std::vector<std::size_t> bev_nms(std::span<const msg::Box3> boxes,
                                               std::span<const float> scores, double iou_threshold);

}  // namespace cooperrisk::fusion
