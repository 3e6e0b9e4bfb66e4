// The planner node on the in-process bus with hand-built ground truth and risk maps: a
// plan per tick from the ego's state, keyed by ego; the fallback stop without a map, with
// a stale one and with one the bus rejected, and planning again once maps return; a risk
// blob on the route slows or moves the plan; lock-step waits for the risk node's report.
#include "cooperrisk/planner/planner_node.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "cooperrisk/bus/inproc_bus.hpp"
#include "cooperrisk/sim/world_node.hpp"

namespace cooperrisk::planner {
namespace {

constexpr std::int64_t kTick = 100'000'000;  // 10 Hz

msg::GroundTruth truth_at(std::uint64_t tick, double x, double speed) {
  msg::GroundTruth g;
  g.frame = tick;
  g.stamp_ns = static_cast<std::int64_t>(tick) * kTick;
  msg::GroundTruthObject ego;
  ego.object_id = 3;
  ego.agent_id = "cav1";
  ego.box = {x, 0.0, 0.75, 4.8, 1.85, 1.5, 0.0};
  ego.vx_mps = speed;
  g.objects.push_back(ego);
  return g;
}

/// A map of the ego's frame at (ego_x, 0), heading 0: zero, or a blob of `peak` at
/// ego-frame (bx, by) with sigma 3 m, the same at every step.
msg::RiskMap map_at(std::uint64_t tick, double ego_x, double peak = 0.0, double bx = 0.0,
                    double by = 0.0) {
  msg::RiskMap m;
  m.ego_id = "cav1";
  m.stamp_ns = static_cast<std::int64_t>(tick) * kTick;
  m.capture_stamp_ns = m.stamp_ns - 20'000'000;
  m.ego_pose = {ego_x, 0.0, 0.0, 0.0, 0.0, 0.0};
  m.origin_x_m = -70.4;
  m.origin_y_m = -40.0;
  m.cell_size_m = 0.5;
  m.cols = 282;
  m.rows = 160;
  m.step_times_s = {0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0};
  m.encoding = msg::CellEncoding::kFloat32;
  m.cells_f32.resize(m.declared_cells());
  for (std::size_t step = 0; step < m.step_times_s.size(); ++step) {
    for (std::uint32_t r = 0; r < m.rows; ++r) {
      for (std::uint32_t c = 0; c < m.cols; ++c) {
        const double x = m.origin_x_m + (c + 0.5) * m.cell_size_m - bx;
        const double y = m.origin_y_m + (r + 0.5) * m.cell_size_m - by;
        m.cells_f32[(step * m.rows + r) * m.cols + c] =
            static_cast<float>(peak * std::exp(-(x * x + y * y) / 18.0));
      }
    }
  }
  return m;
}

std::optional<std::uint64_t> counter(const msg::Status& s, std::string_view name) {
  for (const msg::Counter& c : s.counters)
    if (c.name == name) return c.value;
  return std::nullopt;
}

struct PlannerNodeFixture : ::testing::Test {
  PlannerNodeFixture() {
    config.ego_id = "cav1";
    config.node_name = "planner_cav1";
    config.mpc.desired_speed_mps = 10.0;
  }
  void make_node() { node.emplace(bus, config, nullptr); }
  void drain() { bus.spin_until_idle(); }

