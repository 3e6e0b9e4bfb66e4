// StateHistory: the 2 Hz sampling grid over 2 s (exact stamps, oldest first), linear
// interpolation between 10 Hz records off the grid, young objects, the tolerance at the
// ends, yaw across +-pi, pruning, out-of-order records and extrapolation.
#include "cooperrisk/fusion/state_history.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace cooperrisk::fusion {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr double kPi = std::numbers::pi;

// A target moving at (2, -1) m/s from the origin; state recorded at `t_ns`.
msg::TrackState moving(std::int64_t t_ns) {
  const double t = static_cast<double>(t_ns) * 1e-9;
  return msg::TrackState{t_ns, 2.0 * t, -1.0 * t, 0.3, 2.0, -1.0};
}

StateHistory default_history() { return StateHistory(0.5, 2.0, 0.05); }

TEST(StateHistoryTest, FiveSamplesAtExactHalfSecondStepsOldestFirst) {
  StateHistory h = default_history();
  for (int k = 0; k <= 30; ++k) ASSERT_TRUE(h.record(moving(k * 100 * kMs)));  // 0..3 s
  const std::int64_t now = 3000 * kMs;
  const auto samples = h.sample(now);
  ASSERT_EQ(samples.size(), 5U);
  EXPECT_EQ(h.max_samples(), 5U);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const std::int64_t expected = now - static_cast<std::int64_t>(4 - i) * 500 * kMs;
    EXPECT_EQ(samples[i].stamp_ns, expected);
    EXPECT_NEAR(samples[i].x_m, moving(expected).x_m, 1e-9);
    EXPECT_NEAR(samples[i].y_m, moving(expected).y_m, 1e-9);
  }
  EXPECT_EQ(samples.back().stamp_ns, now);
}

TEST(StateHistoryTest, InterpolatesRecordsOffTheGrid) {
  StateHistory h = default_history();
  // Records 30 ms off the 100 ms grid: no sample stamp coincides with a record.
  for (int k = 0; k <= 25; ++k) ASSERT_TRUE(h.record(moving(k * 100 * kMs + 30 * kMs)));
  const std::int64_t now = 2480 * kMs;  // between the records at 2.43 and 2.53 s
  const auto samples = h.sample(now);
  ASSERT_EQ(samples.size(), 5U);
  for (const msg::TrackState& s : samples) {
    EXPECT_NEAR(s.x_m, moving(s.stamp_ns).x_m, 1e-9) << s.stamp_ns;
    EXPECT_NEAR(s.y_m, moving(s.stamp_ns).y_m, 1e-9);
  }
  EXPECT_EQ(samples.front().stamp_ns, 480 * kMs);
}

TEST(StateHistoryTest, YoungObjectHasFewerSamplesNewestKept) {
  StateHistory h = default_history();
  for (int k = 0; k <= 7; ++k) ASSERT_TRUE(h.record(moving(1000 * kMs + k * 100 * kMs)));
  const auto samples = h.sample(1700 * kMs);  // 0.7 s old: samples at 1.2 and 1.7 s
  ASSERT_EQ(samples.size(), 2U);
  EXPECT_EQ(samples[0].stamp_ns, 1200 * kMs);
  EXPECT_EQ(samples[1].stamp_ns, 1700 * kMs);
  StateHistory single = default_history();
  ASSERT_TRUE(single.record(moving(0)));
  ASSERT_EQ(single.sample(0).size(), 1U);
  EXPECT_TRUE(StateHistory(0.5, 2.0, 0.0).sample(0).empty());
}

