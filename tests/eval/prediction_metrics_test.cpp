// Prediction metrics: hand-computed cases, EPA against a brute-force best matching, TOR
// on hand-built overlapping / non-overlapping pairs, joint vs marginal modes.
#include "cooperrisk/eval/prediction_metrics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <random>
#include <stdexcept>
#include <vector>

namespace cooperrisk::eval {
namespace {

constexpr int kSteps = 6;
constexpr double kPeriod = 0.5;

// A mode moving from (x0, y0) at (vx, vy), heading along +x.
msg::PredictedMode straight_mode(double weight, double x0, double y0, double vx, double vy) {
  msg::PredictedMode m;
  m.weight = weight;
  for (int k = 1; k <= kSteps; ++k) {
    const double t = k * kPeriod;
    m.steps.push_back({t, x0 + vx * t, y0 + vy * t, 0.5, 0.5, 0.0, std::atan2(vy, vx), 0.0});
  }
  return m;
}

GroundTruthFuture truth_line(std::uint32_t id, double x0, double y0, double vx, double vy) {
  GroundTruthFuture g;
  g.object_id = id;
  g.box = {x0, y0, 0.75, 4.0, 2.0, 1.5, 0.0};
  for (int k = 1; k <= kSteps; ++k) {
    const double t = k * kPeriod;
    g.steps.push_back({t, x0 + vx * t, y0 + vy * t, 0.0, true});
  }
  return g;
}

msg::TrackedObject track_at(std::uint32_t id, double x, double y, double length = 4.0,
                            double width = 2.0) {
  msg::TrackedObject t;
  t.track_id = id;
  t.box = {x, y, 0.75, length, width, 1.5, 0.0};
  return t;
}

msg::ObjectPrediction prediction(std::uint32_t id, std::vector<msg::PredictedMode> modes) {
  msg::ObjectPrediction p;
  p.track_id = id;
  p.modes = std::move(modes);
  return p;
}

TEST(DisplacementErrors, HandComputedConstantOffsets) {
  // Truth at rest at the origin. Mode A (weight 0.6) is 1 m off at every step: ADE 1,
  // FDE 1. Mode B (0.4) starts on the truth and drifts 0.5 m/s along y: distances
  // 0.25, 0.5, ..., 1.5: ADE = 0.25 * 21 / 6 = 0.875, FDE = 1.5.
  const GroundTruthFuture g = truth_line(1, 0, 0, 0, 0);
  const auto p = prediction(1, {straight_mode(0.6, 0, 1, 0, 0), straight_mode(0.4, 0, 0, 0, 0.5)});
  const auto e = displacement_errors(p, g, 6);
  ASSERT_TRUE(e);
  EXPECT_DOUBLE_EQ(*e->min_ade_m, 0.875);  // mode B
  EXPECT_DOUBLE_EQ(*e->min_fde_m, 1.0);    // mode A: the minima are independent
  EXPECT_DOUBLE_EQ(*e->ade_top1_m, 1.0);   // K = 1: mode A, the heavier one
  EXPECT_DOUBLE_EQ(*e->fde_top1_m, 1.0);
  const auto k1 = displacement_errors(p, g, 1);
  EXPECT_DOUBLE_EQ(*k1->min_ade_m, 1.0);
}

TEST(DisplacementErrors, OnlyTheTopKModesCount) {
  const GroundTruthFuture g = truth_line(1, 0, 0, 0, 0);
  std::vector<msg::PredictedMode> modes;
  for (int j = 0; j < 6; ++j) modes.push_back(straight_mode(0.15, 0, 3, 0, 0));
  modes.push_back(straight_mode(0.1, 0, 0, 0, 0));  // perfect, but the 7th by weight
  const auto e = displacement_errors(prediction(1, modes), g, 6);
  EXPECT_DOUBLE_EQ(*e->min_ade_m, 3.0);
  EXPECT_DOUBLE_EQ(*displacement_errors(prediction(1, modes), g, 7)->min_ade_m, 0.0);
  EXPECT_EQ(top_modes(prediction(1, modes), 2), (std::vector<std::size_t>{0, 1}));
}

TEST(DisplacementErrors, InvalidStepsAreSkippedAndTheLastDecidesFde) {
  GroundTruthFuture g = truth_line(1, 0, 0, 0, 0);
  const auto p = prediction(1, {straight_mode(1.0, 0, 0, 0, 0.5)});
  g.steps[0].valid = false;  // 0.25 m off at step 0 no longer counts
  EXPECT_DOUBLE_EQ(*displacement_errors(p, g, 6)->min_ade_m, 0.25 * 20 / 5);
  g.steps.back().valid = false;
  const auto e = displacement_errors(p, g, 6);
  EXPECT_FALSE(e->min_fde_m);
  EXPECT_DOUBLE_EQ(*e->min_ade_m, 0.25 * 14 / 4);
}

TEST(DisplacementErrors, ShortOrOffGridModesAreMalformed) {
  const GroundTruthFuture g = truth_line(1, 0, 0, 0, 0);
  auto short_mode = straight_mode(1.0, 0, 0, 0, 0);
  short_mode.steps.pop_back();
  EXPECT_FALSE(displacement_errors(prediction(1, {short_mode}), g, 6));
  auto shifted = straight_mode(1.0, 0, 0, 0, 0);
  for (auto& s : shifted.steps) s.t_s += 0.1;
  EXPECT_FALSE(displacement_errors(prediction(1, {shifted}), g, 6));
  EXPECT_FALSE(displacement_errors(prediction(1, {}), g, 6));
}

TEST(EpaCounts, FormulaAndClampAtZero) {
  EpaCounts c{3, 5, 4, 4};  // (3 - 0.5 * 1) / 4
  EXPECT_DOUBLE_EQ(*c.value(0.5), 0.625);
  EpaCounts bad{0, 10, 0, 2};
  EXPECT_DOUBLE_EQ(*bad.value(0.5), 0.0);
  EXPECT_FALSE((EpaCounts{0, 3, 0, 0}.value(0.5)));
  c.add(bad);  // summed first: (3 - 0.5 * 11) / 6 < 0
  EXPECT_EQ(c.predicted, 15U);
  EXPECT_EQ(c.ground_truth, 6U);
  EXPECT_DOUBLE_EQ(*c.value(0.5), 0.0);
  EXPECT_DOUBLE_EQ(*c.value(0.0), 0.5);
}

TEST(PredictionMetrics, HandComputedFrame) {
  // Three ground-truth agents, three predictions:
  //  * 1 at (0, 0): exact -> ADE 0, FDE 0, hit.
  //  * 2 at (20, 0): 3 m off laterally at every step -> ADE 3, FDE 3, miss.
  //  * 9 at (50, 0), current position 1.5 m from truth 3 at (51.5, 0): matched (< 2 m);
  //    its future is exact for truth 3 -> hit.
  //  * a fourth prediction (id 7) at (80, 0) matches nothing: a false positive.
  const std::vector<GroundTruthFuture> truth = {
      truth_line(1, 0, 0, 10, 0), truth_line(2, 20, 0, 10, 0), truth_line(3, 51.5, 0, 10, 0)};
  msg::PredictionSet set;
  set.objects = {prediction(1, {straight_mode(1.0, 0, 0, 10, 0)}),
                 prediction(2, {straight_mode(1.0, 20, 3, 10, 0)}),
                 prediction(9, {straight_mode(1.0, 51.5, 0, 10, 0)}),
                 prediction(7, {straight_mode(1.0, 80, 0, 10, 0)})};
  const std::vector<msg::TrackedObject> tracks = {track_at(1, 0, 0), track_at(2, 20, 0),
                                                  track_at(9, 50, 0), track_at(7, 80, 0)};
  PredictionMetricsAccumulator acc;
  acc.add(set, tracks, truth);
  const PredictionMetrics m = acc.result();
  EXPECT_EQ(m.frames, 1U);
  EXPECT_EQ(m.predicted_agents, 4U);
  EXPECT_EQ(m.matched_agents, 3U);
  EXPECT_DOUBLE_EQ(*m.min_ade_m, 1.0);
  EXPECT_DOUBLE_EQ(*m.min_fde_m, 1.0);
  EXPECT_DOUBLE_EQ(*m.miss_rate, 1.0 / 3.0);
  EXPECT_EQ(m.epa_counts.hits, 2U);
  EXPECT_DOUBLE_EQ(*m.epa, (2 - 0.5 * 1) / 3.0);
  // No two boxes ever meet (all move at 10 m/s, >= 20 m apart or 3 m aside a 2 m width).
  EXPECT_EQ(m.overlap_pairs, 6U);
  EXPECT_DOUBLE_EQ(*m.tor, 0.0);
}

TEST(PredictionMetrics, PredictionWithoutTrackIsMalformedAndEmptyIsUndefined) {
  PredictionMetricsAccumulator acc;
  EXPECT_FALSE(acc.result().min_ade_m);
  EXPECT_FALSE(acc.result().epa);
  EXPECT_FALSE(acc.result().tor);
  msg::PredictionSet set;
  set.objects = {prediction(4, {straight_mode(1.0, 0, 0, 0, 0)})};
  const std::vector<GroundTruthFuture> truth = {truth_line(4, 0, 0, 0, 0)};
  acc.add(set, {}, truth);
  EXPECT_EQ(acc.result().malformed_predictions, 1U);
  EXPECT_EQ(acc.result().predicted_agents, 0U);
  EXPECT_DOUBLE_EQ(*acc.result().epa, 0.0);  // one GT agent, no hit
}

TEST(PredictionMetrics, BadConfigThrows) {
  EXPECT_THROW(PredictionMetricsAccumulator({0, 2.0, 2.0, 0.5}), std::invalid_argument);
  EXPECT_THROW(PredictionMetricsAccumulator({6, 0.0, 2.0, 0.5}), std::invalid_argument);
  EXPECT_THROW(PredictionMetricsAccumulator({6, 2.0, -1.0, 0.5}), std::invalid_argument);
  EXPECT_THROW(PredictionMetricsAccumulator({6, 2.0, 2.0, -0.5}), std::invalid_argument);
}

// Brute force: the best matching over every injective map of predictions to truths (or
// none), most pairs first, then least total distance; hits counted on it.
std::size_t brute_force_hits(const std::vector<msg::TrackedObject>& tracks,
                             const std::vector<GroundTruthFuture>& truth,
                             const msg::PredictionSet& set, std::size_t* best_pairs) {
  const std::size_t n = tracks.size();
  const std::size_t m = truth.size();
  std::vector<int> assign(n, -1);
  std::size_t best_count = 0;
  double best_cost = 0.0;
  std::size_t best_hits = 0;
  const auto evaluate = [&] {
    std::size_t count = 0;
    std::size_t hits = 0;
    double cost = 0.0;
    for (std::size_t r = 0; r < n; ++r) {
      if (assign[r] < 0) continue;
      const GroundTruthFuture& g = truth[static_cast<std::size_t>(assign[r])];
      ++count;
      cost += std::hypot(tracks[r].box.x_m - g.box.x_m, tracks[r].box.y_m - g.box.y_m);
      hits += *displacement_errors(set.objects[r], g, 6)->min_fde_m <= 2.0 ? 1 : 0;
    }
    if (count > best_count || (count == best_count && cost < best_cost - 1e-9)) {
      best_count = count;
      best_cost = cost;
      best_hits = hits;
    }
  };
  std::vector<bool> used(m, false);
  const auto recurse = [&](auto&& self, std::size_t r) -> void {
    if (r == n) {
      evaluate();
      return;
    }
    assign[r] = -1;
    self(self, r + 1);
    for (std::size_t c = 0; c < m; ++c) {
      if (used[c]) continue;
      const double d =
          std::hypot(tracks[r].box.x_m - truth[c].box.x_m, tracks[r].box.y_m - truth[c].box.y_m);
      if (d > 2.0) continue;
      used[c] = true;
      assign[r] = static_cast<int>(c);
      self(self, r + 1);
      used[c] = false;
      assign[r] = -1;
    }
  };
  recurse(recurse, 0);
  *best_pairs = best_count;
  return best_hits;
}

TEST(PredictionMetrics, EpaMatchesBruteForceOnRandomSmallScenes) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(0.0, 4.0);
  std::uniform_real_distribution<double> vel(-3.0, 3.0);
  std::uniform_int_distribution<int> count(0, 5);
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<GroundTruthFuture> truth;
    for (int c = count(rng); c > 0; --c) {
      truth.push_back(truth_line(static_cast<std::uint32_t>(truth.size()), pos(rng), pos(rng),
                                 vel(rng), vel(rng)));
    }
    msg::PredictionSet set;
    std::vector<msg::TrackedObject> tracks;
    for (int r = count(rng); r > 0; --r) {
      const auto id = static_cast<std::uint32_t>(100 + tracks.size());
      const double x = pos(rng);
      const double y = pos(rng);
      tracks.push_back(track_at(id, x, y));
      set.objects.push_back(prediction(id, {straight_mode(0.7, x, y, vel(rng), vel(rng)),
                                            straight_mode(0.3, x, y, vel(rng), vel(rng))}));
    }
    PredictionMetricsAccumulator acc;
    acc.add(set, tracks, truth);
    const PredictionMetrics m = acc.result();
    std::size_t pairs = 0;
    const std::size_t hits = brute_force_hits(tracks, truth, set, &pairs);
    ASSERT_EQ(m.matched_agents, pairs) << "trial " << trial;
    // Equal-cost optimal matchings can differ in hits; the random positions make ties
    // practically impossible, so the hits agree too.
    ASSERT_EQ(m.epa_counts.hits, hits) << "trial " << trial;
    if (!truth.empty()) {
      const double expected = std::max(
          0.0, (static_cast<double>(hits) - 0.5 * static_cast<double>(tracks.size() - pairs)) /
                   static_cast<double>(truth.size()));
      ASSERT_NEAR(*m.epa, expected, 1e-12) << "trial " << trial;
    }
  }
}

