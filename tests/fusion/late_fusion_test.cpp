// Late fusion (fusion_server/fusion): NMS against a brute-force reference, the frame
// chain sensor -> world -> ego (a pitched roadside sensor by hand), communication and
// evaluation ranges, the oversize drop, latency compensation, determinism, counts and
// the config's validate() and YAML round trip.
#include "cooperrisk/fusion/late_fusion.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "cooperrisk/core/config.hpp"
#include "cooperrisk/fusion/bev_nms.hpp"
#include "cooperrisk/geometry/bev_iou.hpp"
#include "cooperrisk/geometry/transform.hpp"

namespace cooperrisk::fusion {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr std::int64_t kTickNs = 1'000'000'000'000;
constexpr std::int64_t kMs = 1'000'000;

msg::Box3 car_at(double x, double y, double yaw = 0.0) { return {x, y, 0.8, 4.5, 1.8, 1.6, yaw}; }

msg::Detection detection(const msg::Box3& box, float score) {
  return {msg::ObjectClass::kCar, score, box, false, 0.0, 0.0};
}

SourceFrame frame(std::string id, const msg::Pose3& pose, std::vector<msg::Detection> dets,
                  std::int64_t capture_ns = kTickNs) {
  return {std::move(id), false, pose, capture_ns, std::move(dets)};
}

// The ego at the world origin, looking along +x.
const msg::Pose3 kEgo{};

// --- NMS ------------------------------------------------------------------------------

std::vector<std::size_t> brute_force_nms(const std::vector<msg::Box3>& boxes,
                                         const std::vector<float>& scores, double threshold) {
  std::vector<std::size_t> order(boxes.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return scores[a] > scores[b]; });
  std::vector<std::size_t> kept;
  for (const std::size_t i : order) {
    const bool suppressed = std::any_of(kept.begin(), kept.end(), [&](std::size_t k) {
      return geometry::bev_iou(boxes[k], boxes[i]) > threshold;
    });
    if (!suppressed) kept.push_back(i);
  }
  return kept;
}

TEST(BevNms, KeepsTheHigherScore) {
  const std::vector<msg::Box3> boxes{car_at(10, 0), car_at(10.4, 0.2, 0.1)};
  const std::vector<float> scores{0.6F, 0.9F};
  EXPECT_EQ(bev_nms(boxes, scores, 0.15), std::vector<std::size_t>{1});
}

