// The MPC (paper Eq. 11-20): gradients against finite differences, convergence to the
// desired speed and the path without risk, reaction to a static risk blob, limits, the
// warm start and the fallback stop.
#include "cooperrisk/planner/mpc.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace cooperrisk::planner {
namespace {

/// A Gaussian hump of risk at a point (a parked obstacle), growing with speed and
/// depending on heading, so every gradient component is exercised.
class Blob final : public RiskSource {
 public:
  Blob(double x, double y, double height, double sigma, double yaw_gain = 0.0)
      : x_(x), y_(y), h_(height), s_(sigma), yaw_gain_(yaw_gain) {}
  RiskSample evaluate(const EgoPose& e, double t_s) const override {
    const double dx = e.x_m - x_, dy = e.y_m - y_;
    const double time_gain = 1.0 + 0.1 * t_s;
    const double speed_gain = 1.0 + 0.05 * e.speed_mps;
    const double yaw_gain = 1.0 + yaw_gain_ * std::sin(e.yaw_rad);
    const double g = h_ * std::exp(-(dx * dx + dy * dy) / (2 * s_ * s_));
    const double v = g * time_gain * speed_gain * yaw_gain;
    return {v, -dx / (s_ * s_) * v, -dy / (s_ * s_) * v,
            g * time_gain * speed_gain * yaw_gain_ * std::cos(e.yaw_rad),
            g * time_gain * 0.05 * yaw_gain};
  }