TEST(TrajectoryOverlap, HeadOnPairOverlapsNeighbouringLanesDoNot) {
  // Two cars 30 m apart driving at each other at 10 m/s each meet at t = 1.5 s.
  const auto a = prediction(1, {straight_mode(1.0, 0, 0, 10, 0)});
  const auto b = prediction(2, {straight_mode(1.0, 30, 0, -10, 0)});
  const msg::Box3 car{0, 0, 0.75, 4.0, 2.0, 1.5, 0.0};
  EXPECT_DOUBLE_EQ(overlap_probability(a, car, b, car, false), 1.0);
  // Side by side, 2.5 m apart with 2 m widths: never touching.
  const auto c = prediction(3, {straight_mode(1.0, 0, 2.5, 10, 0)});
  EXPECT_DOUBLE_EQ(overlap_probability(a, car, c, car, false), 0.0);
  // Exactly touching (2 m apart): zero area, not an overlap.
  const auto d = prediction(4, {straight_mode(1.0, 0, 2.0, 10, 0)});
  EXPECT_DOUBLE_EQ(overlap_probability(a, car, d, car, false), 0.0);
  // A wider box for c (3.2 m) reaches into a's lane.
  msg::Box3 wide = car;
  wide.width_m = 3.2;
  EXPECT_DOUBLE_EQ(overlap_probability(a, car, c, wide, false), 1.0);
}