TEST(BevNms, KeepsBoxesOverlappingAtMostTheThreshold) {
  // 4.5 x 1.8 boxes 3.8 m apart along x: IoU = 0.7*1.8 / (2*8.1 - 1.26) = 0.084.
  const std::vector<msg::Box3> boxes{car_at(0, 0), car_at(3.8, 0)};
  const std::vector<float> scores{0.9F, 0.8F};
  ASSERT_LT(geometry::bev_iou(boxes[0], boxes[1]), 0.15);
  EXPECT_EQ(bev_nms(boxes, scores, 0.15), (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(bev_nms(boxes, scores, 0.05), std::vector<std::size_t>{0});
}

TEST(BevNms, TiesGoToTheLowerIndex) {
  const std::vector<msg::Box3> boxes{car_at(0, 0), car_at(20, 0), car_at(0.1, 0)};
  const std::vector<float> scores{0.5F, 0.5F, 0.5F};
  EXPECT_EQ(bev_nms(boxes, scores, 0.15), (std::vector<std::size_t>{0, 1}));
}

TEST(BevNms, NanScoresAndInvalidBoxesAreNeitherKeptNorSuppress) {
  msg::Box3 nan_box = car_at(0, 0);
  nan_box.x_m = kNan;
  msg::Box3 negative = car_at(0, 0);
  negative.length_m = -4.5;
  const std::vector<msg::Box3> boxes{car_at(0, 0), nan_box, negative, car_at(0.2, 0)};
  const std::vector<float> scores{std::numeric_limits<float>::quiet_NaN(), 0.99F, 0.98F, 0.5F};
  EXPECT_EQ(bev_nms(boxes, scores, 0.15), std::vector<std::size_t>{3});
}

TEST(BevNms, RejectsSpansOfDifferentSizes) {
  const std::vector<msg::Box3> boxes{car_at(0, 0)};
  const std::vector<float> scores;
  EXPECT_THROW((void)bev_nms(boxes, scores, 0.15), std::invalid_argument);
}

TEST(BevNms, MatchesBruteForceOnRandomBoxes) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(-40.0, 40.0);
  std::uniform_real_distribution<double> length(0.5, 12.0);
  std::uniform_real_distribution<double> width(0.5, 3.0);
  std::uniform_real_distribution<double> yaw(-kPi, kPi);
  std::uniform_int_distribution<int> score_step(0, 20);  // coarse: many ties
  for (int trial = 0; trial < 40; ++trial) {
    const std::size_t n = 50 + 10 * static_cast<std::size_t>(trial);
    std::vector<msg::Box3> boxes;
    std::vector<float> scores;
    for (std::size_t i = 0; i < n; ++i) {
      boxes.push_back({pos(rng), pos(rng), 0.0, length(rng), width(rng), 1.5, yaw(rng)});
      scores.push_back(0.05F * static_cast<float>(score_step(rng)));
    }
    for (const double threshold : {0.01, 0.15, 0.5}) {
      const auto expected = brute_force_nms(boxes, scores, threshold);
      ASSERT_EQ(bev_nms(boxes, scores, threshold), expected)
          << "trial " << trial << ", " << n << " boxes, threshold " << threshold;
    }
  }
}

// --- Frames and fusion ----------------------------------------------------------------

TEST(LateFusion, TwoAgentsSeeingOneCarFuseToOneBox) {
  // The car at world (15, 3). The ego sees it directly; cav2 at (30, 0) facing -x sees it
  // at (15, -3) with a slightly different box and a higher score.
  const msg::Pose3 cav2{30, 0, 0, 0, 0, kPi};
  const std::vector<SourceFrame> frames{
      frame("cav1", kEgo, {detection(car_at(15, 3), 0.7F)}),
      frame("cav2", cav2, {detection(car_at(15.2, -3.1, kPi + 0.05), 0.8F)})};
  const FusionResult r = fuse(FusionConfig{}, kEgo, frames, kTickNs);
  ASSERT_EQ(r.detections.size(), 1U);
  EXPECT_EQ(r.detections[0].source_index, 1U);
  EXPECT_FLOAT_EQ(r.detections[0].score, 0.8F);
  EXPECT_NEAR(r.detections[0].box_world.x_m, 14.8, 1e-9);
  EXPECT_NEAR(r.detections[0].box_world.y_m, 3.1, 1e-9);
  EXPECT_NEAR(r.detections[0].box_world.yaw_rad, 0.05, 1e-9);
  EXPECT_EQ(r.counts.in, 2U);
  EXPECT_EQ(r.counts.suppressed, 1U);
  EXPECT_EQ(r.counts.kept, 1U);
  EXPECT_EQ(r.counts.agents_used, 2U);
}

TEST(LateFusion, PitchedRoadsideDetectionLandsAtTheHandComputedPlace) {
  // RSU sensor at (10, 20, 6), pitched 6 deg down, facing +y (yaw 90 deg). R = Rz Ry:
  // Ry(t) maps (x, y, z) to (x c + z s, y, -x s + z c); Rz(90) maps (x, y) to (-y, x).
  const double t = 6.0 * kPi / 180.0;
  const double c = std::cos(t);
  const double s = std::sin(t);
  const msg::Pose3 rsu{10, 20, 6, 0, t, kPi / 2};
  const double sensor_yaw = 30.0 * kPi / 180.0;
  msg::Box3 in_sensor{30, 2, -3, 4.5, 1.8, 1.6, sensor_yaw};
  const std::vector<SourceFrame> frames{frame("rsu1", rsu, {detection(in_sensor, 0.9F)})};
  // The ego at (5, 40) facing +y: ego x = world y - 40, ego y = -(world x - 5).
  const msg::Pose3 ego{5, 40, 0, 0, 0, kPi / 2};
  const FusionResult r = fuse(FusionConfig{}, ego, frames, kTickNs);
  ASSERT_EQ(r.detections.size(), 1U);
  const FusedDetection& d = r.detections[0];

  const double wx = 10.0 - 2.0;
  const double wy = 20.0 + 30.0 * c - 3.0 * s;
  const double wz = 6.0 - 30.0 * s - 3.0 * c;
  // The sensor yaw is the azimuth of the world heading h projected onto the sensor's xy
  // plane: R^T h = (c h.y, -h.x, s h.y) has azimuth 30 deg for h = (-sin 30, cos 30 / c).
  const double world_yaw = std::atan2(std::cos(sensor_yaw) / c, -std::sin(sensor_yaw));
  EXPECT_NEAR(d.box_world.x_m, wx, 1e-9);
  EXPECT_NEAR(d.box_world.y_m, wy, 1e-9);
  EXPECT_NEAR(d.box_world.z_m, wz, 1e-9);
  EXPECT_NEAR(d.box_world.yaw_rad, world_yaw, 1e-9);
  EXPECT_NEAR(d.box_ego.x_m, wy - 40.0, 1e-9);
  EXPECT_NEAR(d.box_ego.y_m, -(wx - 5.0), 1e-9);
  EXPECT_NEAR(d.box_ego.yaw_rad, world_yaw - kPi / 2, 1e-9);
  EXPECT_DOUBLE_EQ(d.box_ego.length_m, 4.5);
}

TEST(LateFusion, PitchedSensorVelocityBecomesTheHorizontalWorldVelocity) {
  // World velocity (3, 10) seen by the sensor above: R^T w = (10 c, -3, 10 s); the
  // detection carries (10 c, -3) and the world velocity comes back exactly.
  const double t = 6.0 * kPi / 180.0;
  const msg::Pose3 rsu{10, 20, 6, 0, t, kPi / 2};
  const Velocity2 w = velocity_to_world(10.0 * std::cos(t), -3.0, rsu);
  EXPECT_NEAR(w.vx_mps, 3.0, 1e-12);
  EXPECT_NEAR(w.vy_mps, 10.0, 1e-12);
  // The same rule as box_to_parent's heading: a velocity along a box's sensor-frame yaw
  // points along its world yaw.
  const double yaw = 0.7;
  const Velocity2 along = velocity_to_world(std::cos(yaw), std::sin(yaw), rsu);
  const msg::Box3 box =
      geometry::box_to_parent({5, 1, -2, 4, 2, 1.5, yaw}, geometry::to_transform(rsu));
  EXPECT_NEAR(std::atan2(along.vy_mps, along.vx_mps), box.yaw_rad, 1e-12);
  const Velocity2 level = velocity_to_world(2.0, 0.0, {0, 0, 0, 0, 0, kPi / 2});
  EXPECT_NEAR(level.vx_mps, 0.0, 1e-12);
  EXPECT_NEAR(level.vy_mps, 2.0, 1e-12);
}

TEST(LateFusion, CommunicationRangeExcludesAFarAgentButNeverTheEgo) {
  const msg::Pose3 near_agent{49.5, 0, 0, 0, 0, kPi};
  const msg::Pose3 far_agent{0, 50.5, 0, 0, 0, 0};
  SourceFrame own = frame("cav1", {80, 0, 0, 0, 0, 0}, {detection(car_at(-70, 0), 0.9F)});
  own.ego_own = true;  // deliberately far: the ego's own frame always counts
  const std::vector<SourceFrame> frames{own,
                                        frame("near", near_agent, {detection(car_at(20, 0), 0.9F)}),
                                        frame("far", far_agent, {detection(car_at(-40, 0), 0.9F)})};
  const FusionResult r = fuse(FusionConfig{}, kEgo, frames, kTickNs);
  EXPECT_EQ(r.counts.agents_used, 2U);
  EXPECT_EQ(r.counts.agents_out_of_range, 1U);
  EXPECT_EQ(r.counts.in, 2U);
  ASSERT_EQ(r.detections.size(), 2U);
  for (const auto& d : r.detections) EXPECT_NE(d.source_index, 2U);
}

TEST(LateFusion, EvaluationRangeCropsInTheEgoFrame) {
  // The ego faces +y; its own sensor frame is the ego frame, so the boxes below are in
  // ego coordinates, and world = Rz(90 deg) ego.
  const msg::Pose3 ego{0, 0, 0, 0, 0, kPi / 2};
  SourceFrame own = frame("cav1", ego,
                          {detection(car_at(70.3, 0), 0.9F),  // just inside the front bound
                           detection(car_at(71.0, -20), 0.9F), detection(car_at(-39.0, -30), 0.9F),
                           detection(car_at(-30.0, 40.5), 0.9F)});
  own.ego_own = true;
  const FusionResult r = fuse(FusionConfig{}, ego, std::vector<SourceFrame>{own}, kTickNs);
  EXPECT_EQ(r.counts.out_of_range, 2U);
  ASSERT_EQ(r.detections.size(), 2U);
  EXPECT_EQ(r.detections[0].detection_index, 0U);
  EXPECT_EQ(r.detections[1].detection_index, 2U);
  EXPECT_NEAR(r.detections[0].box_ego.x_m, 70.3, 1e-9);
  EXPECT_NEAR(r.detections[1].box_world.x_m, 30.0, 1e-9);
  EXPECT_NEAR(r.detections[1].box_world.y_m, -39.0, 1e-9);
}

TEST(LateFusion, DropsLowScoresAndOversizeBoxes) {
  msg::Box3 wall = car_at(10, 5);
  wall.length_m = 22.0;
  msg::Box3 wide = car_at(20, 5);
  wide.width_m = 4.5;
  msg::Box3 tall = car_at(30, 5);
  tall.height_m = 6.0;
  msg::Box3 bus = car_at(40, 5);
  bus.length_m = 18.0;
  bus.width_m = 2.55;
  bus.height_m = 3.2;
  const std::vector<SourceFrame> frames{
      frame("cav1", kEgo,
            {detection(car_at(5, 0), 0.19F), detection(car_at(8, 0), 0.20F), detection(wall, 0.9F),
             detection(wide, 0.9F), detection(tall, 0.9F), detection(bus, 0.9F)})};
  const FusionResult r = fuse(FusionConfig{}, kEgo, frames, kTickNs);
  EXPECT_EQ(r.counts.below_score, 1U);
  EXPECT_EQ(r.counts.oversize, 3U);
  ASSERT_EQ(r.detections.size(), 2U);
  EXPECT_EQ(r.detections[0].detection_index, 5U);  // the bus, 0.9
  EXPECT_EQ(r.detections[1].detection_index, 1U);  // score exactly at the threshold
}

TEST(LateFusion, OtherAgentsBoxesOfTheEgoItselfAreDropped) {
  // An RSU 20 m ahead, facing the ego (-x): it sees the ego at its x = 20 (ego frame 0),
  // 0.6 m off by pose noise, and a car 1.5 m behind the ego's tail, just outside the body
  // grown by the 0.75 m margin (2.4 + 0.75 = 3.15 < 3.9).
  const std::vector<SourceFrame> frames{
      frame("rsu1", {20, 0, 0, 0, 0, kPi},
            {detection(car_at(19.4, 0.3), 0.9F), detection(car_at(23.9, 0.0), 0.9F)})};
  const FusionResult r = fuse(FusionConfig{}, kEgo, frames, kTickNs);
  EXPECT_EQ(r.counts.ego_self, 1U);
  ASSERT_EQ(r.detections.size(), 1U);
  EXPECT_NEAR(r.detections[0].box_ego.x_m, -3.9, 1e-9);
  FusionConfig keep_all;
  keep_all.ego_footprint.margin_m = 0.0;
  keep_all.ego_footprint.length_m = 0.1;
  keep_all.ego_footprint.width_m = 0.1;
  EXPECT_EQ(fuse(keep_all, kEgo, frames, kTickNs).detections.size(), 2U);
  keep_all.ego_footprint.margin_m = -1.0;
  EXPECT_NE(validate(keep_all)->find("ego_footprint.margin_m"), std::string::npos);
}

TEST(LateFusion, StaleFrameMovesByItsOwnVelocity) {
  // cav2 faces -x; its detection moves at +2 m/s along ITS x, i.e. -2 m/s in the world.
  msg::Detection d = detection(car_at(10, 0), 0.9F);
  d.has_velocity = true;
  d.vx_mps = 2.0;
  const std::vector<SourceFrame> frames{
      frame("cav2", {30, 0, 0, 0, 0, kPi}, {d}, kTickNs - 300 * kMs)};
  const FusionResult r = fuse(FusionConfig{}, kEgo, frames, kTickNs);
  ASSERT_EQ(r.detections.size(), 1U);
  const FusedDetection& f = r.detections[0];
  EXPECT_NEAR(f.box_world.x_m, 20.0 - 2.0 * 0.3, 1e-9);
  EXPECT_NEAR(f.propagated_s, 0.3, 1e-12);
  EXPECT_EQ(f.velocity_source, VelocitySource::kOwn);
  ASSERT_TRUE(f.velocity_world.has_value());
  EXPECT_NEAR(f.velocity_world->vx_mps, -2.0, 1e-12);
  EXPECT_EQ(f.capture_stamp_ns, kTickNs - 300 * kMs);
  EXPECT_EQ(r.counts.propagated, 1U);
}

TEST(LateFusion, StaleFrameWithoutVelocityAsksTheLookupWithTheWorldBoxAtCapture) {
  const std::int64_t capture = kTickNs - 200 * kMs;
  const std::vector<SourceFrame> frames{
      frame("cav2", {30, 0, 0, 0, 0, kPi}, {detection(car_at(10, 4), 0.9F)}, capture)};
  int calls = 0;
  const MotionLookup lookup = [&](const msg::Box3& world_box, std::int64_t stamp) {
    ++calls;
    EXPECT_NEAR(world_box.x_m, 20.0, 1e-9);
    EXPECT_NEAR(world_box.y_m, -4.0, 1e-9);
    EXPECT_EQ(stamp, capture);
    return std::optional<Velocity2>(Velocity2{0.0, 5.0});
  };
  const FusionResult r = fuse(FusionConfig{}, kEgo, frames, kTickNs, lookup);
  EXPECT_EQ(calls, 1);
  ASSERT_EQ(r.detections.size(), 1U);
  EXPECT_NEAR(r.detections[0].box_world.y_m, -4.0 + 5.0 * 0.2, 1e-9);
  EXPECT_NEAR(r.detections[0].box_ego.y_m, -3.0, 1e-9);
  EXPECT_EQ(r.detections[0].velocity_source, VelocitySource::kLookup);
}

TEST(LateFusion, PropagationIsCappedAtMaxPropagation) {
  msg::Detection d = detection(car_at(10, 0), 0.9F);
  d.has_velocity = true;
  d.vx_mps = 10.0;
  const std::vector<SourceFrame> frames{frame("cav1", kEgo, {d}, kTickNs - 3000 * kMs)};
  FusionConfig config;
  config.max_propagation_s = 0.5;
  const FusionResult r = fuse(config, kEgo, frames, kTickNs);
  ASSERT_EQ(r.detections.size(), 1U);
  EXPECT_NEAR(r.detections[0].box_world.x_m, 15.0, 1e-9);
  EXPECT_DOUBLE_EQ(r.detections[0].propagated_s, 0.5);
}

TEST(LateFusion, FreshOrFutureFramesAndDisabledCompensationAreNotMoved) {
  msg::Detection d = detection(car_at(10, 0), 0.9F);
  d.has_velocity = true;
  d.vx_mps = 10.0;
  int calls = 0;
  const MotionLookup lookup = [&](const msg::Box3&, std::int64_t) {
    ++calls;
    return std::optional<Velocity2>(Velocity2{1.0, 1.0});
  };
  const msg::Detection still = detection(car_at(20, 0), 0.8F);
  FusionConfig off;
  off.propagate_stale = false;
  for (const auto& [config, capture] :
       {std::pair{FusionConfig{}, kTickNs}, std::pair{FusionConfig{}, kTickNs + 20 * kMs},
        std::pair{off, kTickNs - 500 * kMs}}) {
    const std::vector<SourceFrame> frames{frame("cav1", kEgo, {d, still}, capture)};
    const FusionResult r = fuse(config, kEgo, frames, kTickNs, lookup);
    ASSERT_EQ(r.detections.size(), 2U);
    EXPECT_NEAR(r.detections[0].box_world.x_m, 10.0, 1e-12);
    EXPECT_EQ(r.detections[0].propagated_s, 0.0);
    EXPECT_EQ(r.detections[0].velocity_source, VelocitySource::kOwn);  // still reported
    EXPECT_EQ(r.detections[1].velocity_source, VelocitySource::kNone);
    EXPECT_EQ(r.counts.propagated, 0U);
  }
  EXPECT_EQ(calls, 0);
}

TEST(LateFusion, StaleDetectionWithoutAnyVelocityStaysAndIsCounted) {
  const MotionLookup unknown = [](const msg::Box3&, std::int64_t) {
    return std::optional<Velocity2>();
  };
  const std::vector<SourceFrame> frames{
      frame("cav1", kEgo, {detection(car_at(10, 0), 0.9F)}, kTickNs - 100 * kMs)};
  for (const MotionLookup& lookup : {MotionLookup{}, unknown}) {
    const FusionResult r = fuse(FusionConfig{}, kEgo, frames, kTickNs, lookup);
    ASSERT_EQ(r.detections.size(), 1U);
    EXPECT_DOUBLE_EQ(r.detections[0].box_world.x_m, 10.0);
    EXPECT_FALSE(r.detections[0].velocity_world.has_value());
    EXPECT_EQ(r.counts.stale_without_velocity, 1U);
  }
}

TEST(LateFusion, EqualScoresGoToTheEarlierSourceAndRunsAreIdentical) {
  const std::vector<SourceFrame> frames{
      frame("a", kEgo, {detection(car_at(10, 0), 0.7F)}),
      frame("b", {20, 0, 0, 0, 0, kPi}, {detection(car_at(10.1, 0, kPi), 0.7F)})};
  const FusionResult first = fuse(FusionConfig{}, kEgo, frames, kTickNs);
  ASSERT_EQ(first.detections.size(), 1U);
  EXPECT_EQ(first.detections[0].source_index, 0U);
  const std::vector<SourceFrame> swapped{frames[1], frames[0]};
  const FusionResult other = fuse(FusionConfig{}, kEgo, swapped, kTickNs);
  ASSERT_EQ(other.detections.size(), 1U);
  EXPECT_EQ(other.detections[0].source_index, 0U);
  EXPECT_NEAR(other.detections[0].box_world.x_m, 9.9, 1e-9);

  const FusionResult again = fuse(FusionConfig{}, kEgo, frames, kTickNs);
  EXPECT_EQ(again.counts, first.counts);
  EXPECT_EQ(again.detections[0].box_ego, first.detections[0].box_ego);
}

TEST(LateFusion, CountsAddUpOnARandomScene) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> pos(-90.0, 90.0);
  std::uniform_real_distribution<float> score(0.0F, 1.0F);
  std::vector<SourceFrame> frames;
  for (int a = 0; a < 5; ++a) {
    std::vector<msg::Detection> dets;
    for (int i = 0; i < 80; ++i) dets.push_back(detection(car_at(pos(rng), pos(rng)), score(rng)));
    frames.push_back(frame("agent" + std::to_string(a), {pos(rng), pos(rng), 0, 0, 0, 0}, dets));
  }
  const FusionResult r = fuse(FusionConfig{}, kEgo, frames, kTickNs);
  const FusionCounts& c = r.counts;
  EXPECT_EQ(c.agents_used + c.agents_out_of_range, 5U);
  EXPECT_EQ(c.in, 80U * c.agents_used);
  EXPECT_EQ(c.in, c.below_score + c.oversize + c.out_of_range + c.ego_self + c.suppressed + c.kept);
  EXPECT_EQ(c.kept, r.detections.size());
  for (std::size_t i = 1; i < r.detections.size(); ++i) {
    EXPECT_GE(r.detections[i - 1].score, r.detections[i].score);
  }
}

