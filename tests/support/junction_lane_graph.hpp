#pragma once
// A hand-built junction for the route tests: an approach lane 1 ((-50, 0) -> (0, 0), stop
// line at its start) that branches into a straight lane 2 ((0, 0) -> (20, 0)) and a
// left-turn arc 3 (radius 12 m, 10 chords, (0, 0) -> (12, 12)), with exits 4
// ((20, 0) -> (80, 0)) and 5 ((12, 12) -> (12, 70)). Lanes 3.5 m wide.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "cooperrisk/map/lane_graph.hpp"

namespace cooperrisk::test {

inline map::LaneGraph junction_lane_graph() {
  using map::TurnType;
  std::vector<map::LaneSpec> lanes;
  lanes.push_back({1, {{-50, 0}, {0, 0}}, 3.5, TurnType::kStraight, {2, 3}, 0.0});
  lanes.push_back({2, {{0, 0}, {20, 0}}, 3.5, TurnType::kStraight, {4}, std::nullopt});
  std::vector<map::Point2> arc;
  for (int i = 0; i <= 10; ++i) {
    const double a = -std::numbers::pi / 2 + std::numbers::pi / 2 * i / 10;
    arc.push_back({12 * std::cos(a), 12 + 12 * std::sin(a)});
  }
  lanes.push_back({3, arc, 3.5, TurnType::kLeft, {5}, std::nullopt});
  lanes.push_back({4, {{20, 0}, {80, 0}}, 3.5, TurnType::kStraight, {}, std::nullopt});
  lanes.push_back({5, {{12, 12}, {12, 70}}, 3.5, TurnType::kStraight, {}, std::nullopt});
  auto result = map::LaneGraph::create(std::move(lanes));
  EXPECT_TRUE(result.ok()) << result.error;
  return std::move(*result.graph);
}

}  // namespace cooperrisk::test
