// The world: shipped scenarios (collision-free, deterministic, human ranges), the
// kinematic bicycle, and the world node (ticks, lock-step, closed loop) on the
// in-process bus.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <iostream>

#include "cooperrisk/bus/inproc_bus.hpp"
#include "cooperrisk/core/config.hpp"
#include "cooperrisk/sim/kinematic_bicycle.hpp"
#include "cooperrisk/sim/scenario.hpp"
#include "cooperrisk/sim/world_node.hpp"

namespace cooperrisk::sim {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

const fs::path kScenarios = COOPERRISK_SCENARIO_DIR;

std::vector<fs::path> shipped_scenarios() {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(kScenarios)) {
    if (e.path().extension() == ".yaml" && e.path().filename() != "heldout_seeds.yaml")
      out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool boxes_overlap(const msg::Box3& a, const msg::Box3& b) {
  if (std::hypot(a.x_m - b.x_m, a.y_m - b.y_m) > a.length_m + b.length_m) return false;
  auto corners = [](const msg::Box3& q) {
    std::array<std::array<double, 2>, 4> c;
    const double cs = std::cos(q.yaw_rad), sn = std::sin(q.yaw_rad);
    const double sx[] = {1, 1, -1, -1}, sy[] = {1, -1, -1, 1};
    for (int i = 0; i < 4; ++i) {
      const double lx = sx[i] * q.length_m / 2, ly = sy[i] * q.width_m / 2;
      c[i] = {q.x_m + cs * lx - sn * ly, q.y_m + sn * lx + cs * ly};
    }
    return c;
  };
  const auto ca = corners(a), cb = corners(b);
  for (double yaw : {a.yaw_rad, a.yaw_rad + M_PI / 2, b.yaw_rad, b.yaw_rad + M_PI / 2}) {
    const double ax = std::cos(yaw), ay = std::sin(yaw);
    double amin = 1e18, amax = -1e18, bmin = 1e18, bmax = -1e18;
    for (auto& c : ca)
      amin = std::min(amin, c[0] * ax + c[1] * ay), amax = std::max(amax, c[0] * ax + c[1] * ay);
    for (auto& c : cb)
      bmin = std::min(bmin, c[0] * ax + c[1] * ay), bmax = std::max(bmax, c[0] * ax + c[1] * ay);
    if (amax <= bmin || bmax <= amin) return false;
  }
  return true;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

class ShippedScenario : public ::testing::TestWithParam<fs::path> {};

// 60 s of every shipped scenario (a recording: all of it): nobody overlaps, the CAVs are in the
// ground truth, the RSUs stand >= 4 m high, speeds and accelerations stay human (printed).
TEST_P(ShippedScenario, SixtySecondsOrTheRecordingAreCollisionFreeWithHumanSpeeds) {
  const auto config = config::load_file<ScenarioConfig>(GetParam());
  std::string error;
  auto world = make_world(config, GetParam().string(), &error);
  ASSERT_NE(world, nullptr) << error;
  std::vector<double> speeds, accels;
  std::map<std::uint32_t, double> last_speed;
  std::size_t most = 0;
  // 60 s, or to the end of a recording.
  const int ticks =
      static_cast<int>(std::lround(std::min(60.0, world->end_time_s().value_or(60.0)) * 10.0));
  for (int tick = 0; tick <= ticks; ++tick) {
    world->advance_to(tick * 0.1);
    const auto objects = world->objects();
    most = std::max(most, objects.size());
    for (std::size_t i = 0; i < objects.size(); ++i) {
      for (std::size_t j = i + 1; j < objects.size(); ++j) {
        ASSERT_FALSE(boxes_overlap(objects[i].box, objects[j].box))
            << config.name << " t=" << world->time_s() << " objects " << objects[i].object_id
            << " and " << objects[j].object_id;
      }
      const auto& o = objects[i];
      if (o.object_class == msg::ObjectClass::kPedestrian) continue;
      const double v = std::hypot(o.vx_mps, o.vy_mps);
      speeds.push_back(v);
      if (auto it = last_speed.find(o.object_id); it != last_speed.end())
        accels.push_back((v - it->second) / 0.1);
      last_speed[o.object_id] = v;
    }
    const auto agents = world->agents();
    for (const AgentState& a : agents) {
      if (a.kind == AgentKind::kRsu) {
        EXPECT_GE(a.pose.z_m, 4.0);
        continue;
      }
      const auto it = std::find_if(objects.begin(), objects.end(),
                                   [&](const auto& o) { return o.object_id == a.object_id; });
      ASSERT_NE(it, objects.end()) << a.agent_id << " missing from the ground truth";
      EXPECT_EQ(it->agent_id, a.agent_id);
    }
    ASSERT_EQ(agents.size(), config.world == WorldKind::kGenerated ? config.agents.size()
                                                                   : config.replay.agents.size());
  }
  std::cout << "[ stats    ] " << config.name << ": most participants " << most << ", speed p50 "
            << percentile(speeds, 0.5) << " p95 " << percentile(speeds, 0.95) << " max "
            << percentile(speeds, 1.0) << " m/s, accel p1 " << percentile(accels, 0.01) << " p99 "
            << percentile(accels, 0.99) << " m/s^2\n";
  // Human ranges are a property of our traffic model; recordings keep their own (NGSIM's
  // speeds are noisy: differentiated they reach +-20 m/s^2).
  if (config.world == WorldKind::kGenerated) {
    EXPECT_LE(percentile(speeds, 1.0), 21.0);
    EXPECT_GE(percentile(accels, 0.0), -9.1);
    EXPECT_LE(percentile(accels, 1.0), 1.6);
  }
}

INSTANTIATE_TEST_SUITE_P(Deploy, ShippedScenario, ::testing::ValuesIn(shipped_scenarios()),
                         [](const auto& test) { return test.param.stem().string(); });

TEST(Scenarios, AtLeastSixAcrossThreeLayoutsAndAHeldOutSuite) {
  std::set<LayoutKind> kinds;
  for (const auto& p : shipped_scenarios())
    kinds.insert(config::load_file<ScenarioConfig>(p).layout.kind);
  EXPECT_GE(shipped_scenarios().size(), 6u);
  EXPECT_EQ(kinds.size(), 3u);
  const auto suite = config::load_file<ScenarioSuite>(kScenarios / "heldout_seeds.yaml");
  std::set<std::uint64_t> shipped_seeds;
  for (const auto& p : shipped_scenarios())
    shipped_seeds.insert(config::load_file<ScenarioConfig>(p).seed);
  for (const SuiteEntry& e : suite.entries) {
    auto config = config::load_file<ScenarioConfig>(kScenarios / e.scenario);
    for (std::uint64_t seed : e.seeds) {
      EXPECT_FALSE(shipped_seeds.contains(seed))
          << "held-out seed " << seed << " is also a shipped seed";
      config.seed = seed;
      std::string error;
      EXPECT_NE(make_world(config, e.scenario, &error), nullptr) << error;
    }
  }
}

TEST(Scenarios, SameFileSameBits) {
  const auto config = config::load_file<ScenarioConfig>(kScenarios / "crossroad_signal.yaml");
  std::string error;
  auto a = make_generated_world(config, &error), b = make_generated_world(config, &error);
  ASSERT_TRUE(a && b) << error;
  for (double t = 0; t <= 20.0; t += 0.1) {
    a->advance_to(t);
    b->advance_to(t);
    const auto oa = a->objects(), ob = b->objects();
    ASSERT_EQ(oa.size(), ob.size());
    for (std::size_t i = 0; i < oa.size(); ++i)
      ASSERT_EQ(std::memcmp(&oa[i].box, &ob[i].box, sizeof(msg::Box3)), 0);
  }
}

TEST(Scenarios, BadAgentNamesTheField) {
  auto config = config::load_file<ScenarioConfig>(kScenarios / "t_junction.yaml");
  config.agents[0].from_arm = "north";  // a T-junction has no north arm
  std::string error;
  EXPECT_EQ(make_world(config, "t.yaml", &error), nullptr);
  EXPECT_NE(error.find("agents[0].from_arm"), std::string::npos) << error;
  EXPECT_NE(error.find("east, west, south"), std::string::npos) << error;
  config = config::load_file<ScenarioConfig>(kScenarios / "t_junction.yaml");
  config.agents[2].corner = "ne";
  EXPECT_EQ(make_world(config, "t.yaml", &error), nullptr);
  EXPECT_NE(error.find("agents[2].corner"), std::string::npos) << error;
}

TEST(KinematicBicycle, StraightCircleAndStop) {
  // Straight: 1 s at 10 m/s accelerating 2 m/s^2 covers 11 m.
  BicycleState s = step_bicycle({0, 0, 0, 10}, 2.0, 0.0, 2.8, 1.0);
  EXPECT_NEAR(s.x_m, 11.0, 1e-12);
  EXPECT_NEAR(s.speed_mps, 12.0, 1e-12);
  // Constant steer: a circle of radius L / tan(steer); a full lap returns to the start.
  const double steer = 0.2, radius = 2.8 / std::tan(steer), lap_s = 2 * M_PI * radius / 5.0;
  s = {0, 0, 0, 5};
  for (int i = 0; i < 1000; ++i) s = step_bicycle(s, 0.0, steer, 2.8, lap_s / 1000);
  EXPECT_NEAR(s.x_m, 0.0, 1e-9);
  EXPECT_NEAR(s.y_m, 0.0, 1e-9);
  // A quarter lap ends at (R, R).
  s = step_bicycle({0, 0, 0, 5}, 0.0, steer, 2.8, lap_s / 4);
  EXPECT_NEAR(s.x_m, radius, 1e-9);
  EXPECT_NEAR(s.y_m, radius, 1e-9);
  // Braking stops exactly: 5 m/s at -5 m/s^2 stops after 2.5 m and stays.
  s = step_bicycle({0, 0, 0, 5}, -5.0, 0.0, 2.8, 3.0);
  EXPECT_NEAR(s.x_m, 2.5, 1e-12);
  EXPECT_EQ(s.speed_mps, 0.0);
}

struct NodeFixture : ::testing::Test {
  void SetUp() override {
    config = config::load_file<ScenarioConfig>(kScenarios / "crossroad_signal.yaml");
    config.warmup_s = 5.0;
    std::string error;
    world = make_generated_world(config, &error);
    ASSERT_NE(world, nullptr) << error;
  }
  ScenarioConfig config;
  std::unique_ptr<WorldSource> world;
  SystemClock clock;
  bus::InProcessBus bus{clock};
};

TEST_F(NodeFixture, PublishesClockAndGroundTruthAtTheRate) {
  std::vector<msg::Clock> clocks;
  std::vector<msg::GroundTruth> truths;
  auto s1 = bus.subscribe<msg::Clock>(
      "v2x/clock", bus::QoS::reliable(100),
      [&](const msg::Clock& c, const bus::SampleInfo&) { clocks.push_back(c); });
  auto s2 = bus.subscribe<msg::GroundTruth>(
      "v2x/ground_truth", bus::QoS::reliable(100),
      [&](const msg::GroundTruth& g, const bus::SampleInfo&) { truths.push_back(g); });
  WorldNode node(bus, *world, {});
  const RunResult r = run_world(bus, node, *world, 2.0, {});
  ASSERT_TRUE(r.ok) << r.error;
  while (bus.spin_once(1ms) > 0) {
  }
  ASSERT_EQ(clocks.size(), 21u);  // t = 0.0 ... 2.0
  for (std::size_t k = 0; k < clocks.size(); ++k) {
    EXPECT_EQ(clocks[k].tick, k);
    EXPECT_EQ(clocks[k].sim_time_ns, static_cast<std::int64_t>(k) * 100'000'000);
  }
  ASSERT_EQ(truths.size(), 21u);
  EXPECT_EQ(truths.back().objects, world->objects());  // the last tick is the world now
  EXPECT_EQ(truths.back().stamp_ns, 2'000'000'000);
}

TEST_F(NodeFixture, LockStepWaitsForEveryPeerAndTimesOut) {
  WorldNodeConfig c;
  c.lock_step_nodes = {"fusion"};
  c.lock_step_timeout_s = 0.05;
  WorldNode node(bus, *world, c);
  auto status = bus.advertise<msg::Status>("v2x/status", bus::QoS::reliable());
  // A peer that reports each tick when it sees the clock.
  std::uint64_t seen = 0;
  auto peer = bus.subscribe<msg::Clock>("v2x/clock", bus::QoS::reliable(100),
                                        [&](const msg::Clock& clk, const bus::SampleInfo&) {
                                          msg::Status s;
                                          s.node_name = "fusion";
                                          report_tick(s, clk.tick);
                                          ++seen;
                                          status.publish(s);
                                        });
  node.publish_next_tick();  // tick 0
  EXPECT_FALSE(node.peers_caught_up());
  while (!node.peers_caught_up())
    bus.spin_once(1ms);  // clock delivered, report published, report delivered
  EXPECT_EQ(seen, 1u);
  const RunResult ok = run_world(bus, node, *world, 1.0, {});
  EXPECT_TRUE(ok.ok) << ok.error;
  EXPECT_EQ(node.counters().ticks, 11u);
  // A silent peer: the run stops with a message naming the setting.
  WorldNodeConfig c2 = c;
  c2.lock_step_nodes = {"planner_cav9"};
  WorldNode stuck(bus, *world, c2);
  const RunResult r = run_world(bus, stuck, *world, 1.0, {});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("lock_step_nodes"), std::string::npos) << r.error;
  EXPECT_EQ(stuck.counters().ticks, 1u);
}

TEST_F(NodeFixture, ClosedLoopMovesTheCavAlongItsPlan) {
  WorldNodeConfig c;
  c.closed_loop = true;
  WorldNode node(bus, *world, c);
  auto plans = bus.advertise<msg::Plan>("v2x/plan", bus::QoS::reliable());
  node.publish_next_tick();  // t = 0
  const AgentState start = world->agents().front();
  ASSERT_EQ(start.agent_id, "cav1");
  // cav1 plans constant +1 m/s^2, straight (cav2 gets no plan: it brakes).
  msg::Plan plan;
  plan.ego_id = "cav1";
  for (int k = 0; k < 30; ++k) {
    plan.states.push_back({k * 0.1, 0, 0, 0, 0, 0, 0, 0});
    plan.controls.push_back({1.0, 0.0});
  }
  plans.publish(plan);
  bus.spin_once(1ms);
  for (int k = 0; k < 5; ++k) node.publish_next_tick();  // to t = 0.5
  const AgentState end = world->agents().front();
  BicycleState oracle{start.pose.x_m, start.pose.y_m, start.pose.yaw_rad, start.speed_mps};
  for (int k = 0; k < 5; ++k) oracle = step_bicycle(oracle, 1.0, 0.0, c.wheelbase_m, 0.1);
  EXPECT_NEAR(end.pose.x_m, oracle.x_m, 1e-9);
  EXPECT_NEAR(end.pose.y_m, oracle.y_m, 1e-9);
  EXPECT_NEAR(end.speed_mps, start.speed_mps + 0.5, 1e-9);
  EXPECT_EQ(node.counters().plans_applied, 5u);
  EXPECT_EQ(node.counters().stale_plan_ticks, 5u);  // cav2
}

}  // namespace
}  // namespace cooperrisk::sim

namespace cooperrisk::sim {
namespace {

TEST(Scenarios, ReplayErrorsNameTheKeyAndTheFile) {
  auto config = config::load_file<ScenarioConfig>(kScenarios / "commonroad_peachtree.yaml");
  std::string error;
  ASSERT_NE(make_world(config, (kScenarios / "commonroad_peachtree.yaml").string(), &error),
            nullptr)
      << error;
  config.replay.path = "no_such_file.xml";
  EXPECT_EQ(make_world(config, (kScenarios / "x.yaml").string(), &error), nullptr);
  EXPECT_NE(error.find("replay.path"), std::string::npos) << error;
  EXPECT_NE(error.find("no_such_file.xml"), std::string::npos) << error;
  config.replay.path.clear();
  EXPECT_EQ(make_world(config, "x.yaml", &error), nullptr);
  EXPECT_NE(error.find("replay.path"), std::string::npos) << error;
  config = config::load_file<ScenarioConfig>(kScenarios / "commonroad_peachtree.yaml");
  config.replay.agents[0].take_over_obstacle_id = 999;  // not in the recording
  EXPECT_EQ(make_world(config, (kScenarios / "commonroad_peachtree.yaml").string(), &error),
            nullptr);
  EXPECT_NE(error.find("999"), std::string::npos) << error;
}

}  // namespace
}  // namespace cooperrisk::sim
