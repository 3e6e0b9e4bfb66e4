// The built-in traffic: collision-free, on the lanes, human speeds and accelerations,
// obeying stop lines, deterministic, and dense enough.
#include "cooperrisk/sim/traffic_sim.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <set>

namespace cooperrisk::sim {
namespace {

struct Corner {
  double x, y;
};

std::array<Corner, 4> corners(const ParticipantState& p) {
  const double c = std::cos(p.yaw_rad), s = std::sin(p.yaw_rad);
  const double hl = p.length_m / 2, hw = p.width_m / 2;
  std::array<Corner, 4> out;
  const double sx[] = {1, 1, -1, -1}, sy[] = {1, -1, -1, 1};
  for (int i = 0; i < 4; ++i) {
    out[i] = {p.x_m + c * hl * sx[i] - s * hw * sy[i], p.y_m + s * hl * sx[i] + c * hw * sy[i]};
  }
  return out;
}

// Separating-axis test for two oriented rectangles (touching does not count).
bool overlap(const ParticipantState& a, const ParticipantState& b) {
  if (std::hypot(a.x_m - b.x_m, a.y_m - b.y_m) > (a.length_m + b.length_m)) return false;
  const auto ca = corners(a), cb = corners(b);
  for (const double yaw : {a.yaw_rad, a.yaw_rad + M_PI / 2, b.yaw_rad, b.yaw_rad + M_PI / 2}) {
    const double ax = std::cos(yaw), ay = std::sin(yaw);
    double amin = 1e18, amax = -1e18, bmin = 1e18, bmax = -1e18;
    for (const Corner& c : ca) {
      amin = std::min(amin, c.x * ax + c.y * ay);
      amax = std::max(amax, c.x * ax + c.y * ay);
    }
    for (const Corner& c : cb) {
      bmin = std::min(bmin, c.x * ax + c.y * ay);
      bmax = std::max(bmax, c.x * ax + c.y * ay);
    }
    if (amax <= bmin || bmax <= amin) return false;
  }
  return true;
}

TEST(Overlap, HandComputedCases) {
  ParticipantState a;
  a.length_m = 4;
  a.width_m = 2;
  ParticipantState b = a;
  b.x_m = 3.9;
  EXPECT_TRUE(overlap(a, b));
  b.x_m = 4.1;
  EXPECT_FALSE(overlap(a, b));
  b.x_m = 2.5;  // rotated 90 degrees: extends 2 m along x from its centre
  b.yaw_rad = M_PI / 2;
  b.x_m = 3.1;
  EXPECT_FALSE(overlap(a, b));
  b.x_m = 2.9;
  EXPECT_TRUE(overlap(a, b));
  // 45 degrees off the corner (2, 1): b's near edge is the line x + y = 2 * 3 - 2.
  b.x_m = 3.0;
  b.y_m = 3.0;
  b.yaw_rad = M_PI / 4;
  EXPECT_FALSE(overlap(a, b));
  b.x_m = 2.6;  // x + y = 3.2 - 2 < 3 = x + y at a's corner: the corner is inside b
  b.y_m = 2.6;
  EXPECT_TRUE(overlap(a, b));
}

struct Case {
  const char* name;
  LayoutKind kind;
  JunctionControl control;
};

class TrafficTest : public ::testing::TestWithParam<Case> {
 protected:
  static Layout make_layout(const Case& c) {
    LayoutConfig lc;
    lc.kind = c.kind;
    lc.control = c.control;
    // Long arms hold the vehicles of the densest scenes (three arms need longer ones).
    lc.approach_length_m = c.kind == LayoutKind::kTJunction ? 250.0 : 200.0;
    auto r = build_layout(lc, 7);
    EXPECT_TRUE(r.ok()) << r.error;
    return std::move(*r.layout);
  }
};

// 120 s at the highest density the issue asks for (it builds up over the first minute):
// nobody overlaps, everyone stays on a lane, speeds and accelerations stay human, nobody
// runs a stop line, traffic and pedestrians get through.
TEST_P(TrafficTest, TwoMinutesDenseTrafficIsCollisionFreeAndHuman) {
  const Layout layout = make_layout(GetParam());
  TrafficConfig tc;
  tc.target_participants = 100;
  tc.arrival_rate_per_arm_hz = 0.6;  // saturating demand: queues fill the arms
  TrafficSim sim(layout, tc, 11);
  sim.populate();
  std::size_t max_present = 0;
  double max_speed = 0, min_accel = 0, max_accel = 0;
  std::map<std::uint32_t, std::set<map::LaneId>> lanes_used;
  const double dt = 0.1;
  for (int tick = 0; tick < 1200; ++tick) {
    sim.run_until((tick + 1) * dt);
    const auto ps = sim.participants();
    if (tick >= 600) max_present = std::max(max_present, ps.size());
    for (std::size_t i = 0; i < ps.size(); ++i) {
      const ParticipantState& p = ps[i];
      ASSERT_TRUE(std::isfinite(p.x_m) && std::isfinite(p.y_m) && std::isfinite(p.speed_mps));
      for (std::size_t j = i + 1; j < ps.size(); ++j) {
        ASSERT_FALSE(overlap(p, ps[j]))
            << GetParam().name << " t=" << sim.time_s() << " ids " << p.id << " (lane " << p.lane_id
            << " s " << p.s_m << ") and " << ps[j].id << " (lane " << ps[j].lane_id << " s "
            << ps[j].s_m << ")";
      }
      if (p.object_class == msg::ObjectClass::kPedestrian) continue;
      // On the lane geometry: the centre sits on the lane's centre line (plus the
      // cyclists' keep-right offset).
      const auto pr = layout.graph.frenet(p.lane_id, {p.x_m, p.y_m});
      ASSERT_TRUE(pr.has_value());
      ASSERT_NEAR(pr->l_m, p.lateral_m, 0.05) << "id " << p.id;
      lanes_used[p.id].insert(p.lane_id);
      max_speed = std::max(max_speed, p.speed_mps);
      min_accel = std::min(min_accel, p.accel_mps2);
      max_accel = std::max(max_accel, p.accel_mps2);
    }
  }
  EXPECT_EQ(sim.counters().stop_line_overruns, 0u);
  EXPECT_GE(max_present, 80u) << "density";
  EXPECT_LE(max_speed, 13.9 * 1.5 + 0.1);
  EXPECT_GE(min_accel, -kMaxBrakingMps2);
  EXPECT_LE(max_accel, 1.5 + 1e-9);
  EXPECT_GT(sim.counters().vehicles_finished, 20u) << "traffic flows through";
  EXPECT_GT(sim.counters().pedestrians_finished, 3u) << "pedestrians cross";
}

INSTANTIATE_TEST_SUITE_P(
    Layouts, TrafficTest,
    ::testing::Values(Case{"crossroad_signal", LayoutKind::kCrossroad, JunctionControl::kSignal},
                      Case{"crossroad_stop", LayoutKind::kCrossroad, JunctionControl::kAllWayStop},
                      Case{"t_junction", LayoutKind::kTJunction, JunctionControl::kSignal},
                      Case{"roundabout", LayoutKind::kRoundabout, JunctionControl::kSignal}),
    [](const auto& test) { return std::string(test.param.name); });

}  // namespace
}  // namespace cooperrisk::sim

