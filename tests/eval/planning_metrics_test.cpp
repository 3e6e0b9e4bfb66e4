// Planning metrics: hand-computed open-loop collisions (CR) against a ground-truth
// timeline, and closed-loop collision events, progress and comfort.
#include "cooperrisk/eval/planning_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace cooperrisk::eval {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr std::int64_t kNsPerS = 1'000'000'000;
constexpr std::uint32_t kEgoId = 1;
constexpr double kDeg45 = std::numbers::pi / 4.0;

std::int64_t ns(double t_s) { return std::llround(t_s * 1e9); }

msg::GroundTruthObject object(std::uint32_t id, double x, double y, double yaw = 0.0,
                              double length = 4.0, double width = 2.0, double vx = 0.0,
                              double vy = 0.0) {
  msg::GroundTruthObject o;
  o.object_id = id;
  o.object_class = msg::ObjectClass::kCar;
  o.box = {x, y, 0.75, length, width, 1.5, yaw};
  o.vx_mps = vx;
  o.vy_mps = vy;
  return o;
}

msg::GroundTruth frame(std::int64_t stamp_ns, std::vector<msg::GroundTruthObject> objects) {
  msg::GroundTruth f;
  f.stamp_ns = stamp_ns;
  f.objects = std::move(objects);
  return f;
}

// The same objects at 0, 0.5, ..., end_s seconds.
GroundTruthTimeline static_truth(const std::vector<msg::GroundTruthObject>& objects,
                                 double end_s = 3.0) {
  GroundTruthTimeline t;
  for (int k = 0; k * 0.5 <= end_s + 1e-9; ++k) t.add(frame(ns(k * 0.5), objects));
  return t;
}

// States every 0.1 s over [0, horizon_s]: from (x0, y0) at (vx, vy), yaw along the motion
// (or `yaw` when the plan stands still).
msg::Plan straight_plan(double x0, double y0, double vx, double vy, double horizon_s = 3.0,
                        std::int64_t stamp_ns = 0, double yaw = 0.0) {
  msg::Plan p;
  p.ego_id = "cav_1";
  p.stamp_ns = stamp_ns;
  const double heading = (vx == 0.0 && vy == 0.0) ? yaw : std::atan2(vy, vx);
  const int steps = static_cast<int>(std::lround(horizon_s / 0.1));
  for (int k = 0; k <= steps; ++k) {
    const double t = 0.1 * k;
    msg::PlanState s;
    s.t_s = t;
    s.x_m = x0 + vx * t;
    s.y_m = y0 + vy * t;
    s.yaw_rad = heading;
    p.states.push_back(s);
  }
  return p;
}

const EgoVehicle kEgo{kEgoId, 4.0, 2.0};

// ---------------------------------------------------------------- open loop

TEST(PlanCollision, DrivesIntoAStoppedCar) {
  // Ego front at 10 t + 2; the car's rear at 18.95 - 2 = 16.95: overlap from t > 1.495,
  // so the first colliding state is t = 1.5 (0.05 m deep), the one before is 0.95 m clear.
  const GroundTruthTimeline truth = static_truth({object(7, 18.95, 0.0), object(8, 50.0, 20.0)});
  const PlanCollision c = check_plan_collision(straight_plan(0, 0, 10, 0), kEgo, truth);
  EXPECT_TRUE(c.evaluated);
  EXPECT_TRUE(c.collided);
  ASSERT_TRUE(c.first_collision_t_s.has_value());
  EXPECT_NEAR(*c.first_collision_t_s, 1.5, 1e-9);
  EXPECT_EQ(c.object_id, std::optional<std::uint32_t>(7));
  EXPECT_EQ(c.objects_hit, std::vector<std::uint32_t>{7});
  EXPECT_EQ(c.states_checked, 31U);
  EXPECT_EQ(c.states_outside_span, 0U);
}

TEST(PlanCollision, NearMissClearsButASafetyMarginCollides) {
  // Ego side at y = 1, parked car's side at 2.1 - 1 = 1.1: a 0.1 m gap.
  const GroundTruthTimeline truth = static_truth({object(3, 10.0, 2.1)});
  const msg::Plan plan = straight_plan(0, 0, 10, 0);
  EXPECT_FALSE(check_plan_collision(plan, kEgo, truth).collided);
  EXPECT_FALSE(check_plan_collision(plan, kEgo, truth, {.safety_margin_m = 0.05}).collided);
  const PlanCollision c = check_plan_collision(plan, kEgo, truth, {.safety_margin_m = 0.2});
  EXPECT_TRUE(c.collided);
  EXPECT_EQ(c.object_id, std::optional<std::uint32_t>(3));
  // Margin grows the box on every side: the front reaches 2.2 ahead, the car's rear is at
  // 8, so 10 t + 2.2 > 8 first at t = 0.6.
  EXPECT_NEAR(*c.first_collision_t_s, 0.6, 1e-9);
}