 private:
  double x_, y_, h_, s_, yaw_gain_;
};

ReferencePath straight(double length = 300.0) {
  std::string error;
  return *ReferencePath::create({{0, 0}, {length, 0}}, &error);
}

ReferencePath left_turn() {
  std::vector<map::Point2> p{{-40, -15}};
  for (int i = 0; i <= 30; ++i) {
    const double a = -std::numbers::pi / 2 + std::numbers::pi / 2 * i / 30;
    p.push_back({15 * std::cos(a), 15 * std::sin(a)});
  }
  p.push_back({15, 60});
  std::string error;
  return *ReferencePath::create(p, &error);
}

TEST(Mpc, GradientMatchesFiniteDifferences) {
  MpcConfig config;
  config.desired_speed_mps = 9.0;
  config.corridor_half_width_m = 0.3;  // x0 starts outside: the corridor term is active
  config.q_corridor = 1000.0;
  const MpcPlanner planner(config);
  const ReferencePath path = left_turn();
  const Blob blob(0.0, -13.0, 50.0, 4.0, 0.3);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> accel(-1.0, 1.0), steer(-0.1, 0.1);
  std::vector<Control> u(config.horizon_steps);
  for (Control& c : u) c = {accel(rng), steer(rng)};
  const PathState x0{20.0, 7.0, 0.4, 0.05};
  const Control applied{0.5, 0.02};  // the rate term's U_{-1}
  const std::vector<Control> g = planner.gradient(x0, path, &blob, u, applied);
  ASSERT_EQ(g.size(), u.size());
  const double h = 1e-6;
  double worst = 0.0;
  for (std::size_t k = 0; k < u.size(); ++k) {
    for (int channel = 0; channel < 2; ++channel) {
      auto plus = u, minus = u;
      double& p = channel == 0 ? plus[k].accel_mps2 : plus[k].steer_rad;
      double& m = channel == 0 ? minus[k].accel_mps2 : minus[k].steer_rad;
      p += h;
      m -= h;
      const double fd = (planner.cost(x0, path, &blob, plus, nullptr, applied).total() -
                         planner.cost(x0, path, &blob, minus, nullptr, applied).total()) /
                        (2 * h);
      const double analytic = channel == 0 ? g[k].accel_mps2 : g[k].steer_rad;
      const double error = std::abs(fd - analytic) / std::max(1.0, std::abs(fd));
      worst = std::max(worst, error);
      EXPECT_LT(error, 1e-5) << "k = " << k << " channel " << channel << " fd " << fd
                             << " analytic " << analytic;
    }
  }
  RecordProperty("worst_relative_error", std::to_string(worst));
}

/// Drives the plan's first control for one step, `seconds` long (receding horizon).
std::vector<PathState> drive(const MpcPlanner& planner, const ReferencePath& path,
                             const RiskSource* risk, PathState x, double seconds) {
  const MpcConfig& c = planner.config();
  std::vector<PathState> trace{x};
  std::vector<Control> warm;
  for (double t = 0; t < seconds; t += c.dt_s) {
    const MpcSolution plan = planner.solve(x, path, risk, warm);
    x = plan.states[1];
    warm = shift_controls(plan.controls, c.dt_s, c.dt_s, c.horizon_steps);
    trace.push_back(x);
  }
  return trace;
}

TEST(Mpc, WithoutRiskConvergesToDesiredSpeedAndPath) {
  MpcConfig config;
  config.desired_speed_mps = 10.0;
  const MpcPlanner planner(config);
  const ReferencePath path = straight();
  const auto trace = drive(planner, path, nullptr, {0.0, 5.0, 1.0, 0.0}, 10.0);
  EXPECT_NEAR(trace.back().v_mps, 10.0, 0.2);
  EXPECT_NEAR(trace.back().l_m, 0.0, 0.1);
  EXPECT_NEAR(trace.back().phi_rad, 0.0, 0.02);
  // On a curved path too: it follows the turn at the desired speed.
  const ReferencePath turn = left_turn();
  const auto curve = drive(planner, turn, nullptr, {5.0, 8.0, 0.0, 0.0}, 5.0);
  for (const PathState& x : curve) EXPECT_LT(std::abs(x.l_m), 0.5) << "s = " << x.s_m;
  EXPECT_NEAR(curve.back().v_mps, 10.0, 0.5);
}

TEST(Mpc, StaticRiskBlobOnThePathMakesThePlanSlowDownOrSwerve) {
  // The paper's cost, free to swerve: the corridor's case is the next test (held within
  // 1 m of its lane, this plan instead speeds past the blob: less time in its risk).
  MpcConfig config;
  config.desired_speed_mps = 10.0;
  config.q_corridor = 0.0;
  MpcConfig blind_config = config;
  blind_config.risk_weight = 0.0;
  const MpcPlanner aware(config), blind(blind_config);
  const ReferencePath path = straight();
  // Half a metre right of the path: the symmetry of a blob dead ahead is a saddle.
  const Blob blob(25.0, -0.5, 40.0, 3.0);
  const PathState x0{0.0, 10.0, 0.0, 0.0};
  const MpcSolution a = aware.solve(x0, path, &blob, {});
  const MpcSolution b = blind.solve(x0, path, &blob, {});
  // The blind plan drives straight through the blob; the aware one avoids the worst.
  auto peak_risk = [&](const MpcSolution& s) {
    double peak = 0.0;
    for (std::size_t k = 1; k < s.states.size(); ++k) {
      peak = std::max(peak, blob.evaluate(MpcPlanner::world_pose(path, s.states[k]),
                                          static_cast<double>(k) * config.dt_s)
                                .value);
    }
    return peak;
  };
  EXPECT_LT(peak_risk(a), 0.5 * peak_risk(b));
  double max_lateral = 0.0;
  for (const PathState& x : a.states) max_lateral = std::max(max_lateral, std::abs(x.l_m));
  const bool slowed = a.states.back().s_m < b.states.back().s_m - 2.0;
  EXPECT_TRUE(slowed || max_lateral > 1.0) << "end s " << a.states.back().s_m << " vs "
                                           << b.states.back().s_m << ", max |l| " << max_lateral;
  EXPECT_LT(a.cost.total(), aware.cost(x0, path, &blob, b.controls).total());
}

TEST(Mpc, TheCorridorKeepsThePlanOnTheRoad) {
  // The blob of the test above, which the plan clears by swerving several metres
  // without a corridor: with a 1 m corridor it stays close to its lane, and still takes
  // less risk than the risk-blind plan.
  MpcConfig config;  // the default corridor: 1 m, 1000
  config.desired_speed_mps = 10.0;
  ASSERT_EQ(config.q_corridor, 1000.0);
  MpcConfig wide = config;
  wide.q_corridor = 0.0;  // the paper's cost: no corridor
  MpcConfig blind_config = config;
  blind_config.risk_weight = 0.0;
  const ReferencePath path = straight();
  const Blob blob(25.0, -0.5, 40.0, 3.0);
  const PathState x0{0.0, 10.0, 0.0, 0.0};
  const MpcPlanner on_road_planner(config);
  const MpcSolution on_road = on_road_planner.solve(x0, path, &blob, {});
  const MpcSolution swerving = MpcPlanner(wide).solve(x0, path, &blob, {});
  const MpcSolution blind = MpcPlanner(blind_config).solve(x0, path, &blob, {});
  auto max_lateral = [](const MpcSolution& s) {
    double m = 0.0;
    for (const PathState& x : s.states) m = std::max(m, std::abs(x.l_m));
    return m;
  };
  EXPECT_GT(max_lateral(swerving), 2.0);
  EXPECT_LT(max_lateral(on_road), config.corridor_half_width_m + 0.3);
  EXPECT_LT(on_road.cost.risk, on_road_planner.cost(x0, path, &blob, blind.controls).risk);
  // Outside the corridor the term is exactly q (|l| - w)^2 per step: one state 0.5 m out.
  MpcConfig only_corridor;
  only_corridor.q_s = only_corridor.q_v = only_corridor.q_l = only_corridor.q_phi = 0.0;
  only_corridor.r_accel = only_corridor.r_steer = 0.0;
  only_corridor.r_accel_rate = only_corridor.r_steer_rate = 0.0;
  only_corridor.horizon_steps = 1;
  only_corridor.q_corridor = 1000.0;
  const PathState sideways{0.0, 0.0, only_corridor.corridor_half_width_m + 0.5, 0.0};
  EXPECT_NEAR(MpcPlanner(only_corridor).cost(sideways, path, nullptr, {Control{}}).tracking,
              only_corridor.q_corridor * 0.25, 1e-12);
}

TEST(Mpc, LimitsAreNeverViolated) {
  MpcConfig config;
  config.max_speed_mps = 15.0;
  config.desired_speed_mps = 15.0;
  const MpcPlanner planner(config);
  const ReferencePath path = left_turn();
  const Blob blob(0.0, -15.0, 500.0, 2.0, 0.5);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> wild(-50.0, 50.0), speed(0.0, 15.0), lat(-2.0, 2.0);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<Control> warm(config.horizon_steps);
    for (Control& c : warm) c = {wild(rng), wild(rng)};
    const PathState x0{speed(rng), speed(rng), lat(rng), 0.1 * lat(rng)};
    const MpcSolution s =
        planner.solve(x0, path, &blob, trial % 2 == 0 ? warm : std::vector<Control>{});
    ASSERT_EQ(s.controls.size(), config.horizon_steps);
    ASSERT_EQ(s.states.size(), config.horizon_steps + 1);
    for (std::size_t k = 0; k < s.controls.size(); ++k) {
      EXPECT_LE(std::abs(s.controls[k].accel_mps2), config.max_accel_mps2 + 1e-12);
      EXPECT_LE(std::abs(s.controls[k].steer_rad), config.max_steer_rad + 1e-12);
      EXPECT_GE(s.states[k + 1].v_mps, -1e-9);
      EXPECT_LE(s.states[k + 1].v_mps, config.max_speed_mps + 1e-9);
      // The states are the dynamics of the controls.
      EXPECT_NEAR(s.states[k + 1].v_mps, s.states[k].v_mps + config.dt_s * s.controls[k].accel_mps2,
                  1e-9);
    }
    EXPECT_TRUE(std::isfinite(s.cost.total()));
  }
}