namespace cooperrisk::sim {
namespace {

TEST(TrafficDeterminism, SameSeedSameBitsDifferentSeedDifferentTraffic) {
  LayoutConfig lc;
  const auto layout = build_layout(lc, 3);
  ASSERT_TRUE(layout.ok());
  TrafficConfig tc;
  tc.target_participants = 60;
  auto run = [&](std::uint64_t seed) {
    TrafficSim sim(*layout.layout, tc, seed);
    sim.populate();
    sim.run_until(30.0);
    return sim.participants();
  };
  const auto a = run(5), b = run(5), c = run(6);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].id, b[i].id);
    // Bit-identical, not merely close.
    EXPECT_EQ(std::memcmp(&a[i].x_m, &b[i].x_m, sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(&a[i].y_m, &b[i].y_m, sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(&a[i].speed_mps, &b[i].speed_mps, sizeof(double)), 0);
  }
  bool differs = a.size() != c.size();
  for (std::size_t i = 0; !differs && i < a.size(); ++i) differs = a[i].x_m != c[i].x_m;
  EXPECT_TRUE(differs);
}

// Every vehicle that left a stop-sign approach stood still at its stop line first.
TEST(TrafficRules, StopSignMeansFullStop) {
  LayoutConfig lc;
  lc.kind = LayoutKind::kTJunction;
  const auto built = build_layout(lc, 3);
  ASSERT_TRUE(built.ok());
  const Layout& layout = *built.layout;
  TrafficConfig tc;
  tc.target_participants = 30;
  TrafficSim sim(layout, tc, 9);
  sim.populate();
  const int minor = layout.arm_index("south");
  ASSERT_GE(minor, 0);
  const map::LaneId approach = layout.arms[static_cast<std::size_t>(minor)].approach_lane;
  const double stop_s = *layout.graph.lane(approach)->stop_line_s_m;
  std::map<std::uint32_t, bool> stopped;  // on the minor approach: has it stood at the line?
  int checked = 0;
  for (int tick = 0; tick < 3000; ++tick) {
    sim.run_until((tick + 1) * 0.1);
    for (const ParticipantState& p : sim.participants()) {
      if (p.lane_id == approach) {
        if (p.speed_mps < 0.3 && stop_s - (p.s_m + p.length_m / 2) < 2.5) stopped[p.id] = true;
        stopped.try_emplace(p.id, false);
      } else if (auto it = stopped.find(p.id); it != stopped.end()) {
        EXPECT_TRUE(it->second) << "vehicle " << p.id << " rolled through the stop sign";
        stopped.erase(it);
        ++checked;
      }
    }
  }
  EXPECT_GE(checked, 5) << "minor-road vehicles got through";
}

TEST(TrafficRules, SameApproachGoesSeveralWays) {
  LayoutConfig lc;
  const auto built = build_layout(lc, 3);
  ASSERT_TRUE(built.ok());
  const Layout& layout = *built.layout;
  TrafficConfig tc;
  tc.target_participants = 60;
  TrafficSim sim(layout, tc, 21);
  sim.populate();
  const int south = layout.arm_index("south");
  const map::LaneId approach = layout.arms[static_cast<std::size_t>(south)].approach_lane;
  std::map<std::uint32_t, bool> seen_on_approach;
  std::map<map::TurnType, int> turns;
  for (int tick = 0; tick < 1800; ++tick) {
    sim.run_until((tick + 1) * 0.1);
    for (const ParticipantState& p : sim.participants()) {
      if (p.lane_id == approach) seen_on_approach[p.id] = true;
      const LaneInfo& info = layout.info(p.lane_id == 0 ? approach : p.lane_id);
      if (p.lane_id != 0 && info.role == LaneRole::kInternal && seen_on_approach.erase(p.id) > 0) {
        ++turns[layout.graph.lane(p.lane_id)->turn];
      }
    }
  }
  // The same approach goes straight, left and right (multi-modal futures).
  EXPECT_GE(turns[map::TurnType::kStraight], 3);
  EXPECT_GE(turns[map::TurnType::kLeft], 1);
  EXPECT_GE(turns[map::TurnType::kRight], 1);
}

}  // namespace
}  // namespace cooperrisk::sim