TEST(PlanCollision, TouchingIsNotColliding) {
  // Ego side at y = 1, car's side at 2 - 1 = 1.
  const GroundTruthTimeline truth = static_truth({object(3, 10.0, 2.0)});
  EXPECT_FALSE(check_plan_collision(straight_plan(0, 0, 10, 0), kEgo, truth).collided);
}

TEST(PlanCollision, RotatedBoxesWhoseAxisAlignedBoundsOverlap) {
  // Two 4 x 1 boxes at 45 deg, offset (1.5, -1.5): perpendicular to their long axes, so
  // 1.5 sqrt 2 = 2.12 m apart against half widths 0.5 + 0.5. Their axis-aligned bounds
  // (half extent 2 cos 45 + 0.5 sin 45 = 1.77 m) overlap by 2 x 1.77 - 1.5 = 2.04 m.
  const double half_extent = 2.0 * std::cos(kDeg45) + 0.5 * std::sin(kDeg45);
  ASSERT_LT(1.5, 2.0 * half_extent);
  const EgoVehicle ego{kEgoId, 4.0, 1.0};
  const msg::Plan still = straight_plan(0, 0, 0, 0, 1.0, 0, kDeg45);
  const auto box = [](double x, double y) { return object(4, x, y, kDeg45, 4.0, 1.0); };
  EXPECT_FALSE(check_plan_collision(still, ego, static_truth({box(1.5, -1.5)})).collided);
  // 0.6 sqrt 2 = 0.85 m < 1 m: now they overlap.
  EXPECT_TRUE(check_plan_collision(still, ego, static_truth({box(0.6, -0.6)})).collided);
}

TEST(PlanCollision, TheEgosOwnObjectIsExcluded) {
  // The truth holds the ego itself, driving exactly its plan.
  GroundTruthTimeline truth;
  for (int k = 0; k <= 6; ++k) {
    const double t = 0.5 * k;
    truth.add(frame(ns(t), {object(kEgoId, 10.0 * t, 0.0, 0.0, 4.0, 2.0, 10.0)}));
  }
  const msg::Plan plan = straight_plan(0, 0, 10, 0);
  const PlanCollision own = check_plan_collision(plan, kEgo, truth);
  EXPECT_TRUE(own.evaluated);
  EXPECT_FALSE(own.collided);
  const PlanCollision other = check_plan_collision(plan, {2, 4.0, 2.0}, truth);
  EXPECT_TRUE(other.collided);
  EXPECT_EQ(other.object_id, std::optional<std::uint32_t>(kEgoId));
  EXPECT_NEAR(*other.first_collision_t_s, 0.0, 1e-12);
}

// Truth frames 1 s apart; object 5 (4 m along y) moves +y at 10 m/s at x = 15.05 and
// crosses y = 0 at `crossing_s`. The ego drives along y = 0 at 10 m/s.
GroundTruthTimeline crossing_truth(double crossing_s) {
  GroundTruthTimeline t;
  for (int k = 0; k <= 3; ++k) {
    const double y = 10.0 * (k - crossing_s);
    t.add(frame(k * kNsPerS, {object(5, 15.05, y, std::numbers::pi / 2, 4.0, 2.0, 0.0, 10.0)}));
  }
  return t;
}

TEST(PlanCollision, InterpolatesAMovingObjectBetweenFrames) {
  // Crossing at 1.5 s, when the ego is at x = 15. Overlap needs |10 t - 15.05| < 3 and
  // |10 (t - 1.5)| < 3: t in (1.205, 1.8), so the first state is 1.3.
  const msg::Plan plan = straight_plan(0, 0, 10, 0);
  const PlanCollision c = check_plan_collision(plan, kEgo, crossing_truth(1.5));
  EXPECT_TRUE(c.collided);
  EXPECT_EQ(c.object_id, std::optional<std::uint32_t>(5));
  EXPECT_NEAR(*c.first_collision_t_s, 1.3, 1e-9);
  // Nearest frames only show the object at y = -5 (t <= 1.5) or +5 (t > 1.5): it is
  // never on the ego's lane, which is why interpolation is the default.
  EXPECT_FALSE(
      check_plan_collision(plan, kEgo, crossing_truth(1.5), {.lookup = TruthLookup::kNearest})
          .collided);
  // Same path, wrong timing: it crosses at 2.5 s when the ego is already at x = 25.
  EXPECT_FALSE(check_plan_collision(plan, kEgo, crossing_truth(2.5)).collided);
}

