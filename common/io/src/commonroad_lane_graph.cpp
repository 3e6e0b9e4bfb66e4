// Lanelet network -> map::LaneGraph (centre line, width, turn type per lanelet).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "cooperrisk/io/commonroad.hpp"

namespace cooperrisk::io {
namespace {

double distance(const map::Point2& a, const map::Point2& b) {
  return std::hypot(b.x_m - a.x_m, b.y_m - a.y_m);
}

// `count` points at equal arc-length fractions of `line` (first and last kept exactly).
std::vector<map::Point2> resample(const std::vector<map::Point2>& line, std::size_t count) {
  if (line.size() == count) return line;
  std::vector<double> s(line.size(), 0.0);
  for (std::size_t i = 1; i < line.size(); ++i) s[i] = s[i - 1] + distance(line[i - 1], line[i]);
  const double total = s.back();
  std::vector<map::Point2> out;
  out.reserve(count);
  std::size_t seg = 0;
  for (std::size_t k = 0; k < count; ++k) {
    const double target =
        count > 1 ? total * static_cast<double>(k) / static_cast<double>(count - 1) : 0.0;
    while (seg + 2 < line.size() && s[seg + 1] < target) ++seg;
    const double len = s[seg + 1] - s[seg];
    const double t = len > 0.0 ? std::clamp((target - s[seg]) / len, 0.0, 1.0) : 0.0;
    out.push_back({line[seg].x_m + t * (line[seg + 1].x_m - line[seg].x_m),
                   line[seg].y_m + t * (line[seg + 1].y_m - line[seg].y_m)});
  }
  out.back() = line.back();
  return out;
}

double wrap_angle(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

map::TurnType turn_of(const std::vector<map::Point2>& centre) {
  const auto line = map::Polyline::create(centre);
  if (!line) return map::TurnType::kStraight;  // LaneGraph::create reports the centre
  const double change = wrap_angle(line->heading_at(line->length_m()) - line->heading_at(0.0));
  if (change > kStraightHeadingChangeRad) return map::TurnType::kLeft;
  if (change < -kStraightHeadingChangeRad) return map::TurnType::kRight;
  return map::TurnType::kStraight;
}

map::LaneSpec to_lane(const CommonRoadLanelet& lanelet) {
  const std::size_t count = std::max(lanelet.left_bound.size(), lanelet.right_bound.size());
  const auto left = resample(lanelet.left_bound, count);
  const auto right = resample(lanelet.right_bound, count);
  map::LaneSpec lane;
  lane.id = lanelet.id;
  double width_sum = 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    lane.centre.push_back({0.5 * (left[i].x_m + right[i].x_m), 0.5 * (left[i].y_m + right[i].y_m)});
    width_sum += distance(left[i], right[i]);
  }
  lane.width_m = std::max(count > 0 ? width_sum / static_cast<double>(count) : 0.0, kMinLaneWidthM);
  lane.turn = turn_of(lane.centre);
  lane.successors = lanelet.successors;
  return lane;
}

}  // namespace

map::LaneGraphResult to_lane_graph(const CommonRoadScenario& scenario) {
  std::vector<map::LaneSpec> lanes;
  lanes.reserve(scenario.lanelets.size());
  for (const auto& lanelet : scenario.lanelets) {
    if (lanelet.left_bound.empty() || lanelet.right_bound.empty()) {
      return {std::nullopt, "lanelet " + std::to_string(lanelet.id) + ": empty bound"};
    }
    lanes.push_back(to_lane(lanelet));
  }
  return map::LaneGraph::create(std::move(lanes));
}

}  // namespace cooperrisk::io
