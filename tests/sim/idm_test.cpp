#include "cooperrisk/sim/idm.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace cooperrisk::sim {
namespace {

TEST(IdmTest, FreeRoadAtStandstillGivesMaxAccel) {
  const IdmParams p;
  EXPECT_DOUBLE_EQ(idm_acceleration(p, 0.0, std::nullopt), p.max_accel_mps2);
}

TEST(IdmTest, FreeRoadAtDesiredSpeedGivesZero) {
  const IdmParams p;
  EXPECT_NEAR(idm_acceleration(p, p.desired_speed_mps, std::nullopt), 0.0, 1e-12);
}

TEST(IdmTest, NegativeSpeedIsTreatedAsZero) {
  const IdmParams p;
  EXPECT_DOUBLE_EQ(idm_acceleration(p, -3.0, std::nullopt), p.max_accel_mps2);
  EXPECT_DOUBLE_EQ(desired_gap_m(p, -3.0, 5.0), p.min_gap_m);
}

TEST(IdmTest, LeaderCaseComputedByHand) {
  // Defaults: v0 = 13.9, T = 1.35, a_max = 1.25, b = 1.75, s0 = 2, delta = 4.
  // v = 10, leader at 8 m/s, gap 20 m, dv = 2.
  //   sqrt(a_max b) = sqrt(2.1875) = 1.4790199
  //   s* = 2 + 10*1.35 + 10*2/(2*1.4790199) = 2 + 13.5 + 6.7612340 = 22.2612340
  //   (v/v0)^4 = (0.7194245)^4 = 0.2678803
  //   (s*/s)^2 = (1.1130617)^2 = 1.2389064
  //   a = 1.25 * (1 - 0.2678803 - 1.2389064) = 1.25 * -0.5067867 = -0.6334833
  const IdmParams p;
  EXPECT_NEAR(desired_gap_m(p, 10.0, 2.0), 22.2612340, 1e-6);
  EXPECT_NEAR(idm_acceleration(p, 10.0, Leader{20.0, 8.0}), -0.6334833, 1e-6);
}

TEST(IdmTest, DesiredGapFormula) {
  const IdmParams p;
  EXPECT_DOUBLE_EQ(desired_gap_m(p, 0.0, 0.0), 2.0);          // standstill: s0
  EXPECT_DOUBLE_EQ(desired_gap_m(p, 0.0, -4.0), 2.0);         // v = 0: no dynamic part
  EXPECT_DOUBLE_EQ(desired_gap_m(p, 10.0, 0.0), 2.0 + 13.5);  // s0 + vT
  // Leader pulling away fast: vT + v dv/(2 sqrt(ab)) = 13.5 - 10*20/2.958 < 0 -> s0.
  EXPECT_DOUBLE_EQ(desired_gap_m(p, 10.0, -20.0), 2.0);
  // Receding leader, still positive: 13.5 - 10*1/2.9580399 = 10.1193830.
  EXPECT_NEAR(desired_gap_m(p, 10.0, -1.0), 2.0 + 10.1193830, 1e-6);
}

TEST(IdmTest, NonPositiveGapGivesFiniteMaximumBraking) {
  const IdmParams p;
  for (double gap : {0.0, -1.0, -100.0, std::numeric_limits<double>::quiet_NaN()}) {
    const double a = idm_acceleration(p, 10.0, Leader{gap, 0.0});
    EXPECT_TRUE(std::isfinite(a));
    EXPECT_DOUBLE_EQ(a, -kMaxBrakingMps2);
  }
  // Tiny positive gap: clamped to the same physical limit, never -inf.
  EXPECT_DOUBLE_EQ(idm_acceleration(p, 10.0, Leader{1e-300, 0.0}), -kMaxBrakingMps2);
}

struct Car {
  double pos_m;
  double speed_mps;
};

// Semi-implicit Euler step with speed kept >= 0 (what the simulator will do).
void step(Car& c, double a_mps2, double dt_s) {
  c.speed_mps = std::max(0.0, c.speed_mps + a_mps2 * dt_s);
  c.pos_m += c.speed_mps * dt_s;
}

TEST(IdmTest, FollowerConvergesToEquilibrium) {
  const IdmParams p;
  const double v_lead = 10.0;
  const double dt = 0.01;
  Car leader{60.0, v_lead};
  Car follower{0.0, 0.0};
  for (int i = 0; i < static_cast<int>(120.0 / dt); ++i) {
    const double a = idm_acceleration(p, follower.speed_mps,
                                      Leader{leader.pos_m - follower.pos_m, leader.speed_mps});
    step(follower, a, dt);
    leader.pos_m += v_lead * dt;
  }
  // s_e = s*(v, 0) / sqrt(1 - (v/v0)^4) = 15.5 / sqrt(1 - 0.2678803) = 18.1150967 m.
  const double s_e =
      desired_gap_m(p, v_lead, 0.0) / std::sqrt(1.0 - std::pow(v_lead / p.desired_speed_mps, 4.0));
  EXPECT_NEAR(s_e, 18.1150967, 1e-6);
  EXPECT_NEAR(follower.speed_mps, v_lead, 0.01 * v_lead);
  EXPECT_NEAR(leader.pos_m - follower.pos_m, s_e, 0.01 * s_e);
}

TEST(IdmTest, NoCollisionWhenLeaderBrakesHard) {
  const double dt = 0.01;
  for (const IdmParams& p : {IdmParams{}, IdmParams{13.9, 1.2, 1.5, 1.5, 2.0, 4.0}}) {
    // Start at the equilibrium gap for 13 m/s.
    const double s_e =
        desired_gap_m(p, 13.0, 0.0) / std::sqrt(1.0 - std::pow(13.0 / p.desired_speed_mps, 4.0));
    Car leader{s_e, 13.0};
    Car follower{0.0, 13.0};
    double min_gap = s_e;
    for (int i = 0; i < static_cast<int>(60.0 / dt); ++i) {
      const double a = idm_acceleration(p, follower.speed_mps,
                                        Leader{leader.pos_m - follower.pos_m, leader.speed_mps});
      step(follower, a, dt);
      step(leader, -6.0, dt);
      min_gap = std::min(min_gap, leader.pos_m - follower.pos_m);
    }
    EXPECT_GT(min_gap, 0.5) << "T = " << p.time_headway_s;
    EXPECT_DOUBLE_EQ(leader.speed_mps, 0.0);
    EXPECT_NEAR(follower.speed_mps, 0.0, 1e-9);
  }
}

TEST(IdmTest, CurveSpeedLimit) {
  EXPECT_DOUBLE_EQ(curve_speed_limit_mps(10.0, 2.5), 5.0);    // sqrt(25)
  EXPECT_DOUBLE_EQ(curve_speed_limit_mps(50.0, 2.0), 10.0);   // sqrt(100)
  EXPECT_NEAR(curve_speed_limit_mps(12.0, 3.0), 6.0, 1e-12);  // sqrt(36)
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(curve_speed_limit_mps(0.0, 2.0), inf);
  EXPECT_EQ(curve_speed_limit_mps(-5.0, 2.0), inf);
  EXPECT_EQ(curve_speed_limit_mps(inf, 2.0), inf);
  EXPECT_DOUBLE_EQ(curve_speed_limit_mps(10.0, 0.0), 0.0);
}

TEST(IdmTest, SampleDriverStaysInRanges) {
  const DriverSpread s;
  std::mt19937_64 rng(42);
  double v0_sum = 0.0;
  const int n = 10000;
  for (int i = 0; i < n; ++i) {
    const IdmParams p = sample_driver(s, rng);
    EXPECT_GE(p.desired_speed_mps, 0.5 * s.nominal.desired_speed_mps);
    EXPECT_LE(p.desired_speed_mps, 1.5 * s.nominal.desired_speed_mps);
    EXPECT_GE(p.time_headway_s, 1.2);
    EXPECT_LE(p.time_headway_s, 1.5);
    EXPECT_GE(p.max_accel_mps2, 1.0);
    EXPECT_LE(p.max_accel_mps2, 1.5);
    EXPECT_GE(p.comfort_decel_mps2, 1.5);
    EXPECT_LE(p.comfort_decel_mps2, 2.0);
    EXPECT_DOUBLE_EQ(p.min_gap_m, 2.0);
    EXPECT_DOUBLE_EQ(p.accel_exponent, 4.0);
    v0_sum += p.desired_speed_mps;
  }
  EXPECT_NEAR(v0_sum / n, s.nominal.desired_speed_mps, 0.01 * s.nominal.desired_speed_mps);
}

TEST(IdmTest, SampleDriverIsDeterministicForASeed) {
  std::mt19937_64 a(7);
  std::mt19937_64 b(7);
  for (int i = 0; i < 100; ++i) {
    const IdmParams pa = sample_driver(DriverSpread{}, a);
    const IdmParams pb = sample_driver(DriverSpread{}, b);
    EXPECT_EQ(pa.desired_speed_mps, pb.desired_speed_mps);
    EXPECT_EQ(pa.time_headway_s, pb.time_headway_s);
  }
}

TEST(IdmTest, ImperfectionNeverIncreasesAcceleration) {
  const IdmParams p;
  std::mt19937_64 rng(1);
  for (double a : {1.25, 0.8, 0.1, 0.0, -0.5, -3.0, -kMaxBrakingMps2}) {
    for (int i = 0; i < 1000; ++i) {
      const double out = imperfect_acceleration(a, p, 0.5, rng);
      EXPECT_LE(out, a);
      if (a <= 0.0) {
        EXPECT_EQ(out, a);  // braking is left as the IDM computed it
      } else {
        EXPECT_GE(out, a - 0.5 * p.max_accel_mps2);
      }
    }
  }
  // sigma = 0: the perfect driver.
  EXPECT_EQ(imperfect_acceleration(0.7, p, 0.0, rng), 0.7);
}

TEST(IdmTest, ImperfectionIsDeterministicForASeed) {
  const IdmParams p;
  std::mt19937_64 a(123);
  std::mt19937_64 b(123);
  bool any_change = false;
  for (int i = 0; i < 100; ++i) {
    const double x = imperfect_acceleration(1.0, p, 0.5, a);
    EXPECT_EQ(x, imperfect_acceleration(1.0, p, 0.5, b));
    any_change = any_change || x < 1.0;
  }
  EXPECT_TRUE(any_change);
}

}  // namespace
}  // namespace cooperrisk::sim