TEST(GroundTruthTimeline, LookupInterpolatesByIdAndHoldsTheNearerFrame) {
  const GroundTruthTimeline t = crossing_truth(1.5);
  const auto at = t.objects_at(ns(1.25));
  ASSERT_TRUE(at.has_value());
  ASSERT_EQ(at->size(), 1U);
  EXPECT_NEAR((*at)[0].box.y_m, -2.5, 1e-9);
  EXPECT_NEAR((*at)[0].box.x_m, 15.05, 1e-12);
  EXPECT_NEAR((*at)[0].vy_mps, 10.0, 1e-12);
  // Nearest: ties go to the earlier frame.
  EXPECT_NEAR(t.objects_at(ns(1.5), TruthLookup::kNearest)->at(0).box.y_m, -5.0, 1e-12);
  EXPECT_NEAR(t.objects_at(ns(1.6), TruthLookup::kNearest)->at(0).box.y_m, 5.0, 1e-12);
  EXPECT_FALSE(t.objects_at(-1).has_value());
  EXPECT_FALSE(t.objects_at(3 * kNsPerS + 1).has_value());
  EXPECT_TRUE(t.objects_at(3 * kNsPerS).has_value());

  // Yaw along the shorter arc; an object in one frame only is held while that frame is
  // the nearer one.
  const GroundTruthTimeline y(
      {frame(0, {object(1, 0, 0, 3.0), object(2, 0, 0)}), frame(kNsPerS, {object(1, 0, 0, -3.0)})});
  const auto quarter = y.objects_at(ns(0.25));
  ASSERT_EQ(quarter->size(), 2U);
  const double expected =
      std::remainder(3.0 + 0.25 * (2.0 * std::numbers::pi - 6.0), 2.0 * std::numbers::pi);
  EXPECT_NEAR((*quarter)[0].box.yaw_rad, expected, 1e-12);
  EXPECT_EQ(y.objects_at(ns(0.5))->size(), 2U);
  EXPECT_EQ(y.objects_at(ns(0.75))->size(), 1U);
}

TEST(GroundTruthTimeline, SortsAndDropsDuplicateStamps) {
  GroundTruthTimeline t(
      {frame(2 * kNsPerS, {}), frame(0, {}), frame(kNsPerS, {}), frame(kNsPerS, {})});
  ASSERT_EQ(t.frames().size(), 3U);
  EXPECT_EQ(t.frames()[0].stamp_ns, 0);
  EXPECT_EQ(t.frames()[2].stamp_ns, 2 * kNsPerS);
  EXPECT_EQ(t.duplicate_frames(), 1U);
  EXPECT_FALSE(t.add(frame(0, {})));
  EXPECT_TRUE(t.add(frame(kNsPerS / 2, {})));
  EXPECT_EQ(t.frames()[1].stamp_ns, kNsPerS / 2);
  EXPECT_EQ(t.duplicate_frames(), 2U);
  EXPECT_FALSE(GroundTruthTimeline().covers(0));
}

TEST(PlanCollision, TimesOutsideTheTruthSpanAreIgnored) {
  // The car at x = 25 is only reached at t ~ 1.9 s, after the truth ends (1 s).
  const GroundTruthTimeline truth = static_truth({object(7, 25.0, 0.0)}, 1.0);
  const PlanCollision c = check_plan_collision(straight_plan(0, 0, 10, 0), kEgo, truth);
  EXPECT_TRUE(c.evaluated);
  EXPECT_FALSE(c.collided);
  EXPECT_EQ(c.states_checked, 11U);
  EXPECT_EQ(c.states_outside_span, 20U);
  // A plan stamped after the truth has no state in it: not evaluated.
  const PlanCollision late =
      check_plan_collision(straight_plan(0, 0, 10, 0, 3.0, 5 * kNsPerS), kEgo, truth);
  EXPECT_FALSE(late.evaluated);
  EXPECT_EQ(late.states_outside_span, 31U);
}

