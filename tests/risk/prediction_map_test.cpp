// The map predictor on the built-in junctions and hand-built maps: turn modes on the
// right lanes, crosswalk modes, the ego-frame transform, the free-motion fallback, and
// scene-consistent joint modes in a conflict.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "cooperrisk/prediction/map_predictor.hpp"
#include "cooperrisk/sim/layout.hpp"

namespace cooperrisk::prediction {
namespace {

constexpr std::int64_t kStampNs = 50'000'000'000;
constexpr std::int64_t kHalfSecondNs = 500'000'000;

const sim::Layout& crossroad() {
  static const sim::Layout layout = *sim::build_layout(sim::LayoutConfig{}, 1).layout;
  return layout;
}

// World-frame object at (x, y) heading h at `speed`, with a constant-velocity history.
msg::TrackedObject object_at(std::uint32_t id, msg::ObjectClass c, double x, double y, double h,
                             double speed) {
  msg::TrackedObject o;
  o.track_id = id;
  o.object_class = c;
  const bool ped = c == msg::ObjectClass::kPedestrian;
  o.box = {x, y, 0.8, ped ? 0.6 : 4.6, ped ? 0.6 : 1.9, 1.6, h};
  o.vx_mps = speed * std::cos(h);
  o.vy_mps = speed * std::sin(h);
  for (int k = 4; k >= 0; --k) {
    const double t = -0.5 * k;
    o.history.push_back(
        {kStampNs - k * kHalfSecondNs, x + o.vx_mps * t, y + o.vy_mps * t, h, o.vx_mps, o.vy_mps});
  }
  return o;
}

// The same object expressed in the ego frame of `ego` (history included).
msg::TrackedObject to_ego(msg::TrackedObject o, const msg::Pose3& ego) {
  const double c = std::cos(ego.yaw_rad);
  const double s = std::sin(ego.yaw_rad);
  auto point = [&](double& x, double& y) {
    const double dx = x - ego.x_m;
    const double dy = y - ego.y_m;
    x = c * dx + s * dy;
    y = -s * dx + c * dy;
  };
  auto vector = [&](double& x, double& y) {
    const double vx = x;
    x = c * vx + s * y;
    y = -s * vx + c * y;
  };
  point(o.box.x_m, o.box.y_m);
  o.box.yaw_rad -= ego.yaw_rad;
  vector(o.vx_mps, o.vy_mps);
  for (msg::TrackState& h : o.history) {
    point(h.x_m, h.y_m);
    h.yaw_rad -= ego.yaw_rad;
    vector(h.vx_mps, h.vy_mps);
  }
  return o;
}

map::Point2 to_world(const msg::PredictedStep& s, const msg::Pose3& ego) {
  const double c = std::cos(ego.yaw_rad);
  const double sn = std::sin(ego.yaw_rad);
  return {c * s.x_m - sn * s.y_m + ego.x_m, sn * s.x_m + c * s.y_m + ego.y_m};
}

MapConfig marginal_config() {
  MapConfig c;
  c.scene.enabled = false;
  return c;
}

PredictionResult predict(const std::vector<msg::TrackedObject>& objects, const map::LaneGraph* g,
                         const MapConfig& config, const msg::Pose3& ego = {}) {
  PredictionInput in;
  in.ego_id = "cav1";
  in.stamp_ns = kStampNs;
  in.ego_pose = ego;
  in.objects = objects;
  in.lanes = g;
  return MapPredictor(config).predict(in);
}

// Smallest distance from `p` to the centre lines of `lanes`.
double distance_to(const map::LaneGraph& g, const std::vector<map::LaneId>& lanes, map::Point2 p) {
  double best = 1e9;
  for (const map::LaneId id : lanes)
    best = std::min(best, g.lane(id)->centre.project(p).distance_m);
  return best;
}

TEST(MapPredictorTest, VehicleApproachingTheJunctionGetsTurnModesOnTheRightLanes) {
  const sim::Layout& layout = crossroad();
  const int south = layout.arm_index("south");
  const map::Lane& approach = *layout.graph.lane(layout.arms[south].approach_lane);
  const double s = approach.centre.length_m() - 8.0;
  const map::Point2 p = approach.centre.point_at(s);
  const msg::Pose3 ego{12.0, -40.0, 0.0, 0.0, 0.0, 0.4};  // not the world frame
  const std::vector<msg::TrackedObject> objects = {to_ego(
      object_at(1, msg::ObjectClass::kCar, p.x_m, p.y_m, approach.centre.heading_at(s), 6.0), ego)};
  const PredictionResult r = predict(objects, &layout.graph, marginal_config(), ego);
  ASSERT_TRUE(r.error.empty()) << r.error;
  const auto& modes = r.set.objects.at(0).modes;
  for (const int dest : layout.destinations(south)) {
    const std::vector<map::LaneId> route = layout.route(south, dest);
    double best = 1e9;
    double weight = 0.0;
    for (const msg::PredictedMode& m : modes) {
      const double d = distance_to(layout.graph, route, to_world(m.steps.back(), ego));
      if (d < best) {
        best = d;
        weight = m.weight;
      }
    }
    EXPECT_LT(best, 0.5) << "no mode ends on the route to " << layout.arms[dest].name;
    EXPECT_GT(weight, 0.05) << layout.arms[dest].name;
  }
}

TEST(MapPredictorTest, VehicleInsideALeftTurnIsPredictedTurningLeft) {
  const sim::Layout& layout = crossroad();
  const int south = layout.arm_index("south");
  const int west = layout.arm_index("west");
  const map::Lane& left = *layout.graph.lane(layout.route(south, west).front());
  ASSERT_EQ(left.turn, map::TurnType::kLeft);
  const double s = 0.45 * left.centre.length_m();
  const map::Point2 p = left.centre.point_at(s);
  msg::TrackedObject o =
      object_at(1, msg::ObjectClass::kCar, p.x_m, p.y_m, left.centre.heading_at(s), 5.0);
  // Its history turned with the lane: yaw 1 s ago = the lane heading 5 m back.
  for (std::size_t k = 0; k < o.history.size(); ++k) {
    const double back = 2.5 * static_cast<double>(o.history.size() - 1 - k);
    const map::Point2 q = left.centre.point_at(s - back);
    o.history[k].x_m = q.x_m;
    o.history[k].y_m = q.y_m;
    o.history[k].yaw_rad = left.centre.heading_at(s - back);
  }
  const PredictionResult r = predict({o}, &layout.graph, marginal_config());
  const msg::PredictedMode& top = r.set.objects.at(0).modes.front();
  EXPECT_GT(top.weight, 0.5);
  EXPECT_LT(distance_to(layout.graph, layout.route(south, west),
                        {top.steps.back().x_m, top.steps.back().y_m}),
            0.5);
}

TEST(MapPredictorTest, PedestrianOnACrosswalkGetsCrosswalkModesBothWays) {
  const sim::Layout& layout = crossroad();
  const map::Crosswalk& cw = layout.graph.crosswalks().front();
  const double s = 3.0;
  const map::Point2 p = cw.centre.point_at(s);
  const double h = cw.centre.heading_at(s);
  const PredictionResult r =
      predict({object_at(4, msg::ObjectClass::kPedestrian, p.x_m, p.y_m, h, 1.3)}, &layout.graph,
              marginal_config());
  const auto& modes = r.set.objects.at(0).modes;
  bool forward = false;
  bool backward = false;
  bool stay = false;
  for (const msg::PredictedMode& m : modes) {
    const map::Projection q = cw.centre.project({m.steps.back().x_m, m.steps.back().y_m});
    EXPECT_LT(std::abs(q.l_m), cw.width_m / 2.0);
    forward = forward || q.s_m > s + 3.5;
    backward = backward || q.s_m < s - 2.5;
    stay = stay || std::abs(q.s_m - s) < 0.1;
  }
  EXPECT_TRUE(forward && backward && stay) << modes.size() << " modes";
  EXPECT_GT(modes.front().weight, 0.5);  // the way it walks
}

TEST(MapPredictorTest, ObjectAwayFromEveryLaneGetsOnlyTheFreeMotionMode) {
  const PredictionResult r = predict({object_at(2, msg::ObjectClass::kCar, 40.0, 40.0, 0.3, 5.0)},
                                     &crossroad().graph, marginal_config());
  ASSERT_EQ(r.set.objects.at(0).modes.size(), 1U);
  const msg::PredictedStep& last = r.set.objects[0].modes[0].steps.back();
  EXPECT_NEAR(last.x_m, 40.0 + 15.0 * std::cos(0.3), 1e-9);
  EXPECT_NEAR(last.y_m, 40.0 + 15.0 * std::sin(0.3), 1e-9);
}

TEST(MapPredictorTest, StopModeStopsAtTheStopLine) {
  const sim::Layout& layout = crossroad();
  const map::Lane& approach = *layout.graph.lane(layout.arms[0].approach_lane);
  const double s = *approach.stop_line_s_m - 10.0;  // front 7.7 m before the line
  const map::Point2 p = approach.centre.point_at(s);
  const PredictionResult r = predict(
      {object_at(1, msg::ObjectClass::kCar, p.x_m, p.y_m, approach.centre.heading_at(s), 6.0)},
      &layout.graph, marginal_config());
  bool stops_at_line = false;
  for (const msg::PredictedMode& m : r.set.objects.at(0).modes) {
    const msg::PredictedStep& last = m.steps.back();
    const double front = approach.centre.project({last.x_m, last.y_m}).s_m + 2.3;
    stops_at_line =
        stops_at_line || (last.speed_mps < 0.1 && std::abs(front - *approach.stop_line_s_m) < 0.5);
  }
  EXPECT_TRUE(stops_at_line);
}

// Two straight roads crossing at the origin; two cars reach the crossing together.
map::LaneGraph crossing_roads() {
  std::vector<map::LaneSpec> lanes(2);
  lanes[0].id = 1;
  lanes[0].centre = {{-60.0, 0.0}, {60.0, 0.0}};
  lanes[0].width_m = 3.5;
  lanes[1].id = 2;
  lanes[1].centre = {{0.0, -60.0}, {0.0, 60.0}};
  lanes[1].width_m = 3.5;
  return *map::LaneGraph::create(std::move(lanes)).graph;
}

TEST(MapPredictorTest, JointModesHaveNoOverlappingBoxesInAHypothesis) {
  const map::LaneGraph g = crossing_roads();
  const std::vector<msg::TrackedObject> objects = {
      object_at(1, msg::ObjectClass::kCar, -12.0, 0.0, 0.0, 6.0),
      object_at(2, msg::ObjectClass::kCar, 0.0, -12.0, std::numbers::pi / 2, 6.0)};
  auto conflicts = [&](const msg::PredictionSet& set, bool joint) {
    int n = 0;
    const auto& a = set.objects[0].modes;
    const auto& b = set.objects[1].modes;
    for (std::size_t i = 0; i < a.size(); ++i) {
      for (std::size_t j = 0; j < b.size(); ++j) {
        if (joint && i != j) continue;
        n += modes_overlap(a[i], 4.6, 1.9, b[j], 4.6, 1.9) ? 1 : 0;
      }
    }
    return n;
  };
  const PredictionResult marginal = predict(objects, &g, marginal_config());
  ASSERT_FALSE(marginal.set.joint_modes);
  EXPECT_GT(conflicts(marginal.set, false), 0) << "the test needs a real conflict";
  const PredictionResult joint = predict(objects, &g, MapConfig{});
  ASSERT_TRUE(joint.set.joint_modes);
  ASSERT_EQ(joint.set.objects[0].modes.size(), joint.set.objects[1].modes.size());
  EXPECT_GE(joint.set.objects[0].modes.size(), 2U);
  EXPECT_EQ(conflicts(joint.set, true), 0);
  double sum = 0.0;
  for (const msg::PredictedMode& m : joint.set.objects[0].modes) sum += m.weight;
  EXPECT_NEAR(sum, 1.0, 1e-9);
}

TEST(MapPredictorTest, ValidateNamesTheKey) {
  MapConfig c;
  c.weights.temperature = 0.0;
  EXPECT_EQ(validate(c).value_or(""), "map.weights.temperature = 0, expected finite and > 0");
  c = MapConfig{};
  c.max_modes = 0;
  EXPECT_EQ(validate(c).value_or(""), "map.max_modes = 0, expected >= 1");
  c = MapConfig{};
  c.free_motion.vehicle.cross.a_mps2 = -1.0;
  EXPECT_NE(validate(c).value_or("").find("cv.vehicle.cross_a_mps2"), std::string::npos);
  EXPECT_FALSE(validate(MapConfig{}).has_value());
}

}  // namespace
}  // namespace cooperrisk::prediction