TEST(TrajectoryOverlap, OrientedBoxesMatter) {
  // Two long boxes side by side, 3 m apart: parallel they miss; rotated 90 degrees (the
  // heading of the step is the box yaw) one reaches the other.
  auto a = prediction(1, {straight_mode(1.0, 0, 0, 0, 0)});
  auto b = prediction(2, {straight_mode(1.0, 0, 3, 0, 0)});
  const msg::Box3 bus{0, 0, 1.5, 10.0, 2.5, 3.0, 0.0};
  EXPECT_DOUBLE_EQ(overlap_probability(a, bus, b, bus, false), 0.0);
  for (auto& s : b.modes[0].steps) s.heading_rad = std::numbers::pi / 2;
  EXPECT_DOUBLE_EQ(overlap_probability(a, bus, b, bus, false), 1.0);
}

TEST(TrajectoryOverlap, MarginalWeightsMultiplyJointModesPairUp) {
  // Object a: mode 0 (0.7) goes head-on into b's lane, mode 1 (0.3) turns away (+y).
  // Object b: mode 0 (0.6) straight at a, mode 1 (0.4) turns away (-y).
  // Overlap table: (a0, b0) yes, (a0, b1) no, (a1, b0) no, (a1, b1) no.
  const msg::Box3 car{0, 0, 0.75, 4.0, 2.0, 1.5, 0.0};
  const auto a = prediction(1, {straight_mode(0.7, 0, 0, 10, 0), straight_mode(0.3, 0, 0, 0, 10)});
  const auto b =
      prediction(2, {straight_mode(0.6, 30, 0, -10, 0), straight_mode(0.4, 30, 0, 0, -10)});
  EXPECT_DOUBLE_EQ(overlap_probability(a, car, b, car, false), 0.7 * 0.6);
  // Joint: hypothesis 0 (weight 0.7 on a) has both straight, hypothesis 1 both turning.
  EXPECT_DOUBLE_EQ(overlap_probability(a, car, b, car, true), 0.7);
  // Joint modes rule out the conflicting combination when hypothesis 0 pairs a straight
  // with b turning away: P = 0, where the marginal reading still gives 0.7 * 0.3.
  const auto b_swapped =
      prediction(2, {straight_mode(0.7, 30, 0, 0, -10), straight_mode(0.3, 30, 0, -10, 0)});
  EXPECT_DOUBLE_EQ(overlap_probability(a, car, b_swapped, car, true), 0.0);
  EXPECT_DOUBLE_EQ(overlap_probability(a, car, b_swapped, car, false), 0.7 * 0.3);
}