TEST(PlanCollision, PlanTimesAreRelativeToTheStamp) {
  // Truth 10 ... 13 s; a plan stamped at 10 s hits the car at x = 18.95 at t = 1.5.
  GroundTruthTimeline truth;
  for (int k = 0; k <= 6; ++k)
    truth.add(frame(10 * kNsPerS + k * kNsPerS / 2, {object(7, 18.95, 0)}));
  const PlanCollision c =
      check_plan_collision(straight_plan(0, 0, 10, 0, 3.0, 10 * kNsPerS), kEgo, truth);
  EXPECT_EQ(c.states_checked, 31U);
  EXPECT_NEAR(*c.first_collision_t_s, 1.5, 1e-9);
}

TEST(CollisionRate, OneCollisionInFourInstances) {
  const GroundTruthTimeline truth = static_truth({object(7, 18.95, 0.0)});
  CollisionRateAccumulator acc;
  EXPECT_TRUE(acc.add(straight_plan(0, 0, 10, 0), kEgo, truth).collided);
  EXPECT_FALSE(acc.add(straight_plan(0, 10, 10, 0), kEgo, truth).collided);
  EXPECT_FALSE(acc.add(straight_plan(0, -10, 10, 0), kEgo, truth).collided);
  EXPECT_FALSE(acc.add(straight_plan(0, 0, 2, 0), kEgo, truth).collided);  // stops short
  // Not evaluated (stamped after the truth): not in the rate.
  EXPECT_FALSE(acc.add(straight_plan(0, 0, 10, 0, 3.0, 60 * kNsPerS), kEgo, truth).evaluated);
  const CollisionRate r = acc.result();
  EXPECT_EQ(r.instances, 5U);
  EXPECT_EQ(r.evaluated, 4U);
  EXPECT_EQ(r.collided, 1U);
  ASSERT_TRUE(r.rate.has_value());
  EXPECT_DOUBLE_EQ(*r.rate, 0.25);

  CollisionRateAccumulator other;
  PlanCollision hit;
  hit.evaluated = true;
  hit.collided = true;
  other.add(hit);
  acc.merge(other);
  EXPECT_DOUBLE_EQ(*acc.result().rate, 2.0 / 5.0);
  EXPECT_FALSE(CollisionRateAccumulator().result().rate.has_value());
}

TEST(PlanCollision, NonFiniteStatesAndObjectsAreSkippedAndCounted) {
  msg::Plan plan = straight_plan(0, 0, 10, 0);
  plan.states[15].x_m = kNan;  // t = 1.5, the first colliding state
  plan.states[3].t_s = kNan;
  const GroundTruthTimeline truth =
      static_truth({object(7, 18.95, 0.0), object(9, kNan, 0.0), object(10, 5.0, 50.0, kNan)});
  const PlanCollision c = check_plan_collision(plan, kEgo, truth);
  EXPECT_EQ(c.non_finite_states, 2U);
  EXPECT_EQ(c.states_checked, 29U);
  EXPECT_EQ(c.non_finite_objects, 2U * 29U);
  EXPECT_TRUE(c.collided);
  EXPECT_NEAR(*c.first_collision_t_s, 1.6, 1e-9);

  msg::Plan all_bad = straight_plan(0, 0, 10, 0, 0.2);
  for (auto& s : all_bad.states) s.yaw_rad = kNan;
  const PlanCollision none = check_plan_collision(all_bad, kEgo, truth);
  EXPECT_FALSE(none.evaluated);
  EXPECT_EQ(none.non_finite_states, 3U);
  CollisionRateAccumulator acc;
  acc.add(none);
  EXPECT_EQ(acc.result().non_finite_states, 3U);
  EXPECT_FALSE(acc.result().rate.has_value());
}

TEST(PlanCollision, BadEgoSizeOrConfigThrowsNamingTheField) {
  const GroundTruthTimeline truth = static_truth({});
  const msg::Plan plan = straight_plan(0, 0, 10, 0);
  try {
    (void)check_plan_collision(plan, {kEgoId, kNan, 2.0}, truth);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("length_m"), std::string::npos) << e.what();
  }
  try {
    (void)check_plan_collision(plan, {kEgoId, 4.0, 0.0}, truth);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("width_m"), std::string::npos) << e.what();
  }
  EXPECT_THROW(CollisionRateAccumulator({.safety_margin_m = -0.1}), std::invalid_argument);
  EXPECT_THROW(ClosedLoopAccumulator(kEgoId, {.safety_margin_m = kNan}), std::invalid_argument);
}

