#include "cooperrisk/eval/average_precision.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "cooperrisk/geometry/bev_iou.hpp"

namespace cooperrisk::eval {
namespace {

// A detection after matching, before accumulation.
struct Outcome {
  double score = 0.0;  // NaN/inf scores mapped to -inf: ranked last
  std::size_t frame = 0;
  std::size_t rank = 0;  // position in its frame's score order
  bool true_positive = false;
};

double rank_score(float score) {
  return std::isfinite(score) ? static_cast<double>(score)
                              : -std::numeric_limits<double>::infinity();
}

// Greedy one-to-one matching of one frame; appends the counted detections to `out`.
void match_frame(const ApFrame& frame, std::size_t frame_index, double threshold,
                 std::vector<Outcome>& out, std::size_t& ignored) {
  std::vector<std::size_t> order(frame.detections.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return rank_score(frame.detections[a].score) > rank_score(frame.detections[b].score);
  });
  std::vector<bool> matched(frame.ground_truth.size(), false);
  std::size_t rank = 0;
  for (const std::size_t d : order) {
    const msg::Box3& box = frame.detections[d].box;
    double best = -1.0;
    std::size_t best_gt = 0;
    for (std::size_t g = 0; g < frame.ground_truth.size(); ++g) {
      if (matched[g]) continue;
      const double iou = geometry::bev_iou(box, frame.ground_truth[g]);
      if (iou > best) {
        best = iou;
        best_gt = g;
      }
    }
    const bool tp = best >= threshold;
    if (tp) {
      matched[best_gt] = true;
    } else if (std::any_of(frame.ignored.begin(), frame.ignored.end(), [&](const msg::Box3& i) {
                 return geometry::bev_iou(box, i) >= threshold;
               })) {
      ++ignored;
      continue;
    }
    out.push_back({rank_score(frame.detections[d].score), frame_index, rank++, tp});
  }
}

}  // namespace

ApResult average_precision(std::span<const ApFrame> frames, const ApConfig& config) {
  if (!(config.iou_threshold > 0.0 && config.iou_threshold <= 1.0)) {
    throw std::invalid_argument("ap config: iou_threshold = " +
                                std::to_string(config.iou_threshold) + ", expected in (0, 1]");
  }
  ApResult result;
  std::vector<Outcome> outcomes;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    result.ground_truth += frames[f].ground_truth.size();
    match_frame(frames[f], f, config.iou_threshold, outcomes, result.ignored_detections);
  }
  // Outcomes are already in per-frame order; the global order re-sorts them by score,
  // ties kept in that order.
  if (config.score_order == ScoreOrder::kGlobal) {
    std::stable_sort(outcomes.begin(), outcomes.end(),
                     [](const Outcome& a, const Outcome& b) { return a.score > b.score; });
  }
  std::vector<double> recall;
  std::vector<double> precision;
  recall.reserve(outcomes.size());
  precision.reserve(outcomes.size());
  result.curve.reserve(outcomes.size());
  for (const Outcome& o : outcomes) {
    (o.true_positive ? result.true_positives : result.false_positives) += 1;
    const double tp = static_cast<double>(result.true_positives);
    const double p = tp / static_cast<double>(result.true_positives + result.false_positives);
    const double r = result.ground_truth == 0 ? 0.0 : tp / static_cast<double>(result.ground_truth);
    precision.push_back(p);
    recall.push_back(r);
    result.curve.push_back({o.score, o.true_positive, p, r});
  }
  if (result.ground_truth > 0) result.ap = voc_all_point_ap(recall, precision);
  return result;
}

double voc_all_point_ap(std::span<const double> recall, std::span<const double> precision) {
  const std::size_t n = std::min(recall.size(), precision.size());
  // Envelope from the right: the best precision at this recall or any higher one.
  std::vector<double> envelope(n);
  double best = 0.0;
  for (std::size_t i = n; i-- > 0;) {
    best = std::max(best, precision[i]);
    envelope[i] = best;
  }
  double ap = 0.0;
  double previous_recall = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (recall[i] > previous_recall) {
      ap += (recall[i] - previous_recall) * envelope[i];
      previous_recall = recall[i];
    }
  }
  return ap;
}

}  // namespace cooperrisk::eval
