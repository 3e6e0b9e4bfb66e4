// Tracker: life cycle (birth after N hits, tentative death at the first miss, death
// after M misses, coasting through a 1 s gap), crossing targets keep their ids, heading
// flips, class gating, history sampling, velocity lookup, acceleration, CTRV yaw rate,
// duplicate births, invalid input, config validation and determinism.
#include "cooperrisk/fusion/tracker.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

namespace cooperrisk::fusion {
namespace {

constexpr std::int64_t kTickNs = 100'000'000;  // 10 Hz
constexpr double kDt = 0.1;
constexpr double kPi = std::numbers::pi;
using msg::ObjectClass;

TrackInput detection(double x, double y, double yaw, ObjectClass c = ObjectClass::kCar) {
  TrackInput d;
  d.object_class = c;
  d.score = 0.8F;
  const bool small = c == ObjectClass::kPedestrian;
  const bool big = c == ObjectClass::kBus;
  d.box = msg::Box3{x,   y,  0.8, small ? 0.6 : (big ? 12.0 : 4.5), small ? 0.6 : (big ? 2.5 : 1.8),
                    1.6, yaw};
  return d;
}

// One ground-truth target moving at constant velocity.
struct Target {
  double x0, y0, vx, vy;
  [[nodiscard]] TrackInput at(double t) const {
    return detection(x0 + vx * t, y0 + vy * t, std::atan2(vy, vx));
  }
};

std::int64_t tick(int k) { return k * kTickNs; }

const Track* find_id(const std::vector<Track>& tracks, std::uint32_t id) {
  const auto it =
      std::find_if(tracks.begin(), tracks.end(), [id](const Track& t) { return t.id == id; });
  return it == tracks.end() ? nullptr : &*it;
}

TEST(TrackerTest, BirthAfterNHits) {
  TrackerConfig config;
  config.birth_hits = 3;
  Tracker tracker(config);
  const Target car{0.0, 0.0, 10.0, 0.0};
  for (int k = 0; k < 3; ++k) {
    const std::vector<TrackInput> in{car.at(k * kDt)};
    const TrackerStats stats = tracker.update(tick(k), in);
    const auto tracks = tracker.tracks();
    ASSERT_EQ(tracks.size(), 1U);
    EXPECT_EQ(tracks[0].id, 1U);
    EXPECT_EQ(tracks[0].hits, static_cast<std::uint32_t>(k + 1));
    EXPECT_EQ(tracks[0].confirmed, k == 2) << "tick " << k;
    EXPECT_EQ(stats.confirmed, k == 2 ? 1U : 0U);
    EXPECT_EQ(stats.born, k == 0 ? 1U : 0U);
    EXPECT_EQ(tracker.confirmed_tracks().size(), k == 2 ? 1U : 0U);
  }
  TrackerConfig immediate;
  immediate.birth_hits = 1;
  Tracker fast(immediate);
  const std::vector<TrackInput> in{car.at(0.0)};
  EXPECT_EQ(fast.update(0, in).confirmed, 1U);
  EXPECT_TRUE(fast.tracks()[0].confirmed);
}

TEST(TrackerTest, TentativeTrackDiesAtFirstMiss) {
  Tracker tracker{TrackerConfig{}};
  const std::vector<TrackInput> in{detection(5.0, 5.0, 0.0)};
  (void)tracker.update(tick(0), in);
  (void)tracker.update(tick(1), in);
  ASSERT_EQ(tracker.size(), 1U);
  const TrackerStats stats = tracker.update(tick(2), {});
  EXPECT_EQ(stats.deleted, 1U);
  EXPECT_EQ(tracker.size(), 0U);
}

TEST(TrackerTest, ConfirmedTrackDiesAfterMMisses) {
  TrackerConfig config;
  config.death_misses = 4;
  Tracker tracker(config);
  const Target car{0.0, 0.0, 5.0, 0.0};
  int k = 0;
  for (; k < 5; ++k) (void)tracker.update(tick(k), std::vector<TrackInput>{car.at(k * kDt)});
  ASSERT_TRUE(tracker.tracks()[0].confirmed);
  for (int miss = 1; miss <= 4; ++miss, ++k) {
    const TrackerStats stats = tracker.update(tick(k), {});
    if (miss < 4) {
      ASSERT_EQ(tracker.size(), 1U) << "miss " << miss;
      const Track t = tracker.tracks()[0];
      EXPECT_EQ(t.misses, static_cast<std::uint32_t>(miss));
      // Coasting: predicted forward at its velocity (still converging after 5 hits).
      EXPECT_NEAR(t.box.x_m, car.at(k * kDt).box.x_m, 0.1 * miss + 0.05);
      EXPECT_GT(t.box.x_m, car.at(4 * kDt).box.x_m + 0.4 * miss);
    } else {
      EXPECT_EQ(stats.deleted, 1U);
      EXPECT_EQ(tracker.size(), 0U);
    }
  }
}

// 2 s of updates, 10 missed ticks (1 s), then the target again where it now is.
std::uint32_t id_after_gap(const TrackerConfig& config) {
  Tracker tracker(config);
  const Target car{-20.0, 3.0, 10.0, 1.0};
  int k = 0;
  for (; k <= 20; ++k) (void)tracker.update(tick(k), std::vector<TrackInput>{car.at(k * kDt)});
  for (int gap = 0; gap < 10; ++gap, ++k) (void)tracker.update(tick(k), {});
  std::uint32_t id = 0;
  for (int after = 0; after < 3; ++after, ++k) {
    (void)tracker.update(tick(k), std::vector<TrackInput>{car.at(k * kDt)});
  }
  const auto confirmed = tracker.confirmed_tracks();
  if (!confirmed.empty()) id = confirmed[0].id;
  return id;
}

TEST(TrackerTest, KeepsIdThroughOneSecondGapWithDefaultDeathMisses) {
  const TrackerConfig defaults;
  ASSERT_GT(defaults.death_misses, 10U);
  EXPECT_EQ(id_after_gap(defaults), 1U);
  TrackerConfig short_life;
  short_life.death_misses = 5;
  EXPECT_EQ(id_after_gap(short_life), 2U);  // died in the gap; the return is a new track
}

TEST(TrackerTest, CrossingTargetsKeepTheirIds) {
  TrackerConfig config;
  config.measurement_noise.position_m = 0.2;
  Tracker tracker(config);
  // Perpendicular paths whose centres pass within 1 m of each other at t = 2.5 s.
  const Target a{-21.0, 0.0, 8.0, 0.0};
  const Target b{0.0, -20.0, 0.0, 8.0};
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.2);
  for (int k = 0; k <= 50; ++k) {
    std::vector<TrackInput> in{a.at(k * kDt), b.at(k * kDt)};
    for (TrackInput& d : in) {
      d.box.x_m += noise(rng);
      d.box.y_m += noise(rng);
    }
    (void)tracker.update(tick(k), in);
    if (k >= 3) {
      ASSERT_EQ(tracker.confirmed_tracks().size(), 2U) << "tick " << k;
    }
  }
  const auto tracks = tracker.tracks();
  ASSERT_EQ(tracks.size(), 2U);
  const Track* ta = find_id(tracks, 1);
  const Track* tb = find_id(tracks, 2);
  ASSERT_NE(ta, nullptr);
  ASSERT_NE(tb, nullptr);
  EXPECT_NEAR(ta->box.x_m, a.at(5.0).box.x_m, 0.5);
  EXPECT_NEAR(ta->vx_mps, 8.0, 1.0);
  EXPECT_NEAR(tb->box.y_m, b.at(5.0).box.y_m, 0.5);
  EXPECT_NEAR(tb->vy_mps, 8.0, 1.0);
}

TEST(TrackerTest, HeadingFlipsAreUndoneOnAMovingTarget) {
  Tracker tracker{TrackerConfig{}};
  const Target car{0.0, 0.0, 8.0, 0.0};
  std::size_t flips = 0;
  for (int k = 0; k <= 30; ++k) {
    TrackInput d = car.at(k * kDt);
    if (k % 3 == 1) d.box.yaw_rad = kPi - 0.02;  // box fitting picked the back as front
    flips += tracker.update(tick(k), std::vector<TrackInput>{d}).heading_flips;
    ASSERT_NEAR(wrap_angle(tracker.tracks()[0].box.yaw_rad), 0.0, 0.1) << "tick " << k;
  }
  EXPECT_EQ(flips, 10U);
}

TEST(TrackerTest, TrackBornBackwardsFollowsItsMotion) {
  Tracker tracker{TrackerConfig{}};
  const Target car{0.0, 0.0, 0.0, 9.0};  // moving +y; every box says -y
  for (int k = 0; k <= 20; ++k) {
    TrackInput d = car.at(k * kDt);
    d.box.yaw_rad = -kPi / 2;
    (void)tracker.update(tick(k), std::vector<TrackInput>{d});
  }
  EXPECT_NEAR(wrap_angle(tracker.tracks()[0].box.yaw_rad - kPi / 2), 0.0, 0.1);
}

TEST(TrackerTest, StationaryTargetKeepsItsFirstHeading) {
  Tracker tracker{TrackerConfig{}};
  for (int k = 0; k <= 20; ++k) {
    const double yaw = k % 2 == 0 ? 0.4 : 0.4 - kPi;
    (void)tracker.update(tick(k), std::vector<TrackInput>{detection(3.0, 4.0, yaw)});
  }
  EXPECT_NEAR(tracker.tracks()[0].box.yaw_rad, 0.4, 0.02);
}

TEST(TrackerTest, ClassGatingKeepsPedestriansFromBuses) {
  const auto run = [](TrackClassRule rule) {
    TrackerConfig config;
    config.classes.rule = rule;
    Tracker tracker(config);
    for (int k = 0; k < 3; ++k) {
      (void)tracker.update(
          tick(k), std::vector<TrackInput>{detection(0.0, 0.0, 0.0, ObjectClass::kPedestrian)});
    }
    (void)tracker.update(tick(3),
                         std::vector<TrackInput>{detection(0.0, 0.0, 0.0, ObjectClass::kBus)});
    return tracker.tracks();
  };
  const auto compatible = run(TrackClassRule::kCompatible);
  ASSERT_EQ(compatible.size(), 2U);  // the pedestrian coasts, the bus starts its own track
  EXPECT_EQ(compatible[0].object_class, ObjectClass::kPedestrian);
  EXPECT_EQ(compatible[0].misses, 1U);
  EXPECT_EQ(compatible[1].object_class, ObjectClass::kBus);
  EXPECT_EQ(compatible[1].id, 2U);
  const auto any = run(TrackClassRule::kAny);
  ASSERT_EQ(any.size(), 1U);
  EXPECT_EQ(any[0].hits, 4U);
  EXPECT_EQ(any[0].object_class, ObjectClass::kPedestrian);  // 3 votes to 1
}

TEST(TrackerTest, ClassCompatibilityRules) {
  using R = TrackClassRule;
  EXPECT_TRUE(classes_compatible(R::kCompatible, ObjectClass::kCar, ObjectClass::kTruck));
  EXPECT_TRUE(classes_compatible(R::kCompatible, ObjectClass::kCyclist, ObjectClass::kPedestrian));
  EXPECT_FALSE(classes_compatible(R::kCompatible, ObjectClass::kPedestrian, ObjectClass::kBus));
  EXPECT_FALSE(classes_compatible(R::kCompatible, ObjectClass::kMotorcycle, ObjectClass::kCar));
  EXPECT_TRUE(classes_compatible(R::kCompatible, ObjectClass::kUnknown, ObjectClass::kBus));
  EXPECT_FALSE(classes_compatible(R::kSame, ObjectClass::kCar, ObjectClass::kTruck));
  EXPECT_TRUE(classes_compatible(R::kSame, ObjectClass::kCar, ObjectClass::kUnknown));
  EXPECT_TRUE(classes_compatible(R::kAny, ObjectClass::kPedestrian, ObjectClass::kBus));
}

TEST(TrackerTest, ClassIsTheScoreWeightedMajority) {
  Tracker tracker{TrackerConfig{}};
  const ObjectClass seen[] = {ObjectClass::kCar,     ObjectClass::kTruck, ObjectClass::kCar,
                              ObjectClass::kUnknown, ObjectClass::kTruck, ObjectClass::kCar};
  for (int k = 0; k < 6; ++k) {
    (void)tracker.update(tick(k), std::vector<TrackInput>{detection(0.0, 0.0, 0.0, seen[k])});
  }
  EXPECT_EQ(tracker.tracks()[0].object_class, ObjectClass::kCar);
}

TEST(TrackerTest, HistoryHasFiveSamplesAtExactHalfSecondSteps) {
  Tracker tracker{TrackerConfig{}};
  const Target car{0.0, 0.0, 6.0, -2.0};
  for (int k = 0; k <= 25; ++k)
    (void)tracker.update(tick(k), std::vector<TrackInput>{car.at(k * kDt)});
  const Track t = tracker.tracks()[0];
  ASSERT_EQ(t.history.size(), 5U);
  for (std::size_t i = 0; i < 5; ++i) {
    const std::int64_t stamp = tick(25) - static_cast<std::int64_t>(4 - i) * 5 * kTickNs;
    EXPECT_EQ(t.history[i].stamp_ns, stamp);
    const TrackInput truth = car.at(static_cast<double>(stamp) * 1e-9);
    EXPECT_NEAR(t.history[i].x_m, truth.box.x_m, 0.3) << i;
    EXPECT_NEAR(t.history[i].y_m, truth.box.y_m, 0.3) << i;
  }
  EXPECT_EQ(t.history.back().x_m, t.box.x_m);
  EXPECT_EQ(t.history.back().vx_mps, t.vx_mps);
  EXPECT_NEAR(t.history.back().vx_mps, 6.0, 0.1);
  EXPECT_NEAR(t.age_s, 2.5, 1e-9);
}

TEST(TrackerTest, YoungTrackHasFewerSamples) {
  Tracker tracker{TrackerConfig{}};
  const Target car{0.0, 0.0, 6.0, 0.0};
  for (int k = 0; k <= 7; ++k)
    (void)tracker.update(tick(k), std::vector<TrackInput>{car.at(k * kDt)});
  const Track t = tracker.tracks()[0];
  ASSERT_EQ(t.history.size(), 2U);
  EXPECT_EQ(t.history[0].stamp_ns, tick(2));
  EXPECT_EQ(t.history[1].stamp_ns, tick(7));
}

TEST(TrackerTest, VelocityLookupFindsTheConfirmedTrackAtAPastStamp) {
  Tracker tracker{TrackerConfig{}};
  const Target car{0.0, 0.0, 10.0, 0.0};
  const Target parked{0.0, 20.0, 0.0, 0.0};
  for (int k = 0; k <= 10; ++k) {
    (void)tracker.update(tick(k), std::vector<TrackInput>{car.at(k * kDt), parked.at(k * kDt)});
  }
  // A detection captured 0.35 s before the last tick, where the car was then.
  const std::int64_t capture = tick(10) - 350'000'000;
  const TrackInput then = car.at(static_cast<double>(capture) * 1e-9);
  const auto v = tracker.velocity_at(then.box, capture);
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(v->track_id, 1U);
  EXPECT_NEAR(v->vx_mps, 10.0, 0.3);
  EXPECT_NEAR(v->vy_mps, 0.0, 0.3);
  EXPECT_LT(v->distance_m, 0.3);
  // Where the car is NOW is 3.5 m from where it was at the capture: outside the gate.
  EXPECT_FALSE(tracker.velocity_at(car.at(1.0).box, capture).has_value());
  EXPECT_FALSE(tracker.velocity_at(detection(50.0, 50.0, 0.0).box, capture).has_value());
  // Tentative tracks are not asked.
  (void)tracker.update(
      tick(11), std::vector<TrackInput>{car.at(1.1), parked.at(1.1), detection(-30.0, -30.0, 0.0)});
  EXPECT_FALSE(tracker.velocity_at(detection(-30.0, -30.0, 0.0).box, tick(11)).has_value());
}

TEST(TrackerTest, AccelerationFromTheFilteredVelocity) {
  Tracker tracker{TrackerConfig{}};
  for (int k = 0; k <= 60; ++k) {
    const double t = k * kDt;
    (void)tracker.update(tick(k),
                         std::vector<TrackInput>{detection(2.0 * t + 0.5 * 1.5 * t * t, 0.0, 0.0)});
  }
  const Track t = tracker.tracks()[0];
  EXPECT_NEAR(t.ax_mps2, 1.5, 0.15);
  EXPECT_NEAR(t.ay_mps2, 0.0, 0.05);
}

TEST(TrackerTest, CtrvTrackerEstimatesYawRate) {
  TrackerConfig config;
  config.motion_model = MotionModel::kCtrv;
  Tracker tracker(config);
  const double radius = 25.0;
  const double speed = 10.0;
  for (int k = 0; k <= 60; ++k) {
    const double phi = speed / radius * k * kDt;
    (void)tracker.update(
        tick(k), std::vector<TrackInput>{
                     detection(radius * std::sin(phi), radius - radius * std::cos(phi), phi)});
  }
  const Track t = tracker.tracks()[0];
  EXPECT_NEAR(t.yaw_rate_radps, speed / radius, 0.03);
  EXPECT_NEAR(std::hypot(t.vx_mps, t.vy_mps), speed, 0.3);
  EXPECT_EQ(t.id, 1U);
}

TEST(TrackerTest, CovarianceIsSymmetricWithPositiveDiagonal) {
  for (const MotionModel model : {MotionModel::kCv, MotionModel::kCtrv}) {
    TrackerConfig config;
    config.motion_model = model;
    Tracker tracker(config);
    const Target car{0.0, 0.0, 7.0, 3.0};
    for (int k = 0; k <= 10; ++k)
      (void)tracker.update(tick(k), std::vector<TrackInput>{car.at(k * kDt)});
    const auto c = tracker.tracks()[0].covariance;
    for (int i = 0; i < 4; ++i) {
      EXPECT_GT(c[i * 4 + i], 0.0);
      for (int j = 0; j < 4; ++j) EXPECT_NEAR(c[i * 4 + j], c[j * 4 + i], 1e-12);
    }
  }
}

TEST(TrackerTest, OverlappingDetectionsStartOneTrack) {
  Tracker tracker{TrackerConfig{}};
  const std::vector<TrackInput> in{detection(0.0, 0.0, 0.0), detection(0.3, 0.1, 0.05)};
  const TrackerStats stats = tracker.update(0, in);
  EXPECT_EQ(stats.born, 1U);
  EXPECT_EQ(stats.not_born, 1U);
  EXPECT_EQ(tracker.size(), 1U);
}

TEST(TrackerTest, LowScoreDetectionsStartNoTrack) {
  TrackerConfig config;
  config.birth_min_score = 0.5;
  Tracker tracker(config);
  TrackInput weak = detection(0.0, 0.0, 0.0);
  weak.score = 0.3F;
  EXPECT_EQ(tracker.update(0, std::vector<TrackInput>{weak}).born, 0U);
  EXPECT_EQ(tracker.size(), 0U);
}

TEST(TrackerTest, InvalidDetectionsAndStaleStampsAreIgnored) {
  Tracker tracker{TrackerConfig{}};
  TrackInput nan = detection(0.0, 0.0, 0.0);
  nan.box.x_m = std::nan("");
  TrackInput negative = detection(9.0, 0.0, 0.0);
  negative.box.width_m = -1.0;
  TrackInput bad_class = detection(-9.0, 0.0, 0.0);
  bad_class.object_class = static_cast<ObjectClass>(99);
  const std::vector<TrackInput> in{nan, negative, bad_class, detection(30.0, 0.0, 0.0)};
  const TrackerStats stats = tracker.update(tick(5), in);
  EXPECT_EQ(stats.rejected_detections, 3U);
  EXPECT_EQ(stats.born, 1U);
  const TrackerStats stale =
      tracker.update(tick(5), std::vector<TrackInput>{detection(30.0, 0.0, 0.0)});
  EXPECT_TRUE(stale.stale_stamp);
  EXPECT_EQ(tracker.tracks()[0].hits, 1U);
  EXPECT_TRUE(tracker.update(tick(4), {}).stale_stamp);
}

TEST(TrackerTest, IdsIncreaseAndAreNeverReused) {
  Tracker tracker{TrackerConfig{}};
  std::vector<std::uint32_t> seen;
  // A new isolated object every tick, each seen once: each dies at its first miss.
  for (int k = 0; k < 20; ++k) {
    (void)tracker.update(tick(k), std::vector<TrackInput>{detection(10.0 * k, 0.0, 0.0)});
    for (const Track& t : tracker.tracks()) {
      if (seen.empty() || t.id > seen.back()) seen.push_back(t.id);
    }
  }
  ASSERT_EQ(seen.size(), 20U);
  for (std::size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i], i + 1);
  EXPECT_EQ(tracker.next_id(), 21U);
}