TEST(FindEgo, ByAgentId) {
  msg::GroundTruthObject ego = object(42, 0, 0, 0, 4.5, 1.9);
  ego.agent_id = "cav_1";
  const msg::GroundTruth f = frame(0, {object(3, 5, 5), ego});
  const auto found = find_ego(f, "cav_1");
  ASSERT_TRUE(found.has_value());
  EXPECT_EQ(found->object_id, 42U);
  EXPECT_DOUBLE_EQ(found->length_m, 4.5);
  EXPECT_DOUBLE_EQ(found->width_m, 1.9);
  EXPECT_FALSE(find_ego(f, "cav_2").has_value());
}

// ---------------------------------------------------------------- closed loop

// Ego standing at the origin at frame k (0.1 s apart), other objects as given.
msg::GroundTruth ego_frame(int k, std::vector<msg::GroundTruthObject> others) {
  others.push_back(object(kEgoId, 0.0, 0.0));
  return frame(k * kNsPerS / 10, std::move(others));
}

TEST(ClosedLoop, TwoSeparateContactsWithOneObjectAreTwoEvents) {
  const auto far = object(9, 20.0, 0.0);
  const auto touching = object(9, 3.5, 0.0);  // 0.5 m deep
  ClosedLoopAccumulator acc(kEgoId);
  acc.add(ego_frame(0, {far}));
  acc.add(ego_frame(1, {touching}));
  acc.add(ego_frame(2, {touching, object(10, 0.0, -1.5)}));
  acc.add(ego_frame(3, {touching}));
  acc.add(ego_frame(4, {far}));
  acc.add(ego_frame(5, {touching}));
  acc.add(ego_frame(6, {far}));
  const ClosedLoopMetrics m = acc.result();
  EXPECT_EQ(m.evaluated_frames, 7U);
  ASSERT_EQ(m.events.size(), 3U);
  EXPECT_EQ(m.events[0].object_id, 9U);
  EXPECT_EQ(m.events[0].first_stamp_ns, kNsPerS / 10);
  EXPECT_EQ(m.events[0].last_stamp_ns, 3 * kNsPerS / 10);
  EXPECT_EQ(m.events[1].object_id, 10U);
  EXPECT_EQ(m.events[2].object_id, 9U);
  EXPECT_EQ(m.events[2].first_stamp_ns, 5 * kNsPerS / 10);
  EXPECT_EQ(m.objects_hit, (std::vector<std::uint32_t>{9, 10}));
  EXPECT_EQ(m.collision_frames, 4U);
}

TEST(ClosedLoop, AbsenceEndsAContactANonFiniteSampleDoesNot) {
  const auto touching = object(9, 3.5, 0.0);
  const auto broken = object(9, kNan, 0.0);
  const ClosedLoopMetrics kept = closed_loop_metrics(
      std::vector{ego_frame(0, {touching}), ego_frame(1, {broken}), ego_frame(2, {touching})},
      kEgoId);
  EXPECT_EQ(kept.events.size(), 1U);
  EXPECT_EQ(kept.non_finite_objects, 1U);
  const ClosedLoopMetrics split = closed_loop_metrics(
      std::vector{ego_frame(0, {touching}), ego_frame(1, {}), ego_frame(2, {touching})}, kEgoId);
  EXPECT_EQ(split.events.size(), 2U);
  // A margin turns a 0.1 m gap into a contact.
  const std::vector near{ego_frame(0, {object(9, 4.1, 0.0)})};
  EXPECT_TRUE(closed_loop_metrics(near, kEgoId).events.empty());
  EXPECT_EQ(closed_loop_metrics(near, kEgoId, {.safety_margin_m = 0.2}).events.size(), 1U);
}