TEST(Mpc, WarmStartNeedsFewIterationsForTheColdStartsResult) {
  MpcConfig config;
  const MpcPlanner planner(config);
  const ReferencePath path = straight();
  const Blob blob(30.0, 0.5, 30.0, 3.0);
  const PathState x0{0.0, 8.0, 0.0, 0.0};
  const MpcSolution cold = planner.solve(x0, path, &blob, {});
  EXPECT_EQ(cold.iterations <= config.cold_iterations, true);
  // One step later, warm-started from the shifted plan, 10 iterations get as low a cost
  // as 150 from zero controls do.
  const PathState x1 = cold.states[1];
  const auto warm = shift_controls(cold.controls, config.dt_s, config.dt_s, config.horizon_steps);
  const MpcSolution warm_plan = planner.solve(x1, path, &blob, warm);
  const MpcSolution cold_plan = planner.solve(x1, path, &blob, {});
  EXPECT_LE(warm_plan.iterations, config.warm_iterations);
  EXPECT_LT(warm_plan.cost.total(), cold_plan.cost.total() * 1.05);
}

TEST(Mpc, ShiftControlsDropsElapsedStepsAndRepeatsTheLast) {
  const std::vector<Control> u{{1, 0.1}, {2, 0.2}, {3, 0.3}};
  const auto shifted = shift_controls(u, 0.2, 0.1, 3);
  ASSERT_EQ(shifted.size(), 3u);
  EXPECT_EQ(shifted[0].accel_mps2, 3.0);
  EXPECT_EQ(shifted[2].accel_mps2, 3.0);
  EXPECT_EQ(shift_controls(u, 0.0, 0.1, 2)[1].accel_mps2, 2.0);
  EXPECT_TRUE(shift_controls({}, 0.1, 0.1, 3).empty());
}

TEST(Mpc, StopPlanBrakesComfortablyToAStandstillOnThePath) {
  MpcConfig config;
  config.horizon_steps = 60;
  const ReferencePath path = left_turn();
  const MpcSolution s = stop_plan(config, {10.0, 8.0, 0.3, 0.0}, path, 2.0);
  ASSERT_EQ(s.states.size(), 61u);
  for (std::size_t k = 0; k < s.controls.size(); ++k) {
    EXPECT_GE(s.controls[k].accel_mps2, -2.0 - 1e-12);
    EXPECT_LE(s.states[k + 1].v_mps, s.states[k].v_mps + 1e-12);
  }
  EXPECT_NEAR(s.states.back().v_mps, 0.0, 1e-9);  // 8 m/s at 2 m/s^2 stops within 4 s
  EXPECT_LT(std::abs(s.states.back().l_m), 0.5);
}

TEST(Mpc, BadConfigIsRejectedWithTheKey) {
  MpcConfig config;
  config.dt_s = 0.0;
  EXPECT_NE(validate(config).find("dt_s"), std::string::npos);
  config = {};
  config.q_v = std::nan("");
  EXPECT_NE(validate(config).find("q_v"), std::string::npos);
  config = {};
  config.desired_speed_mps = 30.0;
  EXPECT_THROW(MpcPlanner{config}, std::invalid_argument);
}

}  // namespace
}  // namespace cooperrisk::planner
