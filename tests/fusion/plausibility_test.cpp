// The misbehaviour check (fusion_server/fusion/plausibility.hpp): hand-built scenes
// where a ghost is, or is not, in another agent's clear view; the sight-line geometry
// against a sampled brute force; validate().
#include "cooperrisk/fusion/plausibility.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace cooperrisk::fusion {
namespace {

constexpr std::int64_t kTickNs = 1'000'000'000'000;
constexpr std::int64_t kMs = 1'000'000;

msg::Detection car_at(double x, double y) {
  return {msg::ObjectClass::kCar, 0.9F, {x, y, 0.8, 4.5, 1.8, 1.6, 0.0}, false, 0.0, 0.0};
}

// Sensors at (x, y), level, looking along +x: sensor frame = world shifted.
SourceFrame frame(std::string id, double x, double y, std::vector<msg::Detection> world_dets,
                  std::int64_t capture_ns = kTickNs) {
  for (auto& d : world_dets) {
    d.box.x_m -= x;
    d.box.y_m -= y;
  }
  return {std::move(id), false, {x, y, 0.0, 0.0, 0.0, 0.0}, capture_ns, std::move(world_dets)};
}

PlausibilityVerdict check(const std::vector<SourceFrame>& frames,
                          const std::vector<geometry::Polygon>& blockers = {},
                          PlausibilityConfig config = {}, double range_m = 100.0) {
  std::vector<PlausibilitySource> sources;
  for (const auto& f : frames) sources.push_back({&f, range_m});
  return check_plausibility(config, sources, blockers);
}

// cav2 claims a car 20 m in front of rsu1; rsu1 sees nothing there: flagged.
TEST(Plausibility, AGhostInAnotherAgentsClearViewIsFlagged) {
  const std::vector<SourceFrame> frames{frame("cav2", 0, 0, {car_at(40, 0)}),
                                        frame("rsu1", 60, 0, {})};
  const PlausibilityVerdict v = check(frames);
  ASSERT_EQ(v.flagged.size(), 2U);
  EXPECT_EQ(v.flagged[0], std::vector<bool>{true});
  EXPECT_EQ(v.witnessed, 1U);
  EXPECT_EQ(v.flagged_count, 1U);
}

// The same car seen by the witness too (1.5 m off: pose noise): confirmed.
TEST(Plausibility, AClaimTheWitnessAlsoSeesStands) {
  const std::vector<SourceFrame> frames{frame("cav2", 0, 0, {car_at(40, 0)}),
                                        frame("rsu1", 60, 0, {car_at(41.5, 0.5)})};
  const PlausibilityVerdict v = check(frames);
  EXPECT_EQ(v.flagged[0], std::vector<bool>{false});
  EXPECT_EQ(v.flagged[1], std::vector<bool>{false});
  EXPECT_EQ(v.witnessed, 2U);
  EXPECT_EQ(v.flagged_count, 0U);
}

// Beyond clear_range_fraction x range (0.5 x 100 m) the witness judges nothing.
TEST(Plausibility, AWitnessTooFarAwayJudgesNothing) {
  const std::vector<SourceFrame> frames{frame("cav2", 0, 0, {car_at(10, 0)}),
                                        frame("rsu1", 61, 0, {})};
  const PlausibilityVerdict v = check(frames);
  EXPECT_EQ(v.flagged[0], std::vector<bool>{false});
  EXPECT_EQ(v.witnessed, 0U);
  // At 49 m it judges.
  const std::vector<SourceFrame> near{frame("cav2", 0, 0, {car_at(12, 0)}),
                                      frame("rsu1", 61, 0, {})};
  EXPECT_EQ(check(near).flagged[0], std::vector<bool>{true});
}

// Right at the witness's sensor (its blind spot) it judges nothing either.
TEST(Plausibility, AClaimInsideTheWitnessBlindSpotStands) {
  const std::vector<SourceFrame> frames{frame("cav2", 0, 0, {car_at(30, 2)}),
                                        frame("rsu1", 31, 0, {})};
  EXPECT_EQ(check(frames).flagged[0], std::vector<bool>{false});
}

// A car the witness detects between itself and the claim hides the claim.
TEST(Plausibility, ADetectedCarInTheSightLineHidesTheClaim) {
  const std::vector<SourceFrame> frames{frame("cav2", 0, 0, {car_at(40, 0)}),
                                        frame("rsu1", 60, 0, {car_at(50, 0.5)})};
  const PlausibilityVerdict v = check(frames);
  EXPECT_EQ(v.flagged[0], std::vector<bool>{false});
  // Moved 5 m aside, the car no longer blocks: flagged.
  const std::vector<SourceFrame> aside{frame("cav2", 0, 0, {car_at(40, 0)}),
                                       frame("rsu1", 60, 0, {car_at(50, 5)})};
  EXPECT_EQ(check(aside).flagged[0], std::vector<bool>{true});
}

// A building between the witness and the claim hides it.
TEST(Plausibility, ABuildingInTheSightLineHidesTheClaim) {
  const std::vector<SourceFrame> frames{frame("cav2", 0, 0, {car_at(40, 0)}),
                                        frame("rsu1", 60, 0, {})};
  const std::vector<geometry::Polygon> building{{{48, -3}, {52, -3}, {52, 3}, {48, 3}}};
  EXPECT_EQ(check(frames, building).flagged[0], std::vector<bool>{false});
  const std::vector<geometry::Polygon> elsewhere{{{48, 10}, {52, 10}, {52, 16}, {48, 16}}};
  EXPECT_EQ(check(frames, elsewhere).flagged[0], std::vector<bool>{true});
}

// Frames captured 0.3 s apart (max 0.15 s) are not compared.
TEST(Plausibility, FramesFarApartInTimeAreNotCompared) {
  const std::vector<SourceFrame> frames{frame("cav2", 0, 0, {car_at(40, 0)}),
                                        frame("rsu1", 60, 0, {}, kTickNs - 300 * kMs)};
  EXPECT_EQ(check(frames).flagged[0], std::vector<bool>{false});
  const std::vector<SourceFrame> close{frame("cav2", 0, 0, {car_at(40, 0)}),
                                       frame("rsu1", 60, 0, {}, kTickNs - 100 * kMs)};
  EXPECT_EQ(check(close).flagged[0], std::vector<bool>{true});
}

// Two witnesses, one confirms, one sees nothing: the confirmation wins. With
// min_contradictions 2, one contradiction alone does not flag.
TEST(Plausibility, AConfirmationOutweighsAContradictionAndTheThresholdCounts) {
  const std::vector<SourceFrame> split{frame("cav2", 0, 0, {car_at(40, 0)}),
                                       frame("rsu1", 60, 0, {}),
                                       frame("rsu2", 40, 20, {car_at(40, 0)})};
  EXPECT_EQ(check(split).flagged[0], std::vector<bool>{false});
  PlausibilityConfig two;
  two.min_contradictions = 2;
  const std::vector<SourceFrame> one{frame("cav2", 0, 0, {car_at(40, 0)}),
                                     frame("rsu1", 60, 0, {})};
  EXPECT_EQ(check(one, {}, two).flagged[0], std::vector<bool>{false});
  const std::vector<SourceFrame> both{frame("cav2", 0, 0, {car_at(40, 0)}),
                                      frame("rsu1", 60, 0, {}), frame("rsu2", 40, 20, {})};
  EXPECT_EQ(check(both, {}, two).flagged[0], std::vector<bool>{true});
}

// Off, an agent without a known range, and a NaN pose judge nothing.
TEST(Plausibility, DisabledUnknownRangeAndNanJudgeNothing) {
  const std::vector<SourceFrame> frames{frame("cav2", 0, 0, {car_at(40, 0)}),
                                        frame("rsu1", 60, 0, {})};
  PlausibilityConfig off;
  off.enabled = false;
  EXPECT_EQ(check(frames, {}, off).flagged_count, 0U);
  EXPECT_EQ(check(frames, {}, {}, 0.0).flagged_count, 0U);
  std::vector<SourceFrame> nan = frames;
  nan[1].sensor_pose.x_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(check(nan).flagged_count, 0U);
}

// segment_distance against a brute force over sampled points of both segments.
TEST(SegmentDistance, MatchesSampledBruteForce) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-10, 10);
  for (int trial = 0; trial < 300; ++trial) {
    const geometry::Vec2 a{u(rng), u(rng)}, b{u(rng), u(rng)}, c{u(rng), u(rng)}, d{u(rng), u(rng)};
    double brute = std::numeric_limits<double>::infinity();
    constexpr int kSteps = 400;
    for (int i = 0; i <= kSteps; ++i) {
      const double s = static_cast<double>(i) / kSteps;
      const geometry::Vec2 p{a.x + s * (b.x - a.x), a.y + s * (b.y - a.y)};
      for (int j = 0; j <= kSteps; ++j) {
        const double t = static_cast<double>(j) / kSteps;
        const geometry::Vec2 q{c.x + t * (d.x - c.x), c.y + t * (d.y - c.y)};
        brute = std::min(brute, std::hypot(p.x - q.x, p.y - q.y));
      }
    }
    // The sampled minimum is above the exact one by at most a sampling step (~0.07 m).
    const double exact = segment_distance(a, b, c, d);
    EXPECT_LE(exact, brute + 1e-9) << trial;
    EXPECT_GE(exact, brute - 0.1) << trial;
  }
}

TEST(PlausibilityConfig, ValidateNamesTheKey) {
  EXPECT_FALSE(validate(PlausibilityConfig{}));
  PlausibilityConfig c;
  c.clear_range_fraction = std::numeric_limits<double>::quiet_NaN();
  ASSERT_TRUE(validate(c));
  EXPECT_NE(validate(c)->find("plausibility.clear_range_fraction"), std::string::npos);
  c = {};
  c.flagged_score_factor = 1.5;
  EXPECT_NE(validate(c)->find("plausibility.flagged_score_factor"), std::string::npos);
  c = {};
  c.min_contradictions = 0;
  EXPECT_NE(validate(c)->find("plausibility.min_contradictions"), std::string::npos);
}

}  // namespace
}  // namespace cooperrisk::fusion