  SystemClock clock;
  bus::InProcessBus bus{clock};
  PlannerNodeConfig config;
  std::optional<PlannerNode> node;
  std::vector<msg::Plan> plans;
  std::vector<msg::Status> statuses;
  bus::Publisher<msg::GroundTruth> truth_pub =
      bus.advertise<msg::GroundTruth>("v2x/ground_truth", bus::QoS::reliable());
  bus::Publisher<msg::RiskMap> map_pub =
      bus.advertise<msg::RiskMap>("v2x/risk_map", bus::QoS::reliable(2));
  bus::Publisher<msg::Status> status_pub =
      bus.advertise<msg::Status>("v2x/status", bus::QoS::reliable());
  bus::Subscription<msg::Plan> plan_sub = bus.subscribe<msg::Plan>(
      "v2x/plan", bus::QoS::latched(1).in_partition(bus::kAnyPartition),
      [this](const msg::Plan& p, const bus::SampleInfo&) { plans.push_back(p); });
  bus::Subscription<msg::Status> status_sub = bus.subscribe<msg::Status>(
      "v2x/status", bus::QoS::reliable(100), [this](const msg::Status& s, const bus::SampleInfo&) {
        if (s.node_name == "planner_cav1") statuses.push_back(s);
      });
};

TEST_F(PlannerNodeFixture, PlansFromTheEgosStateOverAFreshMap) {
  make_node();
  map_pub.publish(map_at(0, 100.0));
  truth_pub.publish(truth_at(0, 100.0, 8.0));
  drain();
  ASSERT_EQ(plans.size(), 1u);
  const msg::Plan& p = plans.back();
  EXPECT_EQ(p.ego_id, "cav1");
  EXPECT_EQ(p.status, msg::PlanStatus::kOk);
  EXPECT_EQ(p.stamp_ns, 0);
  EXPECT_EQ(p.capture_stamp_ns, -20'000'000);
  ASSERT_EQ(p.states.size(), config.mpc.horizon_steps + 1);
  ASSERT_EQ(p.controls.size(), config.mpc.horizon_steps);
  EXPECT_NEAR(p.states[0].x_m, 100.0, 1e-9);
  EXPECT_NEAR(p.states[0].v_mps, 8.0, 1e-9);
  EXPECT_NEAR(p.states[1].t_s, 0.1, 1e-12);
  EXPECT_GT(p.states.back().v_mps, 8.5);  // towards the desired 10 m/s
  EXPECT_GT(p.iterations, 0u);
  EXPECT_GT(p.solve_time_s, 0.0);
  ASSERT_EQ(statuses.size(), 1u);
  EXPECT_EQ(sim::reported_tick(statuses[0]), 0u);
  EXPECT_EQ(counter(statuses[0], "plans"), 1u);
  EXPECT_EQ(counter(statuses[0], "fallbacks"), 0u);
}

TEST_F(PlannerNodeFixture, FallsBackToAStopWithoutFreshMapsAndResumesWhenTheyReturn) {
  config.max_input_age_s = 0.5;
  make_node();
  truth_pub.publish(truth_at(0, 0.0, 10.0));  // no map yet
  drain();
  ASSERT_EQ(plans.size(), 1u);
  EXPECT_EQ(plans.back().status, msg::PlanStatus::kFallback);
  for (std::size_t k = 0; k < plans.back().controls.size(); ++k)
    EXPECT_NEAR(plans.back().controls[k].accel_mps2, -config.fallback_decel_mps2, 1e-9);
  map_pub.publish(map_at(1, 1.0));
  truth_pub.publish(truth_at(1, 1.0, 10.0));
  drain();
  EXPECT_EQ(plans.back().status, msg::PlanStatus::kOk);
  // The map gets older than 0.5 s: fallback again (the risk service went quiet).
  truth_pub.publish(truth_at(7, 7.0, 10.0));
  drain();
  EXPECT_EQ(plans.back().status, msg::PlanStatus::kFallback);
  // A map with a NaN cell never reaches the node (the bus drops it, counted): still a
  // fallback, never a plan over a silently zeroed cell.
  msg::RiskMap bad = map_at(8, 8.0);
  bad.cells_f32[1234] = std::numeric_limits<float>::quiet_NaN();
  map_pub.publish(bad);
  truth_pub.publish(truth_at(8, 8.0, 10.0));
  drain();
  EXPECT_EQ(plans.back().status, msg::PlanStatus::kFallback);
  EXPECT_EQ(counter(statuses.back(), "bus_rejected.v2x/risk_map"), 1u);
  EXPECT_EQ(counter(statuses.back(), "fallbacks"), 3u);
  map_pub.publish(map_at(9, 9.0));
  truth_pub.publish(truth_at(9, 9.0, 10.0));
  drain();
  EXPECT_EQ(plans.back().status, msg::PlanStatus::kOk);
}

TEST_F(PlannerNodeFixture, ARiskBlobOnTheRouteSlowsOrMovesThePlan) {
  make_node();
  map_pub.publish(map_at(0, 0.0));
  truth_pub.publish(truth_at(0, 0.0, 10.0));
  drain();
  ASSERT_EQ(plans.size(), 1u);
  const msg::Plan free = plans.back();
  // 20 m ahead, half a metre right of the path.
  map_pub.publish(map_at(1, 0.0, 60.0, 20.0, -0.5));
  truth_pub.publish(truth_at(1, 0.0, 10.0));
  drain();
  ASSERT_EQ(plans.size(), 2u);
  const msg::Plan& risky = plans.back();
  double max_left = 0.0;
  for (const msg::PlanState& s : risky.states) max_left = std::max(max_left, s.l_m);
  EXPECT_TRUE(risky.states.back().s_m < free.states.back().s_m - 2.0 || max_left > 1.0)
      << "end s " << risky.states.back().s_m << " vs " << free.states.back().s_m << ", max l "
      << max_left;
  auto cost = [](const msg::Plan& p, const std::string& name) {
    for (const msg::CostTerm& c : p.costs)
      if (c.name == name) return c.value;
    return std::numeric_limits<double>::quiet_NaN();
  };
  EXPECT_GT(cost(risky, "risk"), 0.0);
  EXPECT_NEAR(cost(free, "risk"), 0.0, 1e-9);
  EXPECT_NEAR(cost(risky, "total"),
              cost(risky, "risk") + cost(risky, "tracking") + cost(risky, "effort"), 1e-9);
  EXPECT_FALSE(std::isnan(cost(risky, "route.straight")));
}

TEST_F(PlannerNodeFixture, AnalyticInputPlansOverTheFieldOfThePredictions) {
  config.risk_input = RiskInput::kAnalytic;
  make_node();
  auto predictions_pub = bus.advertise<msg::PredictionSet>("v2x/predictions", bus::QoS::reliable());
  // A car standing 20 m ahead in the ego's lane (ego frame = world frame here); the ego
  // at 6 m/s can stop 6 m after it starts braking.
  msg::PredictionSet set;
  set.ego_id = "cav1";
  set.stamp_ns = 0;
  set.ego_pose = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  msg::ObjectPrediction car;
  car.track_id = 5;
  car.object_class = msg::ObjectClass::kCar;
  msg::PredictedMode stay;
  stay.weight = 1.0;
  for (int k = 1; k <= 6; ++k) stay.steps.push_back({0.5 * k, 20.0, 0.0, 0.3, 0.3, 0.0, 0.0, 0.0});
  car.modes.push_back(stay);
  set.objects.push_back(car);
  predictions_pub.publish(set);
  truth_pub.publish(truth_at(0, 0.0, 6.0));
  drain();
  ASSERT_EQ(plans.size(), 1u);
  const msg::Plan& p = plans.back();
  EXPECT_EQ(p.status, msg::PlanStatus::kOk);
  // The risk-blind plan would reach 10 m/s and x = 27 m: through the car. This one never
  // overlaps it (boxes 4.8 x 1.85: centres closer than that in x and y).
  for (const msg::PlanState& st : p.states) {
    EXPECT_FALSE(std::abs(st.x_m - 20.0) < 4.8 && std::abs(st.y_m) < 1.85)
        << "t " << st.t_s << ": (" << st.x_m << ", " << st.y_m << ")";
  }
  EXPECT_EQ(counter(statuses.back(), "inputs"), 1u);
}

TEST_F(PlannerNodeFixture, LockStepWaitsForTheRiskNodesReport) {
  config.wait_for = {"risk"};
  make_node();
  map_pub.publish(map_at(0, 0.0));
  truth_pub.publish(truth_at(0, 0.0, 10.0));
  drain();
  EXPECT_TRUE(plans.empty());
  msg::Status risk;
  risk.node_name = "risk";
  sim::report_tick(risk, 0);
  status_pub.publish(risk);
  drain();
  ASSERT_EQ(plans.size(), 1u);
  EXPECT_EQ(node->last_tick(), 0u);
  // A re-sent tick is answered with the same report, not planned again.
  truth_pub.publish(truth_at(0, 0.0, 10.0));
  drain();
  EXPECT_EQ(plans.size(), 1u);
  EXPECT_EQ(statuses.size(), 2u);
}

// Over DDS the risk node's report can arrive before the map it announces: with
// await_input_s the tick waits for its own map and plans over it (no fallback); when the
// map never comes, the tick is planned as a fallback once await_input_s has passed.
TEST_F(PlannerNodeFixture, LockStepAwaitsTheTicksOwnMapAfterTheReport) {
  config.wait_for = {"risk"};
  config.await_input_s = 0.05;
  make_node();
  const auto report = [&](std::uint64_t tick) {
    msg::Status risk;
    risk.node_name = "risk";
    sim::report_tick(risk, tick);
    status_pub.publish(risk);
  };
  truth_pub.publish(truth_at(0, 0.0, 10.0));
  report(0);
  drain();
  node->poll();
  EXPECT_TRUE(plans.empty()) << "planned before its map arrived";
  map_pub.publish(map_at(0, 0.0));
  drain();
  ASSERT_EQ(plans.size(), 1u);
  EXPECT_EQ(plans[0].status, msg::PlanStatus::kOk);

  // Tick 1: the report comes, its map never does; tick 0's map is still fresh enough
  // for an OK plan, but only after the wait, which is counted.
  truth_pub.publish(truth_at(1, 1.0, 10.0));
  report(1);
  drain();
  node->poll();
  EXPECT_EQ(plans.size(), 1u);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (plans.size() < 2 && std::chrono::steady_clock::now() < deadline) {
    node->poll();
    drain();
  }
  ASSERT_EQ(plans.size(), 2u);
  EXPECT_EQ(plans[1].status, msg::PlanStatus::kOk);
  EXPECT_EQ(node->counters().input_wait_timeouts, 1u);
  EXPECT_EQ(node->counters().wait_timeouts, 0u);
  EXPECT_EQ(counter(statuses.back(), "input_wait_timeouts"), 1u);
}

TEST_F(PlannerNodeFixture, AMissingEgoIsCountedAndNothingIsPublished) {
  make_node();
  msg::GroundTruth g = truth_at(0, 0.0, 5.0);
  g.objects[0].agent_id = "cav2";
  truth_pub.publish(g);
  drain();
  EXPECT_TRUE(plans.empty());
  ASSERT_EQ(statuses.size(), 1u);
  EXPECT_EQ(counter(statuses[0], "ego_missing"), 1u);
  EXPECT_EQ(statuses[0].health, msg::Health::kDegraded);
}

TEST(PlannerNodeConfig, BadValuesAreRejectedWithTheKey) {
  PlannerNodeConfig config;
  EXPECT_NE(validate(config)->find("ego_id"), std::string::npos);
  config.ego_id = "cav1";
  config.max_input_age_s = -1;
  EXPECT_NE(validate(config)->find("max_input_age_s"), std::string::npos);
  config.max_input_age_s = 1;
  config.await_input_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(validate(config)->find("await_input_s"), std::string::npos);
  config.await_input_s = 0;
  config.mpc.dt_s = 0;
  EXPECT_NE(validate(config)->find("mpc.dt_s"), std::string::npos);
}

}  // namespace
}  // namespace cooperrisk::planner