// 40 targets with noisy detections, misses and false positives, twice.
std::vector<std::vector<Track>> busy_run(MotionModel model) {
  TrackerConfig config;
  config.motion_model = model;
  Tracker tracker(config);
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> pos(-60.0, 60.0);
  std::uniform_real_distribution<double> vel(-10.0, 10.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.3);
  std::vector<Target> targets;
  for (int i = 0; i < 40; ++i) targets.push_back({pos(rng), pos(rng), vel(rng), vel(rng)});
  std::vector<std::vector<Track>> out;
  for (int k = 0; k < 40; ++k) {
    std::vector<TrackInput> in;
    for (const Target& t : targets) {
      if (unit(rng) < 0.1) continue;
      TrackInput d = t.at(k * kDt);
      d.box.x_m += noise(rng);
      d.box.y_m += noise(rng);
      in.push_back(d);
    }
    if (unit(rng) < 0.5) in.push_back(detection(pos(rng), pos(rng), 0.0));
    (void)tracker.update(tick(k), in);
    out.push_back(tracker.tracks());
  }
  return out;
}

TEST(TrackerTest, DeterministicAndTracksEveryTarget) {
  for (const MotionModel model : {MotionModel::kCv, MotionModel::kCtrv}) {
    const auto a = busy_run(model);
    const auto b = busy_run(model);
    EXPECT_EQ(a, b);
    std::size_t confirmed = 0;
    for (const Track& t : a.back()) confirmed += t.confirmed ? 1 : 0;
    // Every target is tracked; random false positives rarely reach 3 hits.
    EXPECT_GE(confirmed, 38U);
    EXPECT_LE(confirmed, 42U);
  }
}

