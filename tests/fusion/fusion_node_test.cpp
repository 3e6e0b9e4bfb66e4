// The fusion node on the in-process bus with hand-built frames: one box seen by the ego
// and a roadside unit fuses to one, garbage from one agent is counted without stopping
// the others, lock-step waits for the awaited reports (and gives up after its timeout),
// a re-sent tick is answered again, gt mode serves the ground truth with its ids and 2 Hz
// history, and tracks come out in the ego frame with a rotated covariance.
#include "cooperrisk/fusion/fusion_node.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <numbers>

#include "cooperrisk/bus/inproc_bus.hpp"
#include "cooperrisk/sim/world_node.hpp"

namespace cooperrisk::fusion {
namespace {

using namespace std::chrono_literals;
constexpr std::int64_t kTick = 100'000'000;  // 10 Hz

msg::Detection car_at(double x, double y, float score = 0.9F) {
  return {msg::ObjectClass::kCar, score, {x, y, -1.0, 4.5, 1.8, 1.5, 0.0}, false, 0.0, 0.0};
}

struct NodeFixture : ::testing::Test {
  void drain() { bus.spin_until_idle(); }
  void publish_truth(std::uint64_t frame, std::vector<msg::GroundTruthObject> objects = {}) {
    msg::GroundTruth g;
    g.frame = frame;
    g.stamp_ns = static_cast<std::int64_t>(frame) * kTick;
    g.objects = std::move(objects);
    truth_pub.publish(g);
  }
  // cav1 at (10, 0) heading +y; its roof sensor 1.9 m up. A car 5 m ahead of it is at
  // world (10, 5).
  void publish_ego(std::uint64_t frame, std::vector<msg::Detection> detections) {
    msg::DetectionFrame f;
    f.agent_id = "cav1";
    f.sequence_number = static_cast<std::uint32_t>(frame);
    f.capture_stamp_ns = f.publish_stamp_ns = static_cast<std::int64_t>(frame) * kTick;
    f.sensor_pose = {10.0, 0.0, 1.9, 0.0, 0.0, std::numbers::pi / 2};
    f.detections = std::move(detections);
    ego_pub.publish(f);
  }
  // A level roadside sensor at the origin, 5 m up.
  void publish_shared(const std::string& agent, std::uint64_t frame,
                      std::vector<msg::Detection> detections) {
    msg::DetectionFrame f;
    f.agent_id = agent;
    f.sequence_number = static_cast<std::uint32_t>(frame);
    f.capture_stamp_ns = f.publish_stamp_ns = static_cast<std::int64_t>(frame) * kTick;
    f.sensor_pose = {0.0, 0.0, 5.0, 0.0, 0.0, 0.0};
    f.detections = std::move(detections);
    shared_pub.publish(f);
  }
  // `shared` / `ego`: sequence number + 1 of the newest frame published (0 = none).
  void publish_report(const std::string& agent, std::uint64_t tick, std::uint64_t shared,
                      std::uint64_t ego) {
    msg::Status s;
    s.node_name = agent;
    s.counters = {{"last_shared_sequence", shared}, {"last_ego_sequence", ego}};
    sim::report_tick(s, tick);
    status_pub.publish(s);
  }
  SystemClock clock;
  bus::InProcessBus bus{clock};
  bus::Publisher<msg::GroundTruth> truth_pub =
      bus.advertise<msg::GroundTruth>("v2x/ground_truth", bus::QoS::reliable());
  bus::Publisher<msg::DetectionFrame> ego_pub =
      bus.advertise<msg::DetectionFrame>("v2x/ego_detections", bus::QoS::latched(1));
  bus::Publisher<msg::DetectionFrame> shared_pub =
      bus.advertise<msg::DetectionFrame>("v2x/detections", bus::QoS::latched(1));
  bus::Publisher<msg::Status> status_pub =
      bus.advertise<msg::Status>("v2x/status", bus::QoS::reliable());
  std::vector<msg::FusedObjects> views;
  std::vector<msg::DetectionFrame> fused;
  std::vector<msg::Status> reports;
  bus::Subscription<msg::FusedObjects> views_sub = bus.subscribe<msg::FusedObjects>(
      "v2x/fused_objects", bus::QoS::reliable(100),
      [this](const msg::FusedObjects& v, const bus::SampleInfo&) { views.push_back(v); });
  bus::Subscription<msg::DetectionFrame> fused_sub = bus.subscribe<msg::DetectionFrame>(
      "v2x/fused_detections", bus::QoS::reliable(100),
      [this](const msg::DetectionFrame& d, const bus::SampleInfo&) { fused.push_back(d); });
  bus::Subscription<msg::Status> reports_sub = bus.subscribe<msg::Status>(
      "v2x/status", bus::QoS::reliable(100), [this](const msg::Status& s, const bus::SampleInfo&) {
        if (s.node_name == "fusion") reports.push_back(s);
      });
};

std::optional<std::uint64_t> counter(const msg::Status& s, std::string_view name) {
  for (const msg::Counter& c : s.counters)
    if (c.name == name) return c.value;
  return std::nullopt;
}

TEST_F(NodeFixture, TheEgoAndARoadsideUnitSeeingOneCarFuseToOneBoxInTheEgoFrame) {
  FusionNode node(bus, {});
  for (std::uint64_t k = 0; k < 4; ++k) {
    publish_truth(k);
    drain();  // fused at once (no wait_for): the frames below are used at the next tick
    publish_ego(k, {car_at(5.0, 0.0, 0.8F)});
    publish_shared("rsu1", k, {car_at(10.0, 5.0, 0.9F)});
    drain();
  }
  // Tick 0 came before any frame: no ego was known yet, so ticks 1-3 made views.
  ASSERT_EQ(fused.size(), 3u);
  const msg::DetectionFrame& last = fused.back();
  ASSERT_EQ(last.detections.size(), 1u);               // NMS merged the two views
  EXPECT_FLOAT_EQ(last.detections[0].score, 0.9F);     // the better one survives
  EXPECT_NEAR(last.detections[0].box.x_m, 5.0, 1e-9);  // 5 m ahead of the ego
  EXPECT_NEAR(last.detections[0].box.y_m, 0.0, 1e-9);
  EXPECT_NEAR(last.sensor_pose.z_m, 0.0, 1e-12);  // the level ego frame on the ground
  ASSERT_EQ(views.size(), 3u);
  EXPECT_EQ(views.back().perception_mode, "v2x");
  EXPECT_EQ(views.back().agents_fused, 2u);
  // Confirmed after birth_hits updates: one track, 5 m ahead, in the ego frame.
  ASSERT_EQ(views.back().objects.size(), 1u);
  EXPECT_NEAR(views.back().objects[0].box.x_m, 5.0, 0.05);
  EXPECT_NEAR(views.back().objects[0].box.y_m, 0.0, 0.05);
}

// Plausibility: cav2 (at (0, 40)) claims a car at world (30, 20); rsu2 at (40, 0), 22 m
// from it with a clear view, reports nothing there: the claim is flagged, its score
// scaled by flagged_score_factor (0.9 x 0.5), and counted for cav2 on v2x/status. When
// rsu2 sees the car too, the claim keeps its score.
TEST_F(NodeFixture, AClaimAnotherAgentClearlyContradictsIsDownWeightedAndCounted) {
  FusionNodeConfig c;
  c.plausibility.flagged_score_factor = 0.5;
  FusionNode node(bus, c);
  auto info_pub = bus.advertise<msg::AgentInfo>("v2x/agent_info", bus::QoS::latched(1));
  for (const auto& [id, kind] : {std::pair{"cav2", msg::AgentKind::kCav},
                                 std::pair{"rsu2", msg::AgentKind::kRsu}}) {
    msg::AgentInfo info;
    info.agent_id = id;
    info.kind = kind;
    info.sensor_range_m = 100.0;
    info_pub.publish(info);
  }
  const auto shared_at = [this](const std::string& agent, std::uint64_t frame, double x, double y,
                                std::vector<msg::Detection> world_detections) {
    msg::DetectionFrame f;
    f.agent_id = agent;
    f.sequence_number = static_cast<std::uint32_t>(frame);
    f.capture_stamp_ns = f.publish_stamp_ns = static_cast<std::int64_t>(frame) * kTick;
    f.sensor_pose = {x, y, 1.9, 0.0, 0.0, 0.0};
    for (auto& d : world_detections) {
      d.box.x_m -= x;
      d.box.y_m -= y;
    }
    f.detections = std::move(world_detections);
    shared_pub.publish(f);
  };
  const auto run = [&](std::uint64_t first, bool rsu_sees_it) {
    for (std::uint64_t k = first; k < first + 3; ++k) {
      publish_truth(k);
      drain();
      publish_ego(k, {});
      shared_at("cav2", k, 0.0, 40.0, {car_at(30.0, 20.0, 0.9F)});
      shared_at("rsu2", k, 40.0, 0.0,
                rsu_sees_it ? std::vector{car_at(30.5, 20.5, 0.9F)} : std::vector<msg::Detection>{});
      drain();
    }
  };
  const auto ghost_score = [this]() -> std::optional<float> {
    // cav1 at (10, 0) heading +y: world (30, 20) is 20 m ahead, 20 m to the right.
    for (const msg::Detection& d : fused.back().detections) {
      if (std::abs(d.box.x_m - 20.0) < 1.0 && std::abs(d.box.y_m + 20.0) < 1.0) return d.score;
    }
    return std::nullopt;
  };
  run(0, false);
  ASSERT_FALSE(fused.empty());
  ASSERT_TRUE(ghost_score());
  EXPECT_FLOAT_EQ(*ghost_score(), 0.45F);
  ASSERT_FALSE(reports.empty());
  EXPECT_GE(counter(reports.back(), "plausibility.flagged").value_or(0), 1U);
  EXPECT_EQ(counter(reports.back(), "plausibility.flagged"),
            counter(reports.back(), "plausibility.flagged.cav2"));
  EXPECT_FALSE(counter(reports.back(), "plausibility.flagged.rsu2"));
  const std::uint64_t flagged_before = counter(reports.back(), "plausibility.flagged").value_or(0);

  run(10, true);
  ASSERT_TRUE(ghost_score());
  EXPECT_FLOAT_EQ(*ghost_score(), 0.9F);
  // Only the first tick of this run, which still fuses the previous frames, flagged.
  EXPECT_EQ(counter(reports.back(), "plausibility.flagged").value_or(0), flagged_before + 1);
  EXPECT_GT(counter(reports.back(), "plausibility.witnessed").value_or(0), 0U);
}

TEST_F(NodeFixture, SingleModeFusesOnlyTheEgosOwnFrame) {
  FusionNodeConfig c;
  c.mode = PerceptionMode::kSingle;
  FusionNode node(bus, c);
  publish_ego(0, {car_at(5.0, 0.0, 0.8F)});
  publish_shared("rsu1", 0, {car_at(-10.0, 5.0)});  // a car only the RSU sees
  drain();
  publish_truth(1);
  drain();
  ASSERT_EQ(fused.size(), 1u);
  ASSERT_EQ(fused[0].detections.size(), 1u);
  EXPECT_FLOAT_EQ(fused[0].detections[0].score, 0.8F);
  EXPECT_EQ(views[0].perception_mode, "single");
  EXPECT_EQ(views[0].agents_fused, 1u);
}

TEST_F(NodeFixture, OneAgentsGarbageIsCountedAndTheOthersAreStillFused) {
  FusionNode node(bus, {});
  publish_truth(0);
  drain();
  msg::Detection nan_box = car_at(1.0, 1.0);
  nan_box.box.y_m = std::nan("");
  msg::Detection huge = car_at(2.0, 2.0);
  huge.box.length_m = 40.0;
  publish_ego(0, {car_at(5.0, 0.0)});
  publish_shared("rsu2", 0, {huge});              // the detection is dropped, the frame kept
  publish_shared("rsu2", 1, {nan_box});           // the bus's validation drops the sample
  publish_shared("rsu2", 0, {car_at(3.0, 3.0)});  // repeated sequence number: whole frame
  publish_shared("rsu1", 0, {car_at(-10.0, 5.0)});
  drain();
  publish_truth(1);
  drain();
  ASSERT_EQ(fused.size(), 1u);                // tick 0 knew no ego yet
  EXPECT_EQ(fused[0].detections.size(), 2u);  // the ego's car and rsu1's
  ASSERT_EQ(reports.size(), 2u);
  const msg::Status& s = reports.back();
  EXPECT_EQ(counter(s, "bus_rejected.v2x/detections"), 1u);
  EXPECT_EQ(counter(s, "shared.rsu2.detections_rejected_size"), 1u);
  EXPECT_EQ(counter(s, "shared.rsu2.frames_rejected_sequence"), 1u);
  EXPECT_EQ(counter(s, "shared.rsu1.frames_accepted"), 1u);
  EXPECT_EQ(counter(s, "frames_rejected"), 1u);
  EXPECT_EQ(s.health, msg::Health::kDegraded);
  EXPECT_NE(s.detail.find("rsu2"), std::string::npos) << s.detail;
  EXPECT_NE(s.detail.find("box.length_m"), std::string::npos) << s.detail;
}

TEST_F(NodeFixture, ASilentAgentLeavesTheFusionAndComesBackWhenItResumes) {
  FusionNode node(bus, {});  // gate.agent_timeout_s = 1 s of sim time
  // The ego's car is at (5, 0) in the ego frame, rsu1's at (5, 20).
  auto rsu_car_fused = [&] {
    for (const msg::Detection& d : fused.back().detections)
      if (std::abs(d.box.y_m - 20.0) < 1.0) return true;
    return false;
  };
  for (std::uint64_t k = 0; k < 30; ++k) {
    publish_ego(k, {car_at(5.0, 0.0)});
    if (k < 5 || k >= 25) publish_shared("rsu1", k, {car_at(-10.0, 5.0)});
    drain();
    publish_truth(k);
    drain();
    // rsu1's last frame arrived before tick 4 (vetted at tick 3 + the 0.1 s slack): fused
    // until 1 s after that, then gone until it resumes at tick 25.
    const bool expected = k <= 4 + 10 || k >= 25;
    EXPECT_EQ(rsu_car_fused(), expected) << "tick " << k;
  }
  EXPECT_EQ(counter(reports.back(), "shared.rsu1.resumes"), 1u);
  EXPECT_EQ(node.counters().frames_rejected, 0u);
}

TEST_F(NodeFixture, LockStepWaitsForEveryAwaitedFrameThenReportsTheTick) {
  FusionNodeConfig c;
  c.wait_for = {"cav1", "rsu1"};
  FusionNode node(bus, c);
  publish_truth(0);
  publish_report("cav1", 0, 0, 1);  // cav1 says it published its own frame 0 ...
  publish_report("rsu1", 0, 1, 0);  // ... and rsu1 its shared frame 0
  drain();
  EXPECT_FALSE(node.last_tick().has_value());  // neither frame has arrived yet
  publish_ego(0, {car_at(5.0, 0.0)});
  drain();
  EXPECT_FALSE(node.last_tick().has_value());  // rsu1's is still missing
  publish_shared("rsu1", 0, {car_at(-10.0, 5.0)});
  drain();
  ASSERT_EQ(node.last_tick(), 0u);
  ASSERT_EQ(fused.size(), 1u);
  EXPECT_EQ(fused[0].detections.size(), 2u);
  ASSERT_EQ(reports.size(), 1u);
  EXPECT_EQ(sim::reported_tick(reports[0]), 0u);
  // The world re-sends the tick while it waits for someone else: the same answer again.
  publish_truth(0);
  drain();
  ASSERT_EQ(reports.size(), 2u);
  EXPECT_EQ(reports[1], reports[0]);
  EXPECT_EQ(node.counters().ticks, 1u);
}

TEST_F(NodeFixture, LockStepIsNotHeldUpByAFrameLostBeforeTheReaderMatched) {
  FusionNodeConfig c;
  c.wait_for = {"cav1"};
  FusionNode node(bus, c);
  publish_truth(1);
  publish_report("cav1", 1, 0, 2);  // its newest own frame is frame 1; frame 0 never came
  publish_ego(1, {car_at(5.0, 0.0)});
  drain();
  EXPECT_EQ(node.last_tick(), 1u);
  EXPECT_EQ(node.counters().wait_timeouts, 0u);
}

TEST_F(NodeFixture, LockStepGivesUpAfterItsTimeoutAndCountsIt) {
  FusionNodeConfig c;
  c.wait_for = {"rsu1"};  // never reports
  c.wait_timeout_s = 0.05;
  FusionNode node(bus, c);
  publish_ego(0, {car_at(5.0, 0.0)});
  publish_truth(0);
  drain();
  EXPECT_FALSE(node.last_tick().has_value());
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (!node.last_tick() && std::chrono::steady_clock::now() < deadline) {
    bus.spin_once(5ms);
    node.poll();
  }
  drain();  // what poll() published
  ASSERT_EQ(node.last_tick(), 0u);
  EXPECT_EQ(node.counters().wait_timeouts, 1u);
  ASSERT_EQ(fused.size(), 1u);
  EXPECT_EQ(fused[0].detections.size(), 1u);
}

TEST_F(NodeFixture, GroundTruthModeServesTheTruthWithItsIdsAndTwoHertzHistory) {
  FusionNodeConfig c;
  c.mode = PerceptionMode::kGroundTruth;
  FusionNode node(bus, c);
  // cav1 at the origin heading +y; object 7 drives along +x at 10 m/s from (-20, 5);
  // object 8 is 100 m away (outside the evaluation range).
  for (std::uint64_t k = 0; k <= 25; ++k) {
    const double t = static_cast<double>(k) * 0.1;
    msg::GroundTruthObject ego{
        1,   "cav1", msg::ObjectClass::kCar, {0, 0, 0.75, 4.5, 1.8, 1.5, std::numbers::pi / 2},
        0.0, 0.0};
    msg::GroundTruthObject car{
        7, "", msg::ObjectClass::kCar, {-20 + 10 * t, 5, 0.75, 4.5, 1.8, 1.5, 0.0}, 10.0, 0.0};
    msg::GroundTruthObject far{
        8, "", msg::ObjectClass::kPedestrian, {0, 100, 0.9, 0.6, 0.6, 1.7, 0.0}, 0.0, 0.0};
    publish_truth(k, {ego, car, far});
    drain();
  }
  ASSERT_EQ(views.size(), 26u);
  const msg::FusedObjects& v = views.back();
  EXPECT_EQ(v.perception_mode, "gt");
  ASSERT_EQ(v.objects.size(), 1u);
  const msg::TrackedObject& o = v.objects[0];
  EXPECT_EQ(o.track_id, 7u);
  // World (5, 5) seen from the origin heading +y: 5 m ahead, 5 m to the right.
  EXPECT_NEAR(o.box.x_m, 5.0, 1e-9);
  EXPECT_NEAR(o.box.y_m, -5.0, 1e-9);
  EXPECT_NEAR(o.vx_mps, 0.0, 1e-9);
  EXPECT_NEAR(o.vy_mps, -10.0, 1e-9);
  ASSERT_EQ(o.history.size(), 5u);  // t - 2 s ... t at 0.5 s
  for (std::size_t i = 0; i < 5; ++i) {
    const double age = 2.0 - 0.5 * static_cast<double>(i);
    EXPECT_EQ(o.history[i].stamp_ns, 25 * kTick - static_cast<std::int64_t>(age * 1e9));
    EXPECT_NEAR(o.history[i].x_m, 5.0, 1e-9);
    EXPECT_NEAR(o.history[i].y_m, -5.0 + 10.0 * age, 1e-9);
  }
}

TEST(TrackToEgoFrame, RotatesCentreVelocityAndCovariance) {
  Track t;
  t.id = 3;
  t.box = {10.0, 0.0, 0.5, 4.0, 2.0, 1.5, 0.0};
  t.vx_mps = 2.0;
  t.covariance = {4, 1, 0, 0, 1, 9, 0, 0, 0, 0, 0.25, 0, 0, 0, 0, 1};
  t.history = {{0, 8.0, 0.0, 0.0, 2.0, 0.0}};
  // The ego at the origin heading +y: world +x is the ego's -y.
  const msg::TrackedObject o = to_tracked_object(t, {0, 0, 0, 0, 0, std::numbers::pi / 2});
  EXPECT_NEAR(o.box.x_m, 0.0, 1e-12);
  EXPECT_NEAR(o.box.y_m, -10.0, 1e-12);
  EXPECT_NEAR(o.box.yaw_rad, -std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(o.vx_mps, 0.0, 1e-12);
  EXPECT_NEAR(o.vy_mps, -2.0, 1e-12);
  // var(x') = var(y) = 9, var(y') = var(x) = 4, cov(x', y') = -cov(x, y) = -1.
  EXPECT_NEAR(o.covariance[0], 9.0, 1e-12);
  EXPECT_NEAR(o.covariance[5], 4.0, 1e-12);
  EXPECT_NEAR(o.covariance[1], -1.0, 1e-12);
  EXPECT_NEAR(o.covariance[4], -1.0, 1e-12);
  EXPECT_NEAR(o.covariance[10], 1.0, 1e-12);
  EXPECT_NEAR(o.covariance[15], 0.25, 1e-12);
  ASSERT_EQ(o.history.size(), 1u);
  EXPECT_NEAR(o.history[0].y_m, -8.0, 1e-12);
  EXPECT_NEAR(o.history[0].vy_mps, -2.0, 1e-12);
}

TEST(FusionNodeConfigTest, ValidateNamesTheKey) {
  FusionNodeConfig c;
  EXPECT_FALSE(validate(c).has_value());
  c.fusion.nms_iou_threshold = 2.0;
  ASSERT_TRUE(validate(c).has_value());
  EXPECT_NE(validate(c)->find("nms_iou_threshold"), std::string::npos) << *validate(c);
  c = {};
  c.wait_timeout_s = 0.0;
  EXPECT_NE(validate(c)->find("wait_timeout_s"), std::string::npos);
  SystemClock clock;
  bus::InProcessBus bus(clock);
  EXPECT_THROW(FusionNode(bus, c), std::invalid_argument);
}

}  // namespace
}  // namespace cooperrisk::fusion
