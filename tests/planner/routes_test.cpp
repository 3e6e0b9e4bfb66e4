// Route candidates on a hand-built junction: an approach lane that branches into a
// straight and a left-turn lane, each with an exit; names, lanes, paths and the choice
// by name, by the scenario's lanes and by default.
#include "cooperrisk/planner/routes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "junction_lane_graph.hpp"

namespace cooperrisk::planner {
namespace {

map::LaneGraph junction() { return test::junction_lane_graph(); }

TEST(Routes, EveryBranchIsACandidateNamedByItsTurn) {
  const map::LaneGraph lanes = junction();
  std::string error;
  const auto routes = route_candidates(lanes, {-30.0, 0.4, 0.0, 10.0}, {}, &error);
  ASSERT_EQ(routes.size(), 2u) << error;
  EXPECT_EQ(routes[0].name, "straight");
  EXPECT_EQ(routes[0].lane_ids, (std::vector<map::LaneId>{1, 2, 4}));
  EXPECT_EQ(routes[1].name, "left");
  EXPECT_EQ(routes[1].lane_ids, (std::vector<map::LaneId>{1, 3, 5}));
  // The paths start at the ego's lane and follow its branch: 60 m along, the straight
  // one is at (10, 0) and the left one has turned north.
  const PathCoordinates ego = routes[1].path.project(-30.0, 0.4);
  EXPECT_NEAR(ego.s_m, 20.0, 1e-6);
  EXPECT_NEAR(ego.l_m, 0.4, 1e-6);
  EXPECT_NEAR(routes[0].path.at(60.0).y_m, 0.0, 1e-6);
  EXPECT_NEAR(routes[1].path.at(50.0 + 6 * std::numbers::pi + 10.0).x_m, 12.0, 0.05);
  EXPECT_NEAR(routes[1].path.at(50.0 + 6 * std::numbers::pi + 10.0).heading_rad,
              std::numbers::pi / 2, 0.01);
}

TEST(Routes, ChoiceByNameThenScenarioLanesThenFirst) {
  const map::LaneGraph lanes = junction();
  std::string error;
  const auto routes = route_candidates(lanes, {-30.0, 0.0, 0.0, 10.0}, {}, &error);
  ASSERT_EQ(routes.size(), 2u);
  EXPECT_EQ(choose_route(routes, "left", {}), 1u);
  EXPECT_EQ(choose_route(routes, "", {3, 5}), 1u);  // the scenario's left turn
  EXPECT_EQ(choose_route(routes, "", {2, 4}), 0u);
  EXPECT_EQ(choose_route(routes, "", {}), 0u);
  EXPECT_EQ(choose_route(routes, "right", {3}), 1u);  // no such name: the lanes decide
  EXPECT_FALSE(choose_route({}, "", {}));
}

TEST(Routes, PastTheSplitPointTheEgoIsOnEveryBranch) {
  // 1 m into the junction the straight lane 2 is 0 m away and the left-turn arc 3 (its
  // first chord) 8 cm: nearest_lane alone says lane 2, and the left turn (the scenario's route) would
  // be lost until the ego had drifted onto the arc.
  const map::LaneGraph lanes = junction();
  std::string error;
  const auto routes = route_candidates(lanes, {1.0, 0.0, 0.0, 10.0}, {}, &error);
  ASSERT_EQ(routes.size(), 2u) << error;
  EXPECT_EQ(routes[0].lane_ids, (std::vector<map::LaneId>{2, 4}));
  EXPECT_EQ(routes[1].lane_ids, (std::vector<map::LaneId>{3, 5}));
  EXPECT_EQ(routes[1].name, "left");
  EXPECT_EQ(choose_route(routes, "", {3, 5}), 1u);
  // Clearly on the arc (5 m along it) only the left turn remains.
  const double a = -std::numbers::pi / 2 + 5.0 / 12.0;
  const auto on_arc = route_candidates(
      lanes, {12 * std::cos(a), 12 + 12 * std::sin(a), 5.0 / 12.0, 10.0}, {}, &error);
  ASSERT_EQ(on_arc.size(), 1u);
  EXPECT_EQ(on_arc[0].name, "left");
}

TEST(Routes, NoLaneNearTheEgoIsAnError) {
  const map::LaneGraph lanes = junction();
  std::string error;
  EXPECT_TRUE(route_candidates(lanes, {-30.0, 30.0, 0.0, 10.0}, {}, &error).empty());
  EXPECT_NE(error.find("no lane"), std::string::npos) << error;
}

}  // namespace
}  // namespace cooperrisk::planner
