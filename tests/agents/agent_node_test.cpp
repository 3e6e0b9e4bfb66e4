// The agent node on the in-process bus, driven tick by tick by the world node: the link
// delays frames by whole ticks in sim time, the shared pose carries the configured noise
// (the clean one never leaves), the ego view is link-free, bad input is dropped and
// counted, and lock-step works with agents as peers.
#include "cooperrisk/agents/agent_node.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <map>
#include <optional>

#include "cooperrisk/bus/inproc_bus.hpp"
#include "cooperrisk/core/config.hpp"
#include "cooperrisk/sim/world_node.hpp"

namespace cooperrisk::agents {
namespace {

using namespace std::chrono_literals;

struct Fixture : ::testing::Test {
  void SetUp() override {
    scenario = config::load_file<sim::ScenarioConfig>(std::string(COOPERRISK_SCENARIO_DIR) +
                                                      "/crossroad_signal.yaml");
    scenario.warmup_s = 5.0;
    std::string error;
    world = sim::make_generated_world(scenario, &error);
    ASSERT_NE(world, nullptr) << error;
  }
  AgentNodeConfig agent(const std::string& id) {
    AgentNodeConfig c;
    c.agent_id = id;
    c.scenario = "crossroad_signal.yaml";
    c.detector = DetectorKind::kModel;  // fast; the PCL path runs in the system test
    return c;
  }
  void drain() {
    while (bus.spin_once(0ns) > 0) {
    }
  }
  sim::ScenarioConfig scenario;
  std::unique_ptr<sim::WorldSource> world;
  SystemClock clock;
  bus::InProcessBus bus{clock};
};

TEST_F(Fixture, ThreeHundredMillisecondsArriveThreeTicksLateTheEgoViewAtOnce) {
  AgentNodeConfig c = agent("cav1");
  c.link.latency_fixed_s = 0.3;
  AgentNode node(bus, c, scenario);
  std::vector<msg::DetectionFrame> shared, ego, other_partition;
  // The agent publishes in the partition of its own id (what permissions grant).
  auto s1 = bus.subscribe<msg::DetectionFrame>(
      "v2x/detections", bus::QoS::reliable(100).in_partition("cav1"),
      [&](const msg::DetectionFrame& f, const bus::SampleInfo&) { shared.push_back(f); });
  auto s2 = bus.subscribe<msg::DetectionFrame>(
      "v2x/ego_detections", bus::QoS::reliable(100).in_partition(bus::kAnyPartition),
      [&](const msg::DetectionFrame& f, const bus::SampleInfo&) { ego.push_back(f); });
  auto s3 = bus.subscribe<msg::DetectionFrame>(
      "v2x/detections", bus::QoS::reliable(100).in_partition("cav2"),
      [&](const msg::DetectionFrame& f, const bus::SampleInfo&) { other_partition.push_back(f); });
  sim::WorldNode w(bus, *world, {});
  for (int k = 0; k < 10; ++k) {
    w.publish_next_tick();
    drain();
  }
  ASSERT_EQ(ego.size(), 10u);
  ASSERT_EQ(shared.size(), 7u);  // ticks 0..6 left at ticks 3..9
  EXPECT_TRUE(other_partition.empty());
  for (std::size_t i = 0; i < shared.size(); ++i) {
    EXPECT_EQ(shared[i].capture_stamp_ns, static_cast<std::int64_t>(i) * 100'000'000);
    EXPECT_EQ(shared[i].publish_stamp_ns - shared[i].capture_stamp_ns, 300'000'000);
    EXPECT_EQ(ego[i].publish_stamp_ns, ego[i].capture_stamp_ns);  // no link on the ego view
    EXPECT_EQ(shared[i].detections, ego[i].detections);           // same detections, delayed
  }
  EXPECT_GT(node.counters().detections, 0u);
}

TEST_F(Fixture, SharedPoseCarriesTheConfiguredNoiseAndTheCleanPoseNeverLeaves) {
  AgentNodeConfig c = agent("rsu1");  // fixed clean pose: every error is the link's noise
  c.link.latency_fixed_s = 0.0;
  sim::LidarConfig small = sim::roadside_lidar_config();  // 400 ticks: a coarse sensor
  small.channels = 16;
  small.azimuth_columns = 256;
  c.lidar = small;
  c.link.position_noise_m = 0.5;
  c.link.heading_noise_deg = 1.0;
  AgentNode node(bus, c, scenario);
  std::vector<msg::AgentInfo> infos;
  auto s = bus.subscribe<msg::AgentInfo>(
      "v2x/agent_info", bus::QoS::reliable(1000).in_partition("rsu1"),
      [&](const msg::AgentInfo& a, const bus::SampleInfo&) { infos.push_back(a); });
  sim::WorldNode w(bus, *world, {});
  const msg::Pose3 clean = world->agents()[2].pose;  // rsu1 (scenario order)
  ASSERT_EQ(world->agents()[2].agent_id, "rsu1");
  for (int k = 0; k < 400; ++k) {
    w.publish_next_tick();
    drain();
  }
  ASSERT_EQ(infos.size(), 400u);
  double sx = 0, sxx = 0, syaw = 0;
  int exact = 0;
  for (const msg::AgentInfo& a : infos) {
    const double dx = a.shared_pose.x_m - clean.x_m, dyaw = a.shared_pose.yaw_rad - clean.yaw_rad;
    sx += dx;
    sxx += dx * dx;
    syaw += dyaw * dyaw;
    exact += (dx == 0.0);
  }
  const double n = static_cast<double>(infos.size());
  const double sd = std::sqrt(sxx / n - (sx / n) * (sx / n));
  // 400 draws: the sample sd of a normal is within 10 % of sigma with > 99 % probability.
  EXPECT_NEAR(sd, 0.5, 0.05);
  EXPECT_NEAR(std::sqrt(syaw / n), 1.0 * M_PI / 180.0, 0.1 * M_PI / 180.0);
  EXPECT_EQ(exact, 0) << "a frame shared the clean pose";
}

TEST_F(Fixture, NonFiniteGroundTruthIsDroppedAndCounted) {
  AgentNode node(bus, agent("rsu1"), scenario);
  auto pub = bus.advertise<msg::GroundTruth>("v2x/ground_truth", bus::QoS::reliable());
  msg::GroundTruth bad;
  bad.objects.push_back({});
  bad.objects.back().box.x_m = std::nan("");
  std::uint64_t problems = 0;
  bus.set_problem_callback([&](const bus::Problem&) { ++problems; });
  pub.publish(bad);
  drain();
  EXPECT_EQ(node.counters().ticks, 0u);
  EXPECT_EQ(problems, 1u);
  msg::GroundTruth good;
  pub.publish(good);
  drain();
  EXPECT_EQ(node.counters().ticks, 1u);  // the node kept running
}

TEST_F(Fixture, LockStepWithTwoAgentsAsPeers) {
  AgentNode cav(bus, agent("cav1"), scenario);
  AgentNode rsu(bus, agent("rsu2"), scenario);
  sim::WorldNodeConfig wc;
  wc.lock_step_nodes = {"cav1", "rsu2"};
  sim::WorldNode w(bus, *world, wc);
  const sim::RunResult r = sim::run_world(bus, w, *world, 1.0, {});
  ASSERT_TRUE(r.ok) << r.error;
  drain();
  EXPECT_EQ(cav.counters().ticks, 11u);
  EXPECT_EQ(rsu.counters().ticks, 11u);
  EXPECT_EQ(cav.last_tick(), 10u);
}

TEST_F(Fixture, AReSentTickIsAnsweredAgainButProcessedOnce) {
  AgentNode node(bus, agent("rsu1"), scenario);
  std::vector<msg::Status> reports;
  auto s = bus.subscribe<msg::Status>("v2x/status", bus::QoS::reliable(100),
                                      [&](const msg::Status& st, const bus::SampleInfo&) {
                                        if (st.node_name == "rsu1") reports.push_back(st);
                                      });
  sim::WorldNode w(bus, *world, {});
  w.publish_next_tick();
  drain();
  w.republish_last_tick();  // as while waiting for a lock-step peer
  w.republish_last_tick();
  drain();
  EXPECT_EQ(node.counters().ticks, 1u);
  EXPECT_EQ(node.link_counters().submitted, 1u);
  ASSERT_EQ(reports.size(), 3u);
  EXPECT_EQ(reports[1], reports[0]);
  EXPECT_EQ(reports[2], reports[0]);
}

TEST_F(Fixture, WallTimingReallyHoldsTheFrameBackForItsLatency) {
  AgentNodeConfig c = agent("rsu1");
  c.timing = LinkTiming::kWall;
  c.link.latency_fixed_s = 0.2;
  AgentNode node(bus, c, scenario);
  std::optional<std::chrono::steady_clock::time_point> arrived;
  std::vector<msg::DetectionFrame> shared;
  auto sub = bus.subscribe<msg::DetectionFrame>(
      "v2x/detections", bus::QoS::reliable(10).in_partition(bus::kAnyPartition),
      [&](const msg::DetectionFrame& f, const bus::SampleInfo&) {
        shared.push_back(f);
        arrived = std::chrono::steady_clock::now();
      });
  sim::WorldNode w(bus, *world, {});
  EXPECT_FALSE(node.time_to_next_release().has_value());  // nothing held yet
  const auto ticked = std::chrono::steady_clock::now();
  w.publish_next_tick();
  drain();
  // Held: the frame is not out even though its tick has been processed.
  ASSERT_TRUE(node.time_to_next_release().has_value());
  EXPECT_GT(*node.time_to_next_release(), 100ms);
  EXPECT_TRUE(shared.empty());
  // The process loop: spin no longer than the next release, then release.
  const auto deadline = ticked + 10s;
  while (shared.empty() && std::chrono::steady_clock::now() < deadline) {
    bus.spin_once(std::min<std::chrono::nanoseconds>(
        10ms, node.time_to_next_release().value_or(10ms)));
    node.release_due();
    drain();
  }
  ASSERT_EQ(shared.size(), 1u);
  EXPECT_GE(*arrived - ticked, 200ms);  // never early
  EXPECT_LT(*arrived - ticked, 2s);     // and released (a loaded machine may be late)
  EXPECT_GE(shared[0].publish_stamp_ns - shared[0].capture_stamp_ns, 200'000'000);
  EXPECT_FALSE(node.time_to_next_release().has_value());
  EXPECT_EQ(node.counters().frames_shared, 1u);
}

TEST_F(Fixture, SimTimingIgnoresTheWallClock) {
  AgentNodeConfig c = agent("rsu1");
  c.link.latency_fixed_s = 0.0;
  AgentNode node(bus, c, scenario);
  EXPECT_FALSE(node.time_to_next_release().has_value());
  node.release_due();  // a no-op in sim timing
  EXPECT_EQ(node.counters().frames_shared, 0u);
}

TEST(AgentNodeConfig, UnknownAgentNamesTheOnesThereAre) {
  auto scenario = config::load_file<sim::ScenarioConfig>(std::string(COOPERRISK_SCENARIO_DIR) +
                                                         "/t_junction.yaml");
  SystemClock clock;
  bus::InProcessBus bus(clock);
  AgentNodeConfig c;
  c.agent_id = "cav7";
  try {
    AgentNode node(bus, c, scenario);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cav1, cav2, rsu1, rsu2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cooperrisk::agents