TEST(LateFusion, NonFiniteInputsNeverReachTheOutput) {
  msg::Detection nan_box = detection(car_at(10, 0), 0.9F);
  nan_box.box.y_m = kNan;
  msg::Detection nan_score = detection(car_at(12, 5), 0.9F);
  nan_score.score = std::numeric_limits<float>::quiet_NaN();
  msg::Detection nan_velocity = detection(car_at(14, -5), 0.9F);
  nan_velocity.has_velocity = true;
  nan_velocity.vx_mps = kNan;
  SourceFrame own = frame("cav1", kEgo, {nan_box, nan_score, nan_velocity}, kTickNs - 100 * kMs);
  own.ego_own = true;
  SourceFrame nan_pose = frame("cav2", {kNan, 0, 0, 0, 0, 0}, {detection(car_at(1, 1), 0.9F)});
  const FusionResult r =
      fuse(FusionConfig{}, kEgo, std::vector<SourceFrame>{own, nan_pose}, kTickNs);
  EXPECT_TRUE(r.detections.empty());
  EXPECT_EQ(r.counts.below_score, 1U);
  EXPECT_EQ(r.counts.out_of_range, 2U);
  EXPECT_EQ(r.counts.agents_out_of_range, 1U);
}

// --- Config ---------------------------------------------------------------------------