TEST(TrajectoryOverlap, WeightsAreNormalisedPerObject) {
  const msg::Box3 car{0, 0, 0.75, 4.0, 2.0, 1.5, 0.0};
  const auto a = prediction(1, {straight_mode(2.0, 0, 0, 10, 0), straight_mode(2.0, 0, 0, 0, 10)});
  const auto b = prediction(2, {straight_mode(0.0, 30, 0, -10, 0)});  // sum 0: uniform
  EXPECT_DOUBLE_EQ(overlap_probability(a, car, b, car, false), 0.5);
}

TEST(TrajectoryOverlap, FrameSumCountsEveryPairAndMatchesPairwise) {
  // Three objects: 1 and 2 head-on (P = 1), 3 far away (P = 0 with both): TOR = 1/3.
  msg::PredictionSet set;
  set.objects = {prediction(1, {straight_mode(1.0, 0, 0, 10, 0)}),
                 prediction(2, {straight_mode(1.0, 30, 0, -10, 0)}),
                 prediction(3, {straight_mode(1.0, 0, 100, 10, 0)})};
  const std::vector<msg::TrackedObject> tracks = {track_at(1, 0, 0), track_at(2, 30, 0),
                                                  track_at(3, 0, 100)};
  const OverlapSum s = trajectory_overlap(set, tracks);
  EXPECT_EQ(s.pairs, 3U);
  EXPECT_DOUBLE_EQ(s.probability_sum, 1.0);
  PredictionMetricsAccumulator acc;
  acc.add(set, tracks, {});
  EXPECT_DOUBLE_EQ(*acc.result().tor, 1.0 / 3.0);
}

