#include "cooperrisk/planner/mpc.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "angle.hpp"

namespace cooperrisk::planner {
namespace {

bool positive(double x) { return x > 0.0 && std::isfinite(x); }
bool non_negative(double x) { return x >= 0.0 && std::isfinite(x); }

/// A plan's rollout: states, the risk samples at states 1..N and the cost.
struct Rollout {
  std::vector<PathState> states;
  std::vector<RiskSample> risk;        // [k - 1] at states[k]; zeros without a source
  std::vector<PathPoint> path_points;  // [k] the path at states[k].s
  CostTerms cost;
};

PathState step(const MpcConfig& c, const PathState& x, const Control& u, double curvature) {
  return {x.s_m + c.dt_s * x.v_mps, x.v_mps + c.dt_s * u.accel_mps2,
          x.l_m + c.dt_s * x.v_mps * x.phi_rad,
          x.phi_rad + c.dt_s * x.v_mps * (u.steer_rad / c.wheelbase_m - curvature)};
}

/// The control clamped to the limits, the speed bounds as bounds on a given x.
Control project(const MpcConfig& c, const PathState& x, Control u) {
  const double lower = std::max(-c.max_accel_mps2, -x.v_mps / c.dt_s);
  const double upper =
      std::max(lower, std::min(c.max_accel_mps2, (c.max_speed_mps - x.v_mps) / c.dt_s));
  u.accel_mps2 = std::clamp(u.accel_mps2, lower, upper);
  u.steer_rad = std::clamp(u.steer_rad, -c.max_steer_rad, c.max_steer_rad);
  return u;
}

/// How far |l| is beyond the corridor's half width (0 inside).
double corridor_excess(const MpcConfig& c, double l_m) {
  return std::max(0.0, std::abs(l_m) - c.corridor_half_width_m);
}

EgoPose pose_on(const PathPoint& p, const PathState& x) {
  const double sin_h = std::sin(p.heading_rad);
  const double cos_h = std::cos(p.heading_rad);
  return {p.x_m - x.l_m * sin_h, p.y_m + x.l_m * cos_h,
          detail::wrap_angle(p.heading_rad + x.phi_rad), x.v_mps};
}

}  // namespace

std::string validate(const MpcConfig& c) {
  if (c.horizon_steps < 1 || c.horizon_steps > 1000) return "horizon_steps: must be in [1, 1000]";
  if (!positive(c.dt_s)) return "dt_s: must be > 0";
  if (!positive(c.wheelbase_m)) return "wheelbase_m: must be > 0";
  if (!non_negative(c.desired_speed_mps)) return "desired_speed_mps: must be >= 0";
  for (const auto& [name, value] : {std::pair{"q_s", c.q_s},
                                    {"q_v", c.q_v},
                                    {"q_l", c.q_l},
                                    {"q_phi", c.q_phi},
                                    {"r_accel", c.r_accel},
                                    {"r_steer", c.r_steer},
                                    {"q_corridor", c.q_corridor},
                                    {"risk_weight", c.risk_weight}}) {
    if (!non_negative(value)) return std::string(name) + ": must be >= 0 and finite";
  }
  if (!positive(c.corridor_half_width_m)) return "corridor_half_width_m: must be > 0";
  if (!positive(c.max_accel_mps2)) return "max_accel_mps2: must be > 0";
  if (!positive(c.max_steer_rad) || c.max_steer_rad >= 1.5)
    return "max_steer_rad: must be in (0, 1.5)";
  if (!positive(c.max_speed_mps)) return "max_speed_mps: must be > 0";
  if (c.desired_speed_mps > c.max_speed_mps)
    return "desired_speed_mps: must not exceed max_speed_mps";
  if (c.max_step_halvings > 60) return "max_step_halvings: must be <= 60";
  return {};
}

MpcPlanner::MpcPlanner(MpcConfig config) : config_(config) {
  if (const std::string error = validate(config_); !error.empty())
    throw std::invalid_argument("planner.mpc." + error);
}

EgoPose MpcPlanner::world_pose(const ReferencePath& path, const PathState& x) {
  return pose_on(path.at(x.s_m), x);
}

PathState MpcPlanner::path_state(const ReferencePath& path, const EgoPose& pose) {
  const PathCoordinates c = path.project(pose.x_m, pose.y_m);
  return {c.s_m, pose.speed_mps, c.l_m,
          detail::wrap_angle(pose.yaw_rad - path.at(c.s_m).heading_rad)};
}

namespace {

Rollout roll_out(const MpcConfig& c, const PathState& x0, const ReferencePath& path,
                 const RiskSource* risk, const std::vector<Control>& controls,
                 const std::optional<Control>& applied) {
  const std::size_t n = controls.size();
  Rollout r;
  r.states.resize(n + 1);
  r.path_points.resize(n + 1);
  r.risk.assign(n, RiskSample{});
  r.states[0] = x0;
  r.path_points[0] = path.at(x0.s_m);
  for (std::size_t k = 0; k < n; ++k) {
    r.states[k + 1] = step(c, r.states[k], controls[k], r.path_points[k].curvature_1pm);
    r.path_points[k + 1] = path.at(r.states[k + 1].s_m);
    const PathState& x = r.states[k + 1];
    const double t = static_cast<double>(k + 1) * c.dt_s;
    if (risk != nullptr && c.risk_weight > 0.0) {
      r.risk[k] = risk->evaluate(pose_on(r.path_points[k + 1], x), t);
      r.cost.risk += c.risk_weight * r.risk[k].value;
    }
    const double ds = x.s_m - (x0.s_m + c.desired_speed_mps * t);
    const double dv = x.v_mps - c.desired_speed_mps;
    r.cost.tracking +=
        c.q_s * ds * ds + c.q_v * dv * dv + c.q_l * x.l_m * x.l_m + c.q_phi * x.phi_rad * x.phi_rad;
    const double outside = corridor_excess(c, x.l_m);
    r.cost.tracking += c.q_corridor * outside * outside;
    r.cost.effort += c.r_accel * controls[k].accel_mps2 * controls[k].accel_mps2 +
                     c.r_steer * controls[k].steer_rad * controls[k].steer_rad;
    const Control* before = k > 0 ? &controls[k - 1] : (applied ? &*applied : nullptr);
    if (before != nullptr) {
      const double da = controls[k].accel_mps2 - before->accel_mps2;
      const double dd = controls[k].steer_rad - before->steer_rad;
      r.cost.effort += c.r_accel_rate * da * da + c.r_steer_rate * dd * dd;
    }
  }
  return r;
}

std::vector<Control> back_propagate(const MpcConfig& c, const PathState& x0, const Rollout& r,
                                    const std::vector<Control>& controls,
                                    const std::optional<Control>& applied) {
  const std::size_t n = controls.size();
  std::vector<Control> grad(n);
  // Adjoint lambda_{k+1} = dJ/dX_{k+1} (including everything downstream).
  double ls = 0.0, lv = 0.0, ll = 0.0, lp = 0.0;
  for (std::size_t k = n; k-- > 0;) {
    // Add the state cost gradient at X_{k+1}.
    const PathState& x = r.states[k + 1];
    const PathPoint& p = r.path_points[k + 1];
    const double t = static_cast<double>(k + 1) * c.dt_s;
    const double ds = x.s_m - (x0.s_m + c.desired_speed_mps * t);
    double gs = 2.0 * c.q_s * ds;
    double gv = 2.0 * c.q_v * (x.v_mps - c.desired_speed_mps);
    double gl = 2.0 * c.q_l * x.l_m;
    gl += 2.0 * c.q_corridor * corridor_excess(c, x.l_m) * (x.l_m < 0.0 ? -1.0 : 1.0);
    double gp = 2.0 * c.q_phi * x.phi_rad;
    if (c.risk_weight > 0.0) {
      const RiskSample& v = r.risk[k];
      const double cos_h = std::cos(p.heading_rad);
      const double sin_h = std::sin(p.heading_rad);
      // d(pose)/ds of pose_on(): x = x(s) - l sin h(s), y = y(s) + l cos h(s), yaw = h + phi.
      const double dx_ds = p.dx_ds - x.l_m * cos_h * p.dheading_ds;
      const double dy_ds = p.dy_ds - x.l_m * sin_h * p.dheading_ds;
      gs += c.risk_weight * (v.d_x * dx_ds + v.d_y * dy_ds + v.d_yaw * p.dheading_ds);
      gl += c.risk_weight * (-v.d_x * sin_h + v.d_y * cos_h);
      gp += c.risk_weight * v.d_yaw;
      gv += c.risk_weight * v.d_speed;
    }
    ls += gs;
    lv += gv;
    ll += gl;
    lp += gp;
    // dJ/dU_k = dEffort/dU_k + B_k^T lambda_{k+1}.
    const PathState& xk = r.states[k];
    const Control& u = controls[k];
    grad[k].accel_mps2 = 2.0 * c.r_accel * u.accel_mps2 + c.dt_s * lv;
    grad[k].steer_rad = 2.0 * c.r_steer * u.steer_rad + c.dt_s * xk.v_mps / c.wheelbase_m * lp;
    // The rate term: U_k - U_{k-1} (if there is a U_{k-1}) and U_{k+1} - U_k.
    const Control* before = k > 0 ? &controls[k - 1] : (applied ? &*applied : nullptr);
    if (before != nullptr) {
      grad[k].accel_mps2 += 2.0 * c.r_accel_rate * (u.accel_mps2 - before->accel_mps2);
      grad[k].steer_rad += 2.0 * c.r_steer_rate * (u.steer_rad - before->steer_rad);
    }
    if (k + 1 < n) {
      grad[k].accel_mps2 -= 2.0 * c.r_accel_rate * (controls[k + 1].accel_mps2 - u.accel_mps2);
      grad[k].steer_rad -= 2.0 * c.r_steer_rate * (controls[k + 1].steer_rad - u.steer_rad);
    }
    // lambda_k = A_k^T lambda_{k+1} (the state cost at X_k is added next round).
    const PathPoint& pk = r.path_points[k];
    const double new_ls = ls - c.dt_s * xk.v_mps * pk.curvature_slope_1pm2 * lp;
    const double new_lv = c.dt_s * ls + lv + c.dt_s * xk.phi_rad * ll +
                          c.dt_s * (u.steer_rad / c.wheelbase_m - pk.curvature_1pm) * lp;
    const double new_lp = c.dt_s * xk.v_mps * ll + lp;
    ls = new_ls;
    lv = new_lv;
    lp = new_lp;
  }
  return grad;
}

}  // namespace

CostTerms MpcPlanner::cost(const PathState& x0, const ReferencePath& path, const RiskSource* risk,
                           const std::vector<Control>& controls, std::vector<PathState>* states,
                           std::optional<Control> applied) const {
  Rollout r = roll_out(config_, x0, path, risk, controls, applied);
  if (states != nullptr) *states = std::move(r.states);
  return r.cost;
}

std::vector<Control> MpcPlanner::gradient(const PathState& x0, const ReferencePath& path,
                                          const RiskSource* risk,
                                          const std::vector<Control>& controls,
                                          std::optional<Control> applied) const {
  return back_propagate(config_, x0, roll_out(config_, x0, path, risk, controls, applied), controls,
                        applied);
}

MpcSolution MpcPlanner::solve(const PathState& x0, const ReferencePath& path,
                              const RiskSource* risk, const std::vector<Control>& warm_start,
                              std::optional<std::size_t> iterations,
                              std::optional<Control> applied) const {
  const MpcConfig& c = config_;
  const std::size_t n = c.horizon_steps;
  const bool warm = !warm_start.empty();
  const std::size_t budget = iterations.value_or(warm ? c.warm_iterations : c.cold_iterations);

  // Feasible start: the warm start (resized) projected along its own rollout.
  std::vector<Control> u(n);
  for (std::size_t k = 0; k < n && warm; ++k) u[k] = warm_start[std::min(k, warm_start.size() - 1)];
  auto make_feasible = [&](std::vector<Control>& controls) {
    PathState x = x0;
    double curvature = path.at(x.s_m).curvature_1pm;
    for (Control& control : controls) {
      control = project(c, x, control);
      x = step(c, x, control, curvature);
      curvature = path.at(x.s_m).curvature_1pm;
    }
  };
  make_feasible(u);
  Rollout current = roll_out(c, x0, path, risk, u, applied);

  // Diagonal of the tracking cost's Gauss-Newton Hessian per control (the step scale).
  auto scales = [&](const Rollout& r) {
    std::vector<Control> d(n);
    const double dt2 = c.dt_s * c.dt_s;
    for (std::size_t k = 0; k < n; ++k) {
      const double vk = std::max(r.states[k].v_mps, 0.0);
      // The rate term couples neighbours; its diagonal is 2 r_rate (1 at the ends).
      double ha = c.r_accel + 2.0 * c.r_accel_rate, hd = c.r_steer + 2.0 * c.r_steer_rate;
      for (std::size_t j = k + 1; j <= n; ++j) {
        const double lag = static_cast<double>(j - k - 1);
        ha += c.q_v * dt2 + c.q_s * (lag * dt2) * (lag * dt2);
        const double dphi = c.dt_s * vk / c.wheelbase_m;
        const double dl = lag * c.dt_s * vk * dphi;
        const double q_lateral =
            c.q_l + (corridor_excess(c, r.states[j].l_m) > 0.0 ? c.q_corridor : 0.0);
        hd += c.q_phi * dphi * dphi + q_lateral * dl * dl;
      }
      d[k] = {2.0 * std::max(ha, 1e-9), 2.0 * std::max(hd, 1e-9)};
    }
    return d;
  };

  MpcSolution solution;
  double alpha = 1.0;
  std::vector<Control> trial(n);
  for (std::size_t it = 0; it < budget; ++it) {
    const std::vector<Control> g = back_propagate(c, x0, current, u, applied);
    const std::vector<Control> d = scales(current);
    ++solution.iterations;
    bool decreased = false;
    for (std::size_t h = 0; h <= c.max_step_halvings; ++h, alpha *= 0.5) {
      for (std::size_t k = 0; k < n; ++k) {
        // A full step is at most the control's limit (a trust region): beyond it the
        // projection would cut every halving to the same point.
        trial[k] = {u[k].accel_mps2 - alpha * std::clamp(g[k].accel_mps2 / d[k].accel_mps2,
                                                          -c.max_accel_mps2, c.max_accel_mps2),
                    u[k].steer_rad - alpha * std::clamp(g[k].steer_rad / d[k].steer_rad,
                                                         -c.max_steer_rad, c.max_steer_rad)};
      }
      make_feasible(trial);
      Rollout candidate = roll_out(c, x0, path, risk, trial, applied);
      if (candidate.cost.total() < current.cost.total()) {
        u.swap(trial);
        current = std::move(candidate);
        decreased = true;
        break;
      }
    }
    if (!decreased) {
      solution.converged = true;
      break;
    }
    alpha = std::min(1.0, alpha * 2.0);
  }
  solution.states = std::move(current.states);
  solution.controls = std::move(u);
  solution.cost = current.cost;
  return solution;
}

std::vector<Control> shift_controls(const std::vector<Control>& previous, double elapsed_s,
                                    double dt_s, std::size_t steps) {
  if (previous.empty()) return {};
  const auto skip = elapsed_s > 0.0 && dt_s > 0.0
                        ? static_cast<std::size_t>(std::floor(elapsed_s / dt_s + 1e-9))
                        : std::size_t{0};
  std::vector<Control> out(steps);
  for (std::size_t k = 0; k < steps; ++k)
    out[k] = previous[std::min(k + skip, previous.size() - 1)];
  return out;
}

MpcSolution stop_plan(const MpcConfig& config, const PathState& x0, const ReferencePath& path,
                      double decel_mps2) {
  const MpcConfig& c = config;
  std::vector<Control> u(c.horizon_steps);
  PathState x = x0;
  for (Control& control : u) {
    const PathPoint p = path.at(x.s_m);
    control.accel_mps2 = -std::min(std::abs(decel_mps2), c.max_accel_mps2);
    control.steer_rad = std::atan(c.wheelbase_m * p.curvature_1pm) - 0.5 * x.phi_rad -
                        0.1 * x.l_m / std::max(x.v_mps, 1.0);
    control = project(c, x, control);
    x = step(c, x, control, p.curvature_1pm);
  }
  MpcSolution solution;
  solution.cost = MpcPlanner(config).cost(x0, path, nullptr, u, &solution.states);
  solution.controls = std::move(u);
  solution.converged = true;
  return solution;
}

}  // namespace cooperrisk::planner
