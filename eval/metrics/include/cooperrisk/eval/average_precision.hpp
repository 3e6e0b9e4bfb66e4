#pragma once
// Average precision of 3-D detections at a BEV IoU threshold (AP@0.5), REFERENCE.md
// section 4, OpenCOOD's convention with the global sort:
//
//  1. Matching, per frame: the frame's detections in descending score order; each is a
//     true positive if its best BEV IoU (geometry::bev_iou, rotated boxes) with a
//     still-unmatched ground-truth box of the SAME frame is >= the threshold (that box
//     is then matched), else a false positive. Greedy and one-to-one.
//  2. Accumulation: all detections of all frames sorted by score (ScoreOrder::kGlobal,
//     the default and what reports use), or frame after frame in each frame's own
//     order (kPerFrame: what OpenCOOD's code does; it under-reports AP and is here
//     only to show by how much). Precision = TP / (TP + FP) and recall = TP / GT
//     after each detection.
//  3. VOC2010 all-point interpolation: the area under the precision envelope
//     (precision made non-increasing from the right) over recall.
//
// Class-agnostic: every detection is compared with every ground-truth box of its frame;
// filter both lists first for a per-class AP. Ties in score keep frame order, then the
// order within the frame (deterministic).
//
// Extension, off unless used: ApFrame::ignored holds "don't care" boxes (e.g. objects
// with too few LiDAR points to count). A detection that is not a true positive but
// overlaps an ignored box at IoU >= threshold is dropped (neither TP nor FP).
//
// Frame: detections and ground truth of a frame in the same frame (any: world, ego,
// sensor). Threading: pure functions.

#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

#include "cooperrisk/msg/agent_info.hpp"
#include "cooperrisk/msg/geometry.hpp"

namespace cooperrisk::eval {

/// Order in which matched detections are accumulated into the precision/recall curve.
enum class ScoreOrder { kGlobal, kPerFrame };
constexpr auto enum_names(ScoreOrder) {
  return std::array{std::pair{ScoreOrder::kGlobal, std::string_view("global")},
                    std::pair{ScoreOrder::kPerFrame, std::string_view("per_frame")}};
}

struct ApConfig {
  /// A detection matches a ground-truth box when their BEV IoU is >= this, in (0, 1].
  double iou_threshold = 0.5;
  ScoreOrder score_order = ScoreOrder::kGlobal;

  template <class V>
  void visit_config(V& v) {
    v("iou_threshold", iou_threshold, "BEV IoU for a true positive, in (0, 1]");
    v("score_order", score_order,
      "global (sort all detections by score) or per_frame (OpenCOOD's order)");
  }
};

/// One frame of one evaluated sensor (or fused view).
struct ApFrame {
  /// Uses box and score (class, velocity ignored).
  std::vector<msg::Detection> detections;
  std::vector<msg::Box3> ground_truth;
  /// Optional "don't care" boxes (see above); empty = exactly REFERENCE section 4.
  std::vector<msg::Box3> ignored;
};

/// One accumulated detection, in accumulation order.
struct ApPoint {
  double score = 0.0;
  bool true_positive = false;
  double precision = 0.0;
  double recall = 0.0;
};

struct ApResult {
  /// Average precision in [0, 1]; nullopt when there is no ground truth (undefined).
  std::optional<double> ap;
  std::size_t ground_truth = 0;
  std::size_t true_positives = 0;
  std::size_t false_positives = 0;
  /// Detections dropped because they overlap an ignored box.
  std::size_t ignored_detections = 0;
  /// The precision/recall curve, one point per counted detection.
  std::vector<ApPoint> curve;
};

/// AP over `frames` (algorithm above). A detection with a non-finite score is counted
/// as a false positive with the lowest rank. Throws std::invalid_argument when
/// config.iou_threshold is not in (0, 1] (a configuration error).
[[nodiscard]] ApResult average_precision(std::span<const ApFrame> frames,
                                         const ApConfig& config = {});

/// VOC2010 all-point interpolated AP of a precision/recall curve (recall
/// non-decreasing, same length as precision): sum over recall steps of the step times
/// the highest precision at that recall or beyond. 0 for an empty curve.
[[nodiscard]] double voc_all_point_ap(std::span<const double> recall,
                                      std::span<const double> precision);

}  // namespace cooperrisk::eval
