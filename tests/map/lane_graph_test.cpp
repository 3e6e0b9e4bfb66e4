#include "cooperrisk/map/lane_graph.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

namespace cooperrisk::map {
namespace {

constexpr double kPi = std::numbers::pi;
using Ids = std::vector<LaneId>;

LaneSpec lane(LaneId id, std::vector<Point2> centre, Ids successors = {},
              TurnType turn = TurnType::kStraight) {
  return LaneSpec{id, std::move(centre), 3.5, turn, std::move(successors), std::nullopt};
}

LaneGraph build(std::vector<LaneSpec> lanes) {
  LaneGraphResult result = LaneGraph::create(std::move(lanes));
  EXPECT_TRUE(result.ok()) << result.error;
  return std::move(*result.graph);
}

void expect_error(std::vector<LaneSpec> lanes, std::vector<CrosswalkSpec> crosswalks,
                  std::vector<Occluder> occluders, const std::string& fragment) {
  const LaneGraphResult result =
      LaneGraph::create(std::move(lanes), std::move(crosswalks), std::move(occluders));
  EXPECT_FALSE(result.ok());
  EXPECT_NE(result.error.find(fragment), std::string::npos)
      << "error '" << result.error << "' lacks '" << fragment << "'";
}

TEST(LaneGraphCreate, ReportsEachValidationError) {
  const std::vector<Point2> line{{0, 0}, {10, 0}};
  expect_error({lane(1, line), lane(1, line)}, {}, {}, "lane 1: duplicate id");
  expect_error({lane(1, line, {99})}, {}, {}, "lane 1: successor 99 does not exist");
  expect_error({lane(1, line, {2, 2}), lane(2, line)}, {}, {},
               "lane 1: successor 2 is listed twice");
  expect_error({lane(4, {{0, 0}})}, {}, {}, "lane 4: centre line needs at least 2");
  expect_error({lane(5, {{1, 1}, {1, 1}})}, {}, {}, "lane 5: centre line");
  expect_error({lane(5, {{1, 1}, {std::nan(""), 1}})}, {}, {}, "lane 5: centre line");
  LaneSpec narrow = lane(6, line);
  narrow.width_m = 0.0;
  expect_error({narrow}, {}, {}, "lane 6: width_m must be positive");
  narrow.width_m = -2.0;
  expect_error({narrow}, {}, {}, "(got -2)");
  narrow.width_m = std::nan("");
  expect_error({narrow}, {}, {}, "lane 6: width_m");
  LaneSpec stop = lane(7, line);
  stop.stop_line_s_m = 12.0;
  expect_error({stop}, {}, {}, "lane 7: stop_line_s_m 12 is outside [0, 10]");
  expect_error({lane(1, line)}, {CrosswalkSpec{3, {{0, 0}, {0, 5}}, -1.0}}, {},
               "crosswalk 3: width_m");
  expect_error({lane(1, line)}, {CrosswalkSpec{3, {{0, 0}}, 3.0}}, {}, "crosswalk 3: centre line");
  expect_error({lane(1, line)},
               {CrosswalkSpec{3, {{0, 0}, {0, 5}}, 3.0}, CrosswalkSpec{3, {{1, 0}, {1, 5}}, 3.0}},
               {}, "crosswalk 3: duplicate id");
  expect_error({lane(1, line)}, {}, {Occluder{8, {{0, 0}, {1, 0}}, 5.0}},
               "occluder 8: polygon needs at least 3 points");
  expect_error({lane(1, line)}, {}, {Occluder{8, {{0, 0}, {1, 0}, {1, 1}}, 0.0}},
               "occluder 8: height_m must be positive");
}

TEST(LaneGraphCreate, DerivesPredecessorsAndKeepsElements) {
  LaneSpec a = lane(3, {{0, 0}, {10, 0}}, {1, 2});
  a.stop_line_s_m = 8.0;
  const LaneGraphResult result = LaneGraph::create(
      {lane(2, {{10, 0}, {20, 0}}), a, lane(1, {{10, 0}, {10, 10}}, {2}, TurnType::kLeft)},
      {CrosswalkSpec{1, {{12, -5}, {12, 5}}, 4.0}},
      {Occluder{1, {{30, 30}, {40, 30}, {40, 40}}, 12.0}});
  ASSERT_TRUE(result.ok()) << result.error;
  const LaneGraph& g = *result.graph;
  EXPECT_TRUE(result.error.empty());
  ASSERT_EQ(g.lanes().size(), 3U);
  EXPECT_EQ(g.lanes().front().id, 1);  // id order
  ASSERT_NE(g.lane(2), nullptr);
  EXPECT_EQ(g.lane(2)->predecessors, (Ids{1, 3}));
  EXPECT_EQ(g.lane(1)->predecessors, (Ids{3}));
  EXPECT_TRUE(g.lane(3)->predecessors.empty());
  EXPECT_EQ(g.lane(1)->turn, TurnType::kLeft);
  EXPECT_EQ(g.lane(3)->stop_line_s_m, 8.0);
  EXPECT_EQ(g.lane(42), nullptr);
  ASSERT_EQ(g.crosswalks().size(), 1U);
  EXPECT_DOUBLE_EQ(g.crosswalks()[0].centre.length_m(), 10.0);
  ASSERT_EQ(g.occluders().size(), 1U);
  EXPECT_DOUBLE_EQ(g.occluders()[0].height_m, 12.0);
}

TEST(LaneGraphQuery, FrenetOnKnownLaneAndUnknownId) {
  const LaneGraph g = build({lane(1, {{0, 0}, {10, 0}, {10, 10}})});
  const auto f = g.frenet(1, {9, 4});
  ASSERT_TRUE(f.has_value());
  EXPECT_DOUBLE_EQ(f->s_m, 14.0);
  EXPECT_DOUBLE_EQ(f->l_m, 1.0);
  EXPECT_FALSE(g.frenet(2, {9, 4}).has_value());
}

TEST(LaneGraphQuery, NearestLaneHeadingHintPicksDirection) {
  // Two opposite lanes on the same centre line (a shared bidirectional lane) and a
  // parallel pair 3.5 m apart.
  const LaneGraph g = build({lane(1, {{0, 0}, {100, 0}}), lane(2, {{100, 0}, {0, 0}}),
                             lane(3, {{0, 50}, {100, 50}}), lane(4, {{100, 53.5}, {0, 53.5}})});
  const auto no_hint = g.nearest_lane({40, 0.2}, 5.0);
  ASSERT_TRUE(no_hint.has_value());
  EXPECT_EQ(no_hint->lane_id, 1);  // exact tie: lower id
  const auto west = g.nearest_lane({40, 0.2}, 5.0, HeadingHint{kPi - 0.1});
  ASSERT_TRUE(west.has_value());
  EXPECT_EQ(west->lane_id, 2);
  EXPECT_DOUBLE_EQ(west->projection.s_m, 60.0);
  EXPECT_DOUBLE_EQ(west->projection.l_m, -0.2);
  const auto east = g.nearest_lane({40, 0.2}, 5.0, HeadingHint{2 * kPi + 0.1});  // wraps
  ASSERT_TRUE(east.has_value());
  EXPECT_EQ(east->lane_id, 1);

  // Closer to lane 3, but driving west: lane 4 matches the hint and wins.
  EXPECT_EQ(g.nearest_lane({40, 51.5}, 5.0)->lane_id, 3);
  EXPECT_EQ(g.nearest_lane({40, 51.5}, 5.0, HeadingHint{-kPi})->lane_id, 4);
  // Lane 4 out of range: fall back to the nearest lane.
  EXPECT_EQ(g.nearest_lane({40, 51.5}, 1.8, HeadingHint{-kPi})->lane_id, 3);
  // Nothing in range.
  EXPECT_FALSE(g.nearest_lane({40, 25}, 5.0).has_value());
  EXPECT_FALSE(g.nearest_lane({40, 25}, -1.0).has_value());
}

// A 4-way crossing seen from the south approach: lane 1 comes north to the junction,
// connectors 11 (straight), 12 (left), 13 (right) lead to exits 21 (north), 22 (west),
// 23 (east). Lane 21 has no successors; 22 and 23 neither.
LaneGraph crossing() {
  return build({lane(1, {{0, -50}, {0, -10}}, {11, 12, 13}),
                lane(11, {{0, -10}, {0, 10}}, {21}, TurnType::kStraight),
                lane(12, {{0, -10}, {0, 0}, {-10, 0}}, {22}, TurnType::kLeft),
                lane(13, {{0, -10}, {10, -10}, {10, 0}}, {23}, TurnType::kRight),
                lane(21, {{0, 10}, {0, 50}}), lane(22, {{-10, 0}, {-50, 0}}),
                lane(23, {{10, 0}, {50, 0}})});
}

TEST(LaneGraphReachable, CrossingBranchesAndCutOff) {
  const LaneGraph g = crossing();
  // 10 m left on lane 1: a 5 m horizon stays on it; exactly 10 m does not enter a connector.
  auto paths = g.reachable_paths(1, 30.0, 5.0);
  ASSERT_EQ(paths.size(), 1U);
  EXPECT_EQ(paths[0].lane_ids, (Ids{1}));
  EXPECT_DOUBLE_EQ(paths[0].length_m, 5.0);
  EXPECT_FALSE(paths[0].dead_end);
  EXPECT_EQ(g.reachable_paths(1, 30.0, 10.0).size(), 1U);

  // 20 m: all three manoeuvres, cut inside the connectors.
  paths = g.reachable_paths(1, 30.0, 20.0);
  ASSERT_EQ(paths.size(), 3U);
  EXPECT_EQ(paths[0].lane_ids, (Ids{1, 11}));
  EXPECT_EQ(paths[1].lane_ids, (Ids{1, 12}));
  EXPECT_EQ(paths[2].lane_ids, (Ids{1, 13}));
  for (const LanePath& p : paths) {
    EXPECT_DOUBLE_EQ(p.length_m, 20.0);
    EXPECT_FALSE(p.dead_end);
  }

  // 65 m from the start of lane 1: 5 m into every exit lane, none exhausted.
  paths = g.reachable_paths(1, 0.0, 65.0);
  ASSERT_EQ(paths.size(), 3U);
  EXPECT_EQ(paths[0].lane_ids, (Ids{1, 11, 21}));
  EXPECT_EQ(paths[1].lane_ids, (Ids{1, 12, 22}));
  EXPECT_EQ(paths[2].lane_ids, (Ids{1, 13, 23}));
  for (const LanePath& p : paths) EXPECT_DOUBLE_EQ(p.length_m, 65.0);

  // Beyond the map: paths end at the exits with the length actually available.
  paths = g.reachable_paths(1, 30.0, 500.0);
  ASSERT_EQ(paths.size(), 3U);
  for (const LanePath& p : paths) {
    EXPECT_TRUE(p.dead_end);
    EXPECT_EQ(p.lane_ids.size(), 3U);
    EXPECT_DOUBLE_EQ(p.length_m, 10.0 + 20.0 + 40.0);
  }

  // s beyond the lane is clamped; a negative distance or unknown lane gives nothing.
  EXPECT_EQ(g.reachable_paths(1, 1e6, 15.0).size(), 3U);
  EXPECT_TRUE(g.reachable_paths(1, 0.0, -1.0).empty());
  EXPECT_TRUE(g.reachable_paths(7, 0.0, 10.0).empty());
}

TEST(LaneGraphReachable, RoundaboutLoopTerminates) {
  // Square ring 101 -> 102 -> 103 -> 104 -> 101 (10 m sides), exit 200 from 102.
  const LaneGraph g = build({lane(101, {{0, 0}, {10, 0}}, {102}),
                             lane(102, {{10, 0}, {10, 10}}, {103, 200}),
                             lane(103, {{10, 10}, {0, 10}}, {104}),
                             lane(104, {{0, 10}, {0, 0}}, {101}), lane(200, {{10, 10}, {30, 10}})});
  const double horizon_m = 1000.0;
  const auto paths = g.reachable_paths(101, 0.0, horizon_m);
  // The exit is taken after every pass of 102 (ends at 20 + 40k m, k = 0..24) plus the
  // path that stays on the ring for the whole horizon.
  ASSERT_EQ(paths.size(), 26U);
  std::size_t ring_only = 0;
  for (const LanePath& p : paths) {
    EXPECT_LE(p.length_m, horizon_m + 1e-9);
    if (p.lane_ids.back() == 200) {
      EXPECT_EQ(p.dead_end, p.length_m < horizon_m);  // the last exit fits exactly
    } else {
      ++ring_only;
      EXPECT_FALSE(p.dead_end);
      EXPECT_NEAR(p.length_m, horizon_m, 1e-9);
      EXPECT_EQ(std::count(p.lane_ids.begin(), p.lane_ids.end(), 101), 25);
    }
  }
  EXPECT_EQ(ring_only, 1U);
  // Depth first, successors in listed order: the first exit comes last.
  EXPECT_EQ(paths.back().lane_ids, (Ids{101, 102, 200}));

  // A ring without exits gives exactly one path.
  const LaneGraph ring = build({lane(1, {{0, 0}, {10, 0}}, {2}), lane(2, {{10, 0}, {0, 0}}, {1})});
  const auto loop = ring.reachable_paths(1, 5.0, 100.0);
  ASSERT_EQ(loop.size(), 1U);
  EXPECT_EQ(loop[0].lane_ids.size(), 11U);  // 5 m on lane 1, then 9.5 lanes of 10 m
  EXPECT_DOUBLE_EQ(loop[0].length_m, 100.0);
}

}  // namespace
}  // namespace cooperrisk::map