TEST(StateHistoryTest, ToleranceAtTheEnds) {
  StateHistory h = default_history();
  ASSERT_TRUE(h.record(moving(1000 * kMs + 40 * kMs)));  // 40 ms after the grid point
  ASSERT_TRUE(h.record(moving(1540 * kMs)));
  // now = 1.54: grid 1.04 is the first record; grid 0.54 is 0.5 s out -> missing.
  EXPECT_EQ(h.sample(1540 * kMs).size(), 2U);
  // now = 1.5: grid 1.0 is 40 ms before the first record (within 50 ms): it takes the
  // first record's state with the grid stamp; 1.5 interpolates.
  const auto s = h.sample(1500 * kMs);
  ASSERT_EQ(s.size(), 2U);
  EXPECT_EQ(s[0].stamp_ns, 1000 * kMs);
  EXPECT_NEAR(s[0].x_m, moving(1040 * kMs).x_m, 1e-12);
  // 60 ms before the first record: outside the tolerance.
  EXPECT_FALSE(h.at(980 * kMs).has_value());
  EXPECT_TRUE(h.at(1590 * kMs).has_value());
  EXPECT_FALSE(h.at(1600 * kMs).has_value());
}

TEST(StateHistoryTest, YawInterpolatesAcrossPi) {
  msg::TrackState a{0, 0, 0, kPi - 0.1, 0, 0};
  msg::TrackState b{100 * kMs, 0, 0, -kPi + 0.1, 0, 0};
  const msg::TrackState mid = interpolate(a, b, 0.5);
  EXPECT_NEAR(std::abs(mid.yaw_rad), kPi, 1e-12);
  const msg::TrackState q = interpolate(a, b, 0.25);
  EXPECT_NEAR(q.yaw_rad, kPi - 0.05, 1e-12);
  EXPECT_EQ(q.stamp_ns, 25 * kMs);
  EXPECT_NEAR(wrap_angle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(-kPi), kPi, 1e-12);
}

TEST(StateHistoryTest, KeepsOnlyWhatTheGridNeeds) {
  StateHistory h = default_history();
  for (int k = 0; k <= 100; ++k) ASSERT_TRUE(h.record(moving(k * 100 * kMs)));  // 10 s
  // 2.5 s + tolerance of 10 Hz records (and one before) suffice for the grid.
  EXPECT_LE(h.size(), 28U);
  EXPECT_LE(h.oldest()->stamp_ns, 8000 * kMs);
  EXPECT_EQ(h.sample(10000 * kMs).size(), 5U);
}

TEST(StateHistoryTest, OutOfOrderIgnoredSameStampReplaces) {
  StateHistory h = default_history();
  ASSERT_TRUE(h.record(moving(100 * kMs)));
  EXPECT_FALSE(h.record(moving(50 * kMs)));
  msg::TrackState replaced = moving(100 * kMs);
  replaced.x_m = 42.0;
  EXPECT_TRUE(h.record(replaced));
  EXPECT_EQ(h.size(), 1U);
  EXPECT_DOUBLE_EQ(h.latest()->x_m, 42.0);
}

TEST(StateHistoryTest, ExtrapolatesAtConstantVelocity) {
  StateHistory h = default_history();
  ASSERT_TRUE(h.record(moving(1000 * kMs)));
  ASSERT_TRUE(h.record(moving(1100 * kMs)));
  const auto later = h.extrapolated(1600 * kMs);
  ASSERT_TRUE(later.has_value());
  EXPECT_NEAR(later->x_m, moving(1600 * kMs).x_m, 1e-9);
  const auto earlier = h.extrapolated(500 * kMs);
  ASSERT_TRUE(earlier.has_value());
  EXPECT_NEAR(earlier->y_m, moving(500 * kMs).y_m, 1e-9);
  EXPECT_FALSE(StateHistory(0.5, 2.0, 0.05).extrapolated(0).has_value());
}

TEST(StateHistoryTest, RejectsBadParameters) {
  EXPECT_THROW(StateHistory(0.0, 2.0, 0.05), std::invalid_argument);
  EXPECT_THROW(StateHistory(0.5, -1.0, 0.05), std::invalid_argument);
  EXPECT_THROW(StateHistory(0.5, 2.0, std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace cooperrisk::fusion