TEST(TrackerConfigTest, DefaultsAreValid) {
  EXPECT_EQ(validate(TrackerConfig{}), std::nullopt);
  const TrackerConfig c;
  EXPECT_EQ(c.history_period_s, 0.5);
  EXPECT_EQ(c.history_length_s, 2.0);
}

TEST(TrackerConfigTest, MessagesNameTheKey) {
  TrackerConfig c;
  c.birth_hits = 0;
  EXPECT_EQ(validate(c), "tracker.birth_hits = 0, expected >= 1");
  c = TrackerConfig{};
  c.death_misses = 0;
  EXPECT_EQ(validate(c), "tracker.death_misses = 0, expected >= 1");
  c = TrackerConfig{};
  c.gating.min_iou = 1.5;
  EXPECT_EQ(validate(c), "tracker.gating.min_iou = 1.5, expected in [0, 1]");
  c = TrackerConfig{};
  c.measurement_noise.position_m = std::nan("");
  EXPECT_EQ(validate(c), "tracker.measurement_noise.position_m = nan, expected in (0, 100]");
  c = TrackerConfig{};
  c.process_noise.accel_psd_m2ps3 = 0.0;
  EXPECT_EQ(validate(c), "tracker.process_noise.accel_psd_m2ps3 = 0, expected in (0, 1000]");
  c = TrackerConfig{};
  c.motion_model = static_cast<MotionModel>(7);
  EXPECT_EQ(validate(c), "tracker.motion_model = 7, expected cv or ctrv");
  c = TrackerConfig{};
  c.accel_window_s = 3.0;
  EXPECT_EQ(validate(c),
            "tracker.accel_window_s = 3, expected in (0, history_length_s + history_period_s]");
  c = TrackerConfig{};
  c.history_period_s = -0.5;
  EXPECT_EQ(validate(c), "tracker.history_period_s = -0.5, expected in (0, 60]");
}

TEST(TrackerConfigTest, TrackerThrowsOnBadConfig) {
  TrackerConfig c;
  c.size_alpha = 0.0;
  try {
    Tracker tracker(c);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "tracker.size_alpha = 0, expected in (0, 1]");
  }
}

}  // namespace
}  // namespace cooperrisk::fusion
