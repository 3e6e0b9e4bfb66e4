// Built-in junction layouts: geometry, connectivity, conflicts, signals, validation.
#include "cooperrisk/sim/layout.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace cooperrisk::sim {
namespace {

Layout build(LayoutKind kind) {
  LayoutConfig c;
  c.kind = kind;
  auto r = build_layout(c, 1);
  EXPECT_TRUE(r.ok()) << r.error;
  return std::move(*r.layout);
}

const Conflict* find_conflict(const Layout& l, map::LaneId a, map::LaneId b) {
  for (const Conflict& c : l.info(a).conflicts) {
    if (c.other == b) return &c;
  }
  return nullptr;
}

TEST(Layout, EveryKindConnectsEveryArmToEveryOtherArm) {
  for (LayoutKind kind :
       {LayoutKind::kCrossroad, LayoutKind::kTJunction, LayoutKind::kRoundabout}) {
    const Layout l = build(kind);
    const std::size_t arms = kind == LayoutKind::kTJunction ? 3 : 4;
    ASSERT_EQ(l.arms.size(), arms);
    for (std::size_t a = 0; a < arms; ++a) {
      EXPECT_EQ(l.destinations(static_cast<int>(a)).size(), arms - 1);
      // Approach and exit lanes are at least 100 m long (the floor).
      EXPECT_GE(l.graph.lane(l.arms[a].approach_lane)->centre.length_m(), 100.0);
      EXPECT_GE(l.graph.lane(l.arms[a].exit_lane)->centre.length_m(), 100.0);
      for (std::size_t b = 0; b < arms; ++b) {
        if (a == b) continue;
        const auto route = l.route(static_cast<int>(a), static_cast<int>(b));
        ASSERT_FALSE(route.empty());
        EXPECT_EQ(route.back(), l.arms[b].exit_lane);
        // Consecutive lanes are successors of each other and join without a gap.
        map::LaneId prev = l.arms[a].approach_lane;
        for (map::LaneId id : route) {
          const map::Lane* p = l.graph.lane(prev);
          EXPECT_NE(std::find(p->successors.begin(), p->successors.end(), id), p->successors.end());
          const auto end = p->centre.points().back();
          const auto start = l.graph.lane(id)->centre.points().front();
          EXPECT_LT(std::hypot(end.x_m - start.x_m, end.y_m - start.y_m), 1e-6);
          prev = id;
        }
      }
    }
    // Buildings at the corners, a crosswalk across every arm crossing both its lanes.
    EXPECT_GE(l.graph.occluders().size(), 4u);
    EXPECT_EQ(l.graph.crosswalks().size(), arms);
    EXPECT_EQ(l.crosswalk_crossings.size(), 2 * arms);
    EXPECT_GE(l.corners.size(), 3u);
  }
}

TEST(Layout, CrossroadConflictsAndPriorities) {
  const Layout l = build(LayoutKind::kCrossroad);
  const int e = l.arm_index("east"), n = l.arm_index("north"), w = l.arm_index("west"),
            s = l.arm_index("south");
  const map::LaneId s_to_n = l.route(s, n).front(), e_to_w = l.route(e, w).front();
  const map::LaneId n_to_s = l.route(n, s).front(), s_to_w = l.route(s, w).front();
  const map::LaneId n_to_w = l.route(n, w).front();
  EXPECT_EQ(l.graph.lane(s_to_w)->turn, map::TurnType::kLeft);
  EXPECT_EQ(l.graph.lane(n_to_w)->turn, map::TurnType::kRight);
  // Crossing straights of different phases: a crossing near the centre, nobody yields
  // (the signal separates them).
  const Conflict* c = find_conflict(l, s_to_n, e_to_w);
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->kind, ConflictKind::kCrossing);
  EXPECT_FALSE(c->yields);
  // S->N runs along x = +1.75 from y = -10; E->W along y = +1.75: they cross at s = 11.75.
  EXPECT_NEAR(c->s_m, 11.75, 1e-6);
  // The permissive left turn yields to the oncoming straight, not the other way round.
  c = find_conflict(l, s_to_w, n_to_s);
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->kind, ConflictKind::kCrossing);
  EXPECT_TRUE(c->yields);
  EXPECT_FALSE(find_conflict(l, n_to_s, s_to_w)->yields);
  // Left and oncoming right merge into the west exit; the left yields.
  c = find_conflict(l, s_to_w, n_to_w);
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->kind, ConflictKind::kMerge);
  EXPECT_TRUE(c->yields);
  // Curve radii: the right turn hugs the corner (about 10 - 1.75 m).
  EXPECT_NEAR(l.info(n_to_w).min_radius_m, 8.25, 0.5);
  EXPECT_TRUE(std::isinf(l.info(s_to_n).min_radius_m));
}

TEST(Layout, RoundaboutEntriesYieldToTheRing) {
  const Layout l = build(LayoutKind::kRoundabout);
  int entries = 0;
  for (const map::Lane& lane : l.graph.lanes()) {
    const LaneInfo& info = l.info(lane.id);
    if (!info.roundabout_entry) continue;
    ++entries;
    bool yields_to_ring = false;
    for (const Conflict& c : info.conflicts) {
      if (c.kind == ConflictKind::kMerge) yields_to_ring = c.yields;
    }
    EXPECT_TRUE(yields_to_ring) << "entry " << lane.id;
  }
  EXPECT_EQ(entries, 4);
  // The island is an occluder; the ring radius sets the curve speed.
  EXPECT_EQ(l.graph.occluders().front().height_m, 2.0);
}

TEST(Layout, SignalPlanHandComputed) {
  SignalPlan p;  // 20 s green, 3 s yellow, 2 s all-red: a 50 s cycle
  EXPECT_EQ(signal_state(p, 0, 0.0), SignalState::kGreen);
  EXPECT_EQ(signal_state(p, 0, 21.0), SignalState::kYellow);
  EXPECT_EQ(signal_state(p, 0, 24.0), SignalState::kRed);
  EXPECT_EQ(signal_state(p, 1, 24.0), SignalState::kRed);  // all-red
  EXPECT_EQ(signal_state(p, 1, 25.0), SignalState::kGreen);
  EXPECT_EQ(signal_state(p, 1, 46.0), SignalState::kYellow);
  EXPECT_EQ(signal_state(p, 0, 50.0), SignalState::kGreen);
  p.offset_s = 25.0;
  EXPECT_EQ(signal_state(p, 1, 0.0), SignalState::kGreen);
}

TEST(Layout, BadConfigNamesTheKey) {
  LayoutConfig c;
  c.lane_width_m = 9.0;
  auto r = build_layout(c, 1);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error.find("layout.lane_width_m"), std::string::npos) << r.error;
  c = LayoutConfig{};
  c.approach_length_m = std::nan("");
  r = build_layout(c, 1);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error.find("approach_length_m"), std::string::npos) << r.error;
}

TEST(Layout, SameSeedSameBuildings) {
  LayoutConfig c;
  const auto a = build_layout(c, 4), b = build_layout(c, 4), d = build_layout(c, 5);
  ASSERT_TRUE(a.ok() && b.ok() && d.ok());
  EXPECT_EQ(a.layout->graph.occluders().front().height_m,
            b.layout->graph.occluders().front().height_m);
  EXPECT_NE(a.layout->graph.occluders().front().height_m,
            d.layout->graph.occluders().front().height_m);
}

}  // namespace
}  // namespace cooperrisk::sim
