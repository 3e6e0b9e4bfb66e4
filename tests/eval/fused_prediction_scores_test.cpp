// Ground-truth futures of a planning run's ticks and the prediction metrics of its fused
// view on a hand-built run: the ego and out-of-range objects left out, a vanished object's
// steps invalid, the ego frame's rotation applied, a perfect prediction scoring minADE 0
// and EPA 1, frames whose horizon passes the run's end not scored; the fused view's
// samples (tracks matched to ground-truth futures) at the sample times only.
#include "cooperrisk/eval/fused_prediction_scores.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace cooperrisk::eval {
namespace {

constexpr std::int64_t kTickNs = 100'000'000;

msg::GroundTruthObject object(std::uint32_t id, double x, double y, std::string agent = {}) {
  msg::GroundTruthObject o;
  o.object_id = id;
  o.agent_id = std::move(agent);
  o.object_class = msg::ObjectClass::kCar;
  o.box.x_m = x;
  o.box.y_m = y;
  o.box.length_m = 4.0;
  o.box.width_m = 2.0;
  return o;
}

// 40 ticks at 10 Hz: the ego (cav1) at x = t * 10, object 2 at x = 10 + 5 t, object 3
// 90 m ahead of the ego (out of range), object 4 at (0, 5) until tick 10.
std::vector<msg::GroundTruth> truth() {
  std::vector<msg::GroundTruth> ticks;
  for (int k = 0; k < 40; ++k) {
    msg::GroundTruth g;
    g.stamp_ns = k * kTickNs;
    g.frame = static_cast<std::uint64_t>(k);
    const double t = k * 0.1;
    g.objects.push_back(object(1, 10.0 * t, 0.0, "cav1"));
    g.objects.push_back(object(2, 10.0 + 5.0 * t, 0.0));
    g.objects.push_back(object(3, 10.0 * t + 90.0, 0.0));
    if (k <= 10) g.objects.push_back(object(4, 0.0, 5.0));
    ticks.push_back(g);
  }
  return ticks;
}

TEST(FusedPredictionScoresTest, FuturesOfTheTickInTheEgoFrame) {
  const auto t = truth();
  const auto f = ground_truth_futures(t, 0, "cav1", {}, {});
  ASSERT_EQ(f.size(), 2U);
  EXPECT_EQ(f[0].object_id, 2U);
  EXPECT_EQ(f[1].object_id, 4U);
  ASSERT_EQ(f[0].steps.size(), 6U);
  EXPECT_DOUBLE_EQ(f[0].box.x_m, 10.0);
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_NEAR(f[0].steps[k].t_s, 0.5 * (k + 1), 1e-12);
    EXPECT_NEAR(f[0].steps[k].x_m, 10.0 + 2.5 * (k + 1), 1e-9);
    EXPECT_TRUE(f[0].steps[k].valid);
  }
  // Object 4 is gone after tick 10 (1.0 s): steps from 1.5 s on are invalid.
  EXPECT_TRUE(f[1].steps[0].valid);
  EXPECT_TRUE(f[1].steps[1].valid);
  for (std::size_t k = 2; k < 6; ++k) EXPECT_FALSE(f[1].steps[k].valid) << k;
}

TEST(FusedPredictionScoresTest, RotatedEgoFrameAndHorizonPastTheEnd) {
  const auto t = truth();
  msg::Pose3 pose;
  pose.yaw_rad = std::numbers::pi / 2;  // x forward = world +y
  const auto f = ground_truth_futures(t, 0, "cav1", pose, {});
  // Object 2 (10, 0) is 10 m to the right: y = -10; object 4 (0, 5) 5 m ahead.
  ASSERT_EQ(f.size(), 2U);
  EXPECT_NEAR(f[0].box.x_m, 0.0, 1e-9);
  EXPECT_NEAR(f[0].box.y_m, -10.0, 1e-9);
  EXPECT_NEAR(f[0].box.yaw_rad, -std::numbers::pi / 2, 1e-9);
  EXPECT_NEAR(f[1].box.x_m, 5.0, 1e-9);
  // At tick 35 the futures past 3.9 s do not exist.
  const auto late = ground_truth_futures(t, 35, "cav1", {}, {});
  ASSERT_FALSE(late.empty());
  EXPECT_FALSE(late[0].steps.back().valid);
  EXPECT_TRUE(ground_truth_futures(t, 40, "cav1", {}, {}).empty());
}

