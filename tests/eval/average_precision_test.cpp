#include "cooperrisk/eval/average_precision.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <stdexcept>
#include <vector>

#include "cooperrisk/core/config.hpp"

namespace cooperrisk::eval {
namespace {

msg::Box3 car(double x, double y) { return {x, y, 0.75, 4.0, 2.0, 1.5, 0.0}; }

msg::Detection det(const msg::Box3& box, float score) {
  msg::Detection d;
  d.object_class = msg::ObjectClass::kCar;
  d.score = score;
  d.box = box;
  return d;
}

// Frame A: GT at x = 0 and x = 20; a hit on the first (0.9) and a miss far away (0.6).
// Frame B: GT at x = 0; a hit (0.8) and a duplicate on the same box (0.7).
std::vector<ApFrame> three_gt_four_detections() {
  ApFrame a;
  a.ground_truth = {car(0.0, 0.0), car(20.0, 0.0)};
  a.detections = {det(car(50.0, 0.0), 0.6F), det(car(0.2, 0.1), 0.9F)};
  ApFrame b;
  b.ground_truth = {car(0.0, 0.0)};
  b.detections = {det(car(-0.3, 0.0), 0.7F), det(car(0.1, 0.0), 0.8F)};
  return {a, b};
}

TEST(AveragePrecisionTest, ThreeGroundTruthFourDetectionsByHand) {
  const auto frames = three_gt_four_detections();
  const ApResult r = average_precision(frames);
  // Global order 0.9 TP, 0.8 TP, 0.7 FP, 0.6 FP: precision 1, 1, 2/3, 1/2; recall 1/3,
  // 2/3, 2/3, 2/3. AP = 1/3 * 1 + 1/3 * 1 = 2/3.
  ASSERT_TRUE(r.ap.has_value());
  EXPECT_NEAR(*r.ap, 2.0 / 3.0, 1e-12);
  EXPECT_EQ(r.ground_truth, 3U);
  EXPECT_EQ(r.true_positives, 2U);
  EXPECT_EQ(r.false_positives, 2U);
  ASSERT_EQ(r.curve.size(), 4U);
  const double scores[] = {0.9, 0.8, 0.7, 0.6};
  const bool tps[] = {true, true, false, false};
  const double precision[] = {1.0, 1.0, 2.0 / 3.0, 0.5};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(r.curve[i].score, scores[i], 1e-6);
    EXPECT_EQ(r.curve[i].true_positive, tps[i]);
    EXPECT_NEAR(r.curve[i].precision, precision[i], 1e-12);
  }
}

TEST(AveragePrecisionTest, PerFrameOrderUnderReportsOnACraftedCase) {
  const auto frames = three_gt_four_detections();
  ApConfig per_frame;
  per_frame.score_order = ScoreOrder::kPerFrame;
  const ApResult r = average_precision(frames, per_frame);
  // Frame order 0.9 TP, 0.6 FP, 0.8 TP, 0.7 FP: precision 1, 1/2, 2/3, 1/2; recall 1/3,
  // 1/3, 2/3, 2/3. Envelope 1, 2/3, 2/3, 1/2: AP = 1/3 * 1 + 1/3 * 2/3 = 5/9 < 2/3.
  ASSERT_TRUE(r.ap.has_value());
  EXPECT_NEAR(*r.ap, 5.0 / 9.0, 1e-12);
  EXPECT_LT(*r.ap, *average_precision(frames).ap);
  // Same matches, only the accumulation order differs.
  EXPECT_EQ(r.true_positives, 2U);
  EXPECT_EQ(r.false_positives, 2U);
}

TEST(AveragePrecisionTest, GreedyMatchingGivesTheBoxToTheHigherScore) {
  ApFrame f;
  f.ground_truth = {car(0.0, 0.0)};
  // The 0.4 detection overlaps better (IoU 1) but the 0.9 one (IoU 0.6) is matched
  // first; the better-fitting one becomes the false positive.
  f.detections = {det(car(0.0, 0.0), 0.4F), det(car(1.0, 0.0), 0.9F)};
  const ApResult r = average_precision(std::vector<ApFrame>{f});
  ASSERT_EQ(r.curve.size(), 2U);
  EXPECT_TRUE(r.curve[0].true_positive);
  EXPECT_NEAR(r.curve[0].score, 0.9, 1e-6);
  EXPECT_FALSE(r.curve[1].true_positive);
  EXPECT_NEAR(*r.ap, 1.0, 1e-12);
}

TEST(AveragePrecisionTest, ThresholdIsInclusiveAndIouBased) {
  // 4 x 2 boxes shifted along x by s: IoU = (4 - s) / (4 + s). s = 4/3 -> 0.5 (not
  // exactly representable, so test just inside and just outside).
  ApFrame inside;
  inside.ground_truth = {car(0.0, 0.0)};
  inside.detections = {det(car(1.3, 0.0), 0.5F)};  // IoU 2.7 / 5.3 = 0.509
  EXPECT_NEAR(*average_precision(std::vector<ApFrame>{inside}).ap, 1.0, 1e-12);
  ApFrame outside = inside;
  outside.detections = {det(car(1.4, 0.0), 0.5F)};  // IoU 2.6 / 5.4 = 0.481
  EXPECT_NEAR(*average_precision(std::vector<ApFrame>{outside}).ap, 0.0, 1e-12);
  ApConfig loose;
  loose.iou_threshold = 0.3;
  EXPECT_NEAR(*average_precision(std::vector<ApFrame>{outside}, loose).ap, 1.0, 1e-12);
}

TEST(AveragePrecisionTest, DetectionsNeverMatchAnotherFramesGroundTruth) {
  ApFrame with_gt;
  with_gt.ground_truth = {car(0.0, 0.0)};
  ApFrame with_det;
  with_det.detections = {det(car(0.0, 0.0), 0.9F)};
  const ApResult r = average_precision(std::vector<ApFrame>{with_gt, with_det});
  EXPECT_EQ(r.true_positives, 0U);
  EXPECT_EQ(r.false_positives, 1U);
  EXPECT_NEAR(*r.ap, 0.0, 1e-12);
}

TEST(AveragePrecisionTest, EdgeCases) {
  // No ground truth: undefined.
  ApFrame only_det;
  only_det.detections = {det(car(0.0, 0.0), 0.9F)};
  EXPECT_FALSE(average_precision(std::vector<ApFrame>{only_det}).ap.has_value());
  EXPECT_FALSE(average_precision(std::vector<ApFrame>{}).ap.has_value());
  // Ground truth, no detections: 0.
  ApFrame only_gt;
  only_gt.ground_truth = {car(0.0, 0.0)};
  EXPECT_NEAR(*average_precision(std::vector<ApFrame>{only_gt}).ap, 0.0, 1e-12);
  // A NaN score ranks last.
  ApFrame f;
  f.ground_truth = {car(0.0, 0.0), car(10.0, 0.0)};
  f.detections = {det(car(0.0, 0.0), std::numeric_limits<float>::quiet_NaN()),
                  det(car(30.0, 0.0), 0.1F), det(car(10.0, 0.0), 0.2F)};
  const ApResult r = average_precision(std::vector<ApFrame>{f});
  ASSERT_EQ(r.curve.size(), 3U);
  EXPECT_TRUE(r.curve[2].true_positive);
  // 0.2 TP (p 1, r 1/2), 0.1 FP, NaN TP (p 2/3, r 1): 1/2 + 1/2 * 2/3.
  EXPECT_NEAR(*r.ap, 0.5 + 1.0 / 3.0, 1e-12);
  ApConfig bad;
  bad.iou_threshold = 0.0;
  EXPECT_THROW((void)average_precision(std::vector<ApFrame>{f}, bad), std::invalid_argument);
}

TEST(AveragePrecisionTest, IgnoredBoxesDropDetectionsWithoutCountingThem) {
  ApFrame f;
  f.ground_truth = {car(0.0, 0.0)};
  f.ignored = {car(20.0, 0.0)};
  f.detections = {det(car(20.0, 0.0), 0.95F), det(car(0.0, 0.0), 0.9F), det(car(40.0, 0.0), 0.8F)};
  const ApResult r = average_precision(std::vector<ApFrame>{f});
  EXPECT_EQ(r.ignored_detections, 1U);
  EXPECT_EQ(r.true_positives, 1U);
  EXPECT_EQ(r.false_positives, 1U);
  EXPECT_EQ(r.ground_truth, 1U);  // ignored boxes are not ground truth
  EXPECT_NEAR(*r.ap, 1.0, 1e-12);
}

// Oracle: all-point AP is the sum over true positives of (1 / GT) times the best
// precision at that rank or later.
TEST(AveragePrecisionTest, VocInterpolationMatchesTheTruePositiveSum) {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + static_cast<int>(rng() % 40);
    const int gt = n + static_cast<int>(rng() % 5);
    std::vector<bool> tp(static_cast<std::size_t>(n));
    for (auto&& t : tp) t = (rng() % 3) != 0;
    std::vector<double> recall;
    std::vector<double> precision;
    int tps = 0;
    for (int i = 0; i < n; ++i) {
      tps += tp[static_cast<std::size_t>(i)] ? 1 : 0;
      recall.push_back(static_cast<double>(tps) / gt);
      precision.push_back(static_cast<double>(tps) / (i + 1));
    }
    double oracle = 0.0;
    for (int i = 0; i < n; ++i) {
      if (!tp[static_cast<std::size_t>(i)]) continue;
      oracle += *std::max_element(precision.begin() + i, precision.end()) / gt;
    }
    EXPECT_NEAR(voc_all_point_ap(recall, precision), oracle, 1e-12);
  }
  EXPECT_DOUBLE_EQ(voc_all_point_ap({}, {}), 0.0);
}

TEST(AveragePrecisionTest, ConfigRoundTripsThroughYaml) {
  ApConfig c;
  c.score_order = ScoreOrder::kPerFrame;
  c.iou_threshold = 0.7;
  const ApConfig back = config::load_string<ApConfig>(config::to_yaml(c), "ap.yaml");
  EXPECT_EQ(back.score_order, ScoreOrder::kPerFrame);
  EXPECT_DOUBLE_EQ(back.iou_threshold, 0.7);
}

}  // namespace
}  // namespace cooperrisk::eval