TEST(ClosedLoop, JerkOfAStepInAcceleration) {
  // Speeds 0 0 0 0.2 0.4 0.6 0.6 every 0.1 s: a = 0 0 2 2 2 0 m/s^2, so |jerk| peaks at
  // (2 - 0) / 0.1 = 20 m/s^3 (both when the ramp starts and when it ends).
  const std::vector<double> speeds{0, 0, 0, 0.2, 0.4, 0.6, 0.6};
  ClosedLoopAccumulator acc(kEgoId);
  // The speed is |v|, in any direction.
  const double c = std::cos(0.5);
  const double s = std::sin(0.5);
  for (std::size_t k = 0; k < speeds.size(); ++k) {
    acc.add(frame(static_cast<std::int64_t>(k) * kNsPerS / 10,
                  {object(kEgoId, 0, 0, 0.5, 4, 2, speeds[k] * c, speeds[k] * s)}));
  }
  const ClosedLoopMetrics m = acc.result();
  ASSERT_TRUE(m.max_abs_accel_mps2 && m.max_abs_jerk_mps3);
  EXPECT_NEAR(*m.max_abs_accel_mps2, 2.0, 1e-9);
  EXPECT_NEAR(*m.max_abs_jerk_mps3, 20.0, 1e-6);

  // Two samples: an acceleration, no jerk.
  const ClosedLoopMetrics two =
      closed_loop_metrics(std::vector{frame(0, {object(kEgoId, 0, 0, 0, 4, 2, 1.0)}),
                                      frame(kNsPerS / 2, {object(kEgoId, 0, 0, 0, 4, 2, 2.0)})},
                          kEgoId);
  EXPECT_NEAR(*two.max_abs_accel_mps2, 2.0, 1e-12);
  EXPECT_FALSE(two.max_abs_jerk_mps3.has_value());
}

TEST(ClosedLoop, ProgressAlongAStraightReferencePolyline) {
  // (0, 0) -> (3, 4) -> (6, 0) in 2 s: 10 m of path (5 m/s), 6 m along the route (3 m/s).
  const std::vector frames{frame(0, {object(kEgoId, 0, 0)}), frame(kNsPerS, {object(kEgoId, 3, 4)}),
                           frame(2 * kNsPerS, {object(kEgoId, 6, 0)})};
  auto route = map::Polyline::create({{-5.0, 1.0}, {100.0, 1.0}});
  ASSERT_TRUE(route.has_value());
  const ClosedLoopMetrics m = closed_loop_metrics(frames, kEgoId, {}, route);
  EXPECT_NEAR(m.path_length_m, 10.0, 1e-12);
  EXPECT_NEAR(m.duration_s, 2.0, 1e-12);
  EXPECT_NEAR(*m.mean_speed_mps, 5.0, 1e-12);
  EXPECT_NEAR(*m.route_progress_m, 6.0, 1e-12);
  EXPECT_NEAR(*m.route_progress_mps, 3.0, 1e-12);
  const ClosedLoopMetrics no_route = closed_loop_metrics(frames, kEgoId);
  EXPECT_FALSE(no_route.route_progress_m.has_value());
  EXPECT_NEAR(*no_route.mean_speed_mps, 5.0, 1e-12);
  EXPECT_FALSE(closed_loop_metrics({}, kEgoId).mean_speed_mps.has_value());
}

TEST(ClosedLoop, NonFiniteAndMissingEgoStatesAreSkippedAndCounted) {
  ClosedLoopAccumulator acc(kEgoId);
  acc.add(frame(0, {object(kEgoId, 0, 0, 0, 4, 2, 1.0)}));
  acc.add(frame(kNsPerS, {object(kEgoId, kNan, 0, 0, 4, 2, 1.0)}));     // bad box
  acc.add(frame(2 * kNsPerS, {object(kEgoId, 2, 0, 0, 4, 2, kNan)}));   // bad speed
  acc.add(frame(3 * kNsPerS, {object(2, 0, 0)}));                       // no ego
  acc.add(frame(2 * kNsPerS, {object(kEgoId, 100, 0, 0, 4, 2, 1.0)}));  // out of order
  acc.add(frame(4 * kNsPerS, {object(kEgoId, 4, 0, 0, 4, 2, 3.0)}));
  const ClosedLoopMetrics m = acc.result();
  EXPECT_EQ(m.frames, 6U);
  EXPECT_EQ(m.evaluated_frames, 3U);
  EXPECT_EQ(m.non_finite_ego_states, 1U);
  EXPECT_EQ(m.non_finite_ego_speeds, 1U);
  EXPECT_EQ(m.frames_without_ego, 1U);
  EXPECT_EQ(m.out_of_order_frames, 1U);
  EXPECT_NEAR(m.path_length_m, 4.0, 1e-12);
  EXPECT_NEAR(m.duration_s, 4.0, 1e-12);
  // Speed samples at 0 s (1 m/s) and 4 s (3 m/s): a = 0.5, never read as 0.
  EXPECT_NEAR(*m.max_abs_accel_mps2, 0.5, 1e-12);
  EXPECT_FALSE(m.max_abs_jerk_mps3.has_value());
}

}  // namespace
}  // namespace cooperrisk::eval