TEST(FusedPredictionScoresTest, PerfectPredictionOfTheFusedTrack) {
  PlanningResult r;
  r.truth = truth();
  for (const std::int64_t stamp : {std::int64_t{0}, 20 * kTickNs}) {
    const std::size_t tick = static_cast<std::size_t>(stamp / kTickNs);
    const msg::Pose3 ego_pose{10.0 * tick * 0.1, 0.0, 0.0, 0.0, 0.0, 0.0};
    ViewRecord v;
    v.truth = r.truth[tick];
    msg::FusedObjects& view = v.objects["cav1"];
    view.ego_id = "cav1";
    view.stamp_ns = stamp;
    view.ego_pose = ego_pose;
    msg::TrackedObject track;
    track.track_id = 7;
    track.box = r.truth[tick].objects[1].box;
    track.box.x_m -= ego_pose.x_m;
    view.objects.push_back(track);
    r.pipeline.ticks["fusion"].push_back(v);
    // The prediction: object 2's true future in the ego frame.
    msg::PredictionSet set;
    set.ego_id = "cav1";
    set.stamp_ns = stamp;
    set.ego_pose = ego_pose;
    msg::ObjectPrediction p;
    p.track_id = 7;
    msg::PredictedMode mode;
    mode.weight = 1.0;
    const std::vector<GroundTruthFuture> future =
        ground_truth_futures(r.truth, tick, "cav1", ego_pose, {});
    for (const FuturePoint& s : future[0].steps) {
      mode.steps.push_back({s.t_s, s.x_m, s.y_m, 0.5, 0.5, 0.0, s.heading_rad, 5.0});
    }
    p.modes.push_back(mode);
    set.objects.push_back(p);
    r.predictions_by_ego["cav1"].push_back(set);
  }
  const PredictionMetrics m = score_fused_predictions(r);
  EXPECT_EQ(m.frames, 1U);  // the frame at 2.0 s: its horizon ends after the run (3.9 s)
  EXPECT_EQ(m.matched_agents, 1U);
  ASSERT_TRUE(m.min_ade_m.has_value()) << m.malformed_predictions;
  ASSERT_TRUE(m.min_fde_m.has_value());
  ASSERT_TRUE(m.epa.has_value()) << m.epa_counts.ground_truth;
  EXPECT_NEAR(*m.min_ade_m, 0.0, 1e-9);
  EXPECT_NEAR(*m.min_fde_m, 0.0, 1e-9);
  // Ground truth with a full future: object 2 only (object 4 vanishes), a hit: EPA 1.
  EXPECT_EQ(m.epa_counts.ground_truth, 1U);
  EXPECT_DOUBLE_EQ(*m.epa, 1.0);
}

// The fused view of every tick (ego cav1 at its true pose): a track on object 2, 0.5 m
// off (noise), one on object 4 (whose future leaves the data), a false positive 3 m from
// anything, and one on object 2's far side beyond the 2 m gate.
std::vector<ViewRecord> fused_ticks() {
  std::vector<ViewRecord> out;
  for (const msg::GroundTruth& g : truth()) {
    ViewRecord v;
    v.truth = g;
    msg::FusedObjects& view = v.objects["cav1"];
    view.ego_id = "cav1";
    view.stamp_ns = g.stamp_ns;
    view.ego_pose = {g.objects[0].box.x_m, 0.0, 0.0, 0.0, 0.0, 0.0};
    const auto track = [&](std::uint32_t id, double x, double y) {
      msg::TrackedObject t;
      t.track_id = id;
      t.box.x_m = x - view.ego_pose.x_m;
      t.box.y_m = y;
      t.box.length_m = 4.0;
      t.box.width_m = 2.0;
      view.objects.push_back(t);
    };
    track(21, g.objects[1].box.x_m + 0.5, 0.0);
    if (g.objects.size() > 3) track(41, 0.0, 5.0);
    track(90, g.objects[1].box.x_m, 3.0);
    out.push_back(v);
  }
  return out;
}

TEST(FusedSamplesTest, TracksMatchedToFullFuturesAtTheSampleTimes) {
  const auto samples = fused_samples(fused_ticks());
  // Sample times 2.0 s + n 0.5 s: the 3 s future of every one of them passes the data's
  // end (3.9 s), so no future is whole and no sample is made.
  EXPECT_TRUE(samples.empty());
  SampleConfig short_history;
  short_history.history_length_s = 0.0;
  const auto early = fused_samples(fused_ticks(), short_history);
  // t = 0, 0.5 (the future to 3.0 / 3.5 s is inside the data); from 1.0 s it is not.
  ASSERT_EQ(early.size(), 2U);
  for (std::size_t n = 0; n < early.size(); ++n) {
    const PredictionSample& s = early[n];
    EXPECT_NEAR(s.t_s, 0.5 * static_cast<double>(n), 1e-9);
    EXPECT_EQ(s.ego_id, "cav1");
    // Only the track on object 2: object 4's future has invalid steps, track 90 is 3 m
    // from object 2 (beyond the gate) and from everything else.
    ASSERT_EQ(s.objects.size(), 1U) << n;
    EXPECT_EQ(s.objects[0].track_id, 21U);
    EXPECT_EQ(s.futures[0].object_id, 2U);
    // The track keeps its own (noisy) box; the future is the truth in the ego frame.
    EXPECT_NEAR(s.objects[0].box.x_m - s.futures[0].box.x_m, 0.5, 1e-9);
    ASSERT_EQ(s.futures[0].steps.size(), 6U);
    EXPECT_NEAR(s.futures[0].steps.back().x_m, s.futures[0].box.x_m + 15.0, 1e-9);
  }
}

}  // namespace
}  // namespace cooperrisk::eval