TEST(TrajectoryOverlap, BoundsPrefilterAgreesWithPairwiseOnRandomScenes) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> pos(-30.0, 30.0);
  std::uniform_real_distribution<double> vel(-8.0, 8.0);
  for (int trial = 0; trial < 50; ++trial) {
    msg::PredictionSet set;
    set.joint_modes = trial % 2 == 1;
    std::vector<msg::TrackedObject> tracks;
    for (std::uint32_t id = 0; id < 8; ++id) {
      const double x = pos(rng);
      const double y = pos(rng);
      tracks.push_back(track_at(id, x, y));
      set.objects.push_back(prediction(id, {straight_mode(0.5, x, y, vel(rng), vel(rng)),
                                            straight_mode(0.5, x, y, vel(rng), vel(rng))}));
    }
    double expected = 0.0;
    for (std::size_t i = 0; i < 8; ++i) {
      for (std::size_t k = i + 1; k < 8; ++k) {
        expected += overlap_probability(set.objects[i], tracks[i].box, set.objects[k],
                                        tracks[k].box, set.joint_modes);
      }
    }
    const OverlapSum s = trajectory_overlap(set, tracks);
    ASSERT_EQ(s.pairs, 28U);
    ASSERT_NEAR(s.probability_sum, expected, 1e-12) << "trial " << trial;
  }
}

TEST(PredictionMetrics, MergeEqualsOneAccumulator) {
  msg::PredictionSet set;
  set.objects = {prediction(1, {straight_mode(1.0, 0, 0, 10, 0)}),
                 prediction(2, {straight_mode(1.0, 30, 0, -10, 0)})};
  const std::vector<msg::TrackedObject> tracks = {track_at(1, 0, 0), track_at(2, 30, 0)};
  const std::vector<GroundTruthFuture> truth = {truth_line(1, 0, 0, 9, 0),
                                                truth_line(2, 30, 0, -10, 1)};
  PredictionMetricsAccumulator one;
  PredictionMetricsAccumulator a;
  PredictionMetricsAccumulator b;
  one.add(set, tracks, truth);
  one.add(set, tracks, truth);
  a.add(set, tracks, truth);
  b.add(set, tracks, truth);
  a.merge(b);
  const PredictionMetrics x = one.result();
  const PredictionMetrics y = a.result();
  EXPECT_EQ(x.frames, y.frames);
  EXPECT_DOUBLE_EQ(*x.min_ade_m, *y.min_ade_m);
  EXPECT_DOUBLE_EQ(*x.min_fde_k1_m, *y.min_fde_k1_m);
  EXPECT_DOUBLE_EQ(*x.epa, *y.epa);
  EXPECT_DOUBLE_EQ(*x.tor, *y.tor);
}

}  // namespace
}  // namespace cooperrisk::eval