TEST(FusionConfigTest, DefaultsAreValidAndThePapersValues) {
  const FusionConfig c;
  EXPECT_FALSE(validate(c).has_value());
  EXPECT_EQ(c.communication_range_m, 50.0);
  EXPECT_EQ(c.score_threshold, 0.20);
  EXPECT_EQ(c.nms_iou_threshold, 0.15);
  EXPECT_EQ(c.evaluation_range.max_x_m, 70.4);
  EXPECT_EQ(c.evaluation_range.min_y_m, -40.0);
}

TEST(FusionConfigTest, ValidateNamesTheKeyAndTheRange) {
  FusionConfig c;
  c.nms_iou_threshold = 2.0;
  EXPECT_EQ(validate(c).value_or(""), "fusion.nms_iou_threshold = 2, expected in (0, 1]");
  c = {};
  c.score_threshold = kNan;
  EXPECT_EQ(validate(c).value_or(""), "fusion.score_threshold = nan, expected in [0, 1]");
  c = {};
  c.communication_range_m = -1.0;
  EXPECT_EQ(validate(c).value_or(""), "fusion.communication_range_m = -1, expected finite and > 0");
  c = {};
  c.evaluation_range.max_y_m = -50.0;
  EXPECT_EQ(validate(c).value_or(""),
            "fusion.evaluation_range.max_y_m = -50, expected finite and > min_y_m");
  c = {};
  c.oversize.max_width_m = 0.0;
  EXPECT_EQ(validate(c).value_or(""), "fusion.oversize.max_width_m = 0, expected finite and > 0");
  c = {};
  c.max_propagation_s = 11.0;
  EXPECT_EQ(validate(c).value_or(""), "fusion.max_propagation_s = 11, expected in [0, 10]");
}

TEST(FusionConfigTest, YamlRoundTripAndOverrides) {
  const auto c = config::load_string<FusionConfig>(
      "score_threshold: 0.3\nevaluation_range: {max_x_m: 50}\noversize: {max_length_m: 15}\n",
      "test.yaml");
  EXPECT_EQ(c.score_threshold, 0.3);
  EXPECT_EQ(c.evaluation_range.max_x_m, 50.0);
  EXPECT_EQ(c.evaluation_range.min_x_m, -70.4);
  EXPECT_EQ(c.oversize.max_length_m, 15.0);
  const auto back = config::load_string<FusionConfig>(config::to_yaml(c), "round trip");
  EXPECT_EQ(config::to_yaml(back), config::to_yaml(c));
  EXPECT_THROW((void)config::load_string<FusionConfig>("nms_iou: 0.2\n", "bad.yaml"),
               config::ConfigError);
}

}  // namespace
}  // namespace cooperrisk::fusion
