// The route a CAV starts on (start_route) and the progress along it that driven_metrics
// reports, on a hand-built junction: an approach lane that branches into a straight and a
// left-turn lane, each with an exit.
#include "cooperrisk/eval/planning_run.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "cooperrisk/planner/mpc.hpp"
#include "cooperrisk/risk/risk_node.hpp"
#include "junction_lane_graph.hpp"

namespace cooperrisk::eval {
namespace {

map::LaneGraph junction() { return test::junction_lane_graph(); }

msg::GroundTruth frame_with(std::int64_t stamp_ns, double x, double y, double yaw = 0.0) {
  msg::GroundTruth g;
  g.stamp_ns = stamp_ns;
  g.frame = static_cast<std::uint64_t>(stamp_ns / 100'000'000);
  msg::GroundTruthObject ego;
  ego.object_id = 7;
  ego.agent_id = "cav1";
  ego.object_class = msg::ObjectClass::kCar;
  ego.box = {x, y, 0.8, 4.5, 1.8, 1.6, yaw};
  g.objects.push_back(ego);
  return g;
}

// The risk service rates severity for an ego at the speed the planners drive up to
// (risk_node.hpp): the two defaults live in two processes' configs and must agree.
TEST(PlanningDefaults, TheMapsRateSeverityAtThePlannersDesiredSpeed) {
  EXPECT_EQ(risk::RiskNodeConfig{}.severity_min_ego_speed_mps,
            planner::MpcConfig{}.desired_speed_mps);
}

TEST(StartRoute, ThePlannersChoiceFromTheFirstPoseAsOnePolyline) {
  const map::LaneGraph lanes = junction();
  const msg::GroundTruth first = frame_with(0, -30.0, 0.4);
  // The scenario's route lanes pick the left turn: lanes 1, 3, 5 joined.
  const auto left = start_route(lanes, first, "cav1", {3, 5});
  ASSERT_TRUE(left.has_value());
  const double arc = 12.0 * 10.0 * 2.0 * std::sin(std::numbers::pi / 40.0);  // 10 chords
  EXPECT_NEAR(left->length_m(), 50.0 + arc + 58.0, 1e-9);
  EXPECT_EQ(left->points().front(), (map::Point2{-50.0, 0.0}));
  EXPECT_EQ(left->points().back(), (map::Point2{12.0, 70.0}));
  // Without route lanes the first candidate (straight): 1, 2, 4.
  const auto straight = start_route(lanes, first, "cav1", {});
  ASSERT_TRUE(straight.has_value());
  EXPECT_NEAR(straight->length_m(), 130.0, 1e-9);
  // An ego absent from the frame, or far from every lane, has none.
  EXPECT_FALSE(start_route(lanes, first, "cav2", {}).has_value());
  EXPECT_FALSE(start_route(lanes, frame_with(0, -30.0, 40.0), "cav1", {}).has_value());
}

TEST(DrivenMetrics, ProgressAlongTheStartRouteOnlyWhereOneIsGiven) {
  const map::LaneGraph lanes = junction();
  // 2 s: 20 m straight on, 2 m of it sideways (a lane change does not count as progress).
  const std::vector<msg::GroundTruth> truth{frame_with(0, -30.0, 0.0),
                                            frame_with(1'000'000'000, -20.0, 2.0),
                                            frame_with(2'000'000'000, -10.0, 2.0)};
  const auto route = start_route(lanes, truth.front(), "cav1", {});
  ASSERT_TRUE(route.has_value());
  const auto with = driven_metrics(truth, {"cav1"}, {{"cav1", *route}});
  ASSERT_EQ(with.count("cav1"), 1U);
  EXPECT_NEAR(*with.at("cav1").route_progress_m, 20.0, 1e-9);
  EXPECT_NEAR(*with.at("cav1").route_progress_mps, 10.0, 1e-9);
  EXPECT_NEAR(with.at("cav1").path_length_m, std::hypot(10.0, 2.0) + 10.0, 1e-9);
  const auto without = driven_metrics(truth, {"cav1", "cav2"});
  ASSERT_EQ(without.size(), 1U);  // cav2 is not in the first frame
  EXPECT_FALSE(without.at("cav1").route_progress_m.has_value());
}

}  // namespace
}  // namespace cooperrisk::eval
