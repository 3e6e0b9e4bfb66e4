#pragma once
// The risk-aware MPC of paper Section III-D (Eq. 11-20).
//
// State X = [s, v, l, phi] in the frame of a ReferencePath (s along it, l to its left,
// phi the heading relative to the path), control U = [a, delta] (acceleration, front
// wheel angle). Dynamics, per step of dt (Eq. 13-15, plus the path's curvature kappa(s)
// so that phi stays relative to a curved path; kappa = 0 gives the paper's equations):
//   s' = s + dt v            v' = v + dt a
//   l' = l + dt v phi        phi' = phi + dt v (delta / wheelbase - kappa(s))
// Cost over k = 1..N (Eq. 16-17, plus a small control-effort term that the paper leaves
// out; set its weights to 0 for the paper's cost):
//   J = sum_k  w_risk V^h(X_k, t_k) + (X_k - X_k^d)^T Q (X_k - X_k^d) + U_{k-1}^T R U_{k-1}
//         + (U_{k-1} - U_{k-2})^T R_rate (U_{k-1} - U_{k-2})
//   X_k^d = [s_0 + v* t_k, v*, 0, 0]; U_{-1} = the control being applied now, if given
//   (comfort: the rate term penalises jerk and steering rate, also across plans).
// V^h is read at the world pose of X_k from a RiskSource (a received map or the analytic
// field). Solved by gradient descent through the dynamics (Eq. 18-20): the gradient of J
// with respect to every control by back-propagation over the horizon (exact for the
// dynamics above), a step scaled per control by the diagonal of the tracking cost's
// Gauss-Newton Hessian (so early and late controls move alike), halved until J
// decreases, then projected onto the limits: |a| <= max_accel, |delta| <= max_steer,
// 0 <= v <= max_speed (the speed bounds as bounds on a given the state). Warm start from
// the previous plan's controls shifted by the time since it (shift_controls()).
//
// Threading: a MpcPlanner is immutable; solve() is const and reentrant.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "cooperrisk/planner/reference_path.hpp"
#include "cooperrisk/planner/risk_source.hpp"

namespace cooperrisk::planner {

struct PathState {
  double s_m = 0.0;
  double v_mps = 0.0;
  double l_m = 0.0;
  double phi_rad = 0.0;
};

struct Control {
  double accel_mps2 = 0.0;
  double steer_rad = 0.0;
};

struct MpcConfig {
  std::size_t horizon_steps = 30;
  double dt_s = 0.1;
  /// Distance between the axles, l_fr of Eq. 15 [m].
  double wheelbase_m = 2.8;
  /// v* of Eq. 17 [m/s].
  double desired_speed_mps = 10.0;
  /// Q = diag(q_s, q_v, q_l, q_phi) of Eq. 16.
  double q_s = 0.05;
  double q_v = 1.0;
  double q_l = 1.0;
  double q_phi = 4.0;
  /// R = diag(r_accel, r_steer): control effort (not in the paper).
  double r_accel = 0.05;
  double r_steer = 1.0;
  /// R_rate = diag(r_accel_rate, r_steer_rate): control changes per step (comfort; not in
  /// the paper).
  double r_accel_rate = 1.0;
  double r_steer_rate = 10.0;
  /// The drivable corridor: q_corridor * (|l| - corridor_half_width_m)^2 per step where
  /// |l| exceeds it (not in the paper; added to the tracking term). Without it a plan
  /// leaves the road where that is cheaper than braking (3 m aside costs q_l * 9 per
  /// step, slowing from v* up to q_v * v*^2): in closed loop the CAVs drove around
  /// queues off the road. With it they brake behind stopped cars, which the risk maps
  /// rate by the planners' desired speed (risk node severity_min_ego_speed_mps).
  /// 1 m and 1000 keep a 1.8 m car within about 0.1 m of its 3.5 m lane
  /// (planner/README.md, "The corridor"); q_corridor = 0 is the paper's cost.
  double corridor_half_width_m = 1.0;
  double q_corridor = 1000.0;
  /// Weight of V^h in J; 0 = the risk-blind baseline. 30: with the default risk field
  /// a car ahead outweighs the speed term well before contact (planner/README.md: open
  /// loop CR of the shipped scenarios against 1, 5, 10, 20, 30, 100).
  double risk_weight = 30.0;
  double max_accel_mps2 = 3.0;
  double max_steer_rad = 0.5;
  double max_speed_mps = 20.0;
  /// Iteration budgets: with a warm start, and from zero controls.
  std::size_t warm_iterations = 10;
  std::size_t cold_iterations = 150;
  /// Halvings of a step tried before an iteration gives up (converged).
  std::size_t max_step_halvings = 8;

  template <class V>
  void visit_config(V& v) {
    v("horizon_steps", horizon_steps, "planning steps N");
    v("dt_s", dt_s, "step length [s]");
    v("wheelbase_m", wheelbase_m, "axle distance l_fr [m]");
    v("desired_speed_mps", desired_speed_mps, "desired speed v* [m/s]");
    v("q_s", q_s, "weight of (s - s*)^2");
    v("q_v", q_v, "weight of (v - v*)^2");
    v("q_l", q_l, "weight of l^2");
    v("q_phi", q_phi, "weight of phi^2");
    v("r_accel", r_accel, "weight of a^2 (effort; 0 = paper)");
    v("r_steer", r_steer, "weight of delta^2 (effort; 0 = paper)");
    v("r_accel_rate", r_accel_rate, "weight of (a_k - a_k-1)^2 (comfort; 0 = paper)");
    v("r_steer_rate", r_steer_rate, "weight of (delta_k - delta_k-1)^2 (comfort; 0 = paper)");
    v("corridor_half_width_m", corridor_half_width_m,
      "|l| beyond which the corridor term applies [m]");
    v("q_corridor", q_corridor, "weight of (|l| - corridor_half_width_m)^2 beyond it (0 = off, paper)");
    v("risk_weight", risk_weight, "weight of the risk V^h; 0 = risk-blind baseline");
    v("max_accel_mps2", max_accel_mps2, "|a| limit [m/s^2]");
    v("max_steer_rad", max_steer_rad, "|delta| limit [rad]");
    v("max_speed_mps", max_speed_mps, "speed limit [m/s]");
    v("warm_iterations", warm_iterations, "gradient iterations with a warm start");
    v("cold_iterations", cold_iterations, "gradient iterations from zero controls");
    v("max_step_halvings", max_step_halvings, "step halvings before an iteration stops");
  }
};

/// Checks ranges; empty if fine, else "<key>: ...".
[[nodiscard]] std::string validate(const MpcConfig& config);

/// The cost of a plan, by term (each summed over the horizon, weights applied).
struct CostTerms {
  double risk = 0.0;      ///< w_risk * sum V^h
  double tracking = 0.0;  ///< sum (X - X^d)^T Q (X - X^d) + the corridor term
  double effort = 0.0;    ///< sum U^T R U + the rate term
  [[nodiscard]] double total() const { return risk + tracking + effort; }
};

struct MpcSolution {
  std::vector<PathState> states;  ///< N + 1, states[0] = the initial state
  std::vector<Control> controls;  ///< N, feasible
  CostTerms cost;
  std::size_t iterations = 0;  ///< gradient evaluations
  /// The last iteration found no decrease within max_step_halvings (a local minimum
  /// within the budget's resolution).
  bool converged = false;
};

class MpcPlanner {
 public:
  /// Throws std::invalid_argument with validate()'s message.
  explicit MpcPlanner(MpcConfig config);

  /// Plans from `x0` along `path`. `risk` may be null (no risk term). `warm_start` (N
  /// controls, or empty for a cold start) seeds the controls; the budget is
  /// warm_iterations or cold_iterations accordingly unless `iterations` is given.
  /// `applied`: the control the vehicle applies now (U_{-1} of the rate term), if known.
  [[nodiscard]] MpcSolution solve(const PathState& x0, const ReferencePath& path,
                                  const RiskSource* risk, const std::vector<Control>& warm_start,
                                  std::optional<std::size_t> iterations = std::nullopt,
                                  std::optional<Control> applied = std::nullopt) const;

  /// J of `controls` as given (no projection), by term, and the states they give.
  [[nodiscard]] CostTerms cost(const PathState& x0, const ReferencePath& path,
                               const RiskSource* risk, const std::vector<Control>& controls,
                               std::vector<PathState>* states = nullptr,
                               std::optional<Control> applied = std::nullopt) const;
  /// dJ/dU of `controls` as given (no projection), by back-propagation; N entries.
  [[nodiscard]] std::vector<Control> gradient(const PathState& x0, const ReferencePath& path,
                                              const RiskSource* risk,
                                              const std::vector<Control>& controls,
                                              std::optional<Control> applied = std::nullopt) const;

  /// The world pose (and speed) of a path-frame state.
  [[nodiscard]] static EgoPose world_pose(const ReferencePath& path, const PathState& x);
  /// The path-frame state of a world pose and speed (projection onto the path).
  [[nodiscard]] static PathState path_state(const ReferencePath& path, const EgoPose& pose);

  [[nodiscard]] const MpcConfig& config() const { return config_; }

 private:
  MpcConfig config_;
};

/// The previous plan's controls moved `elapsed_s` forward (whole steps, rounded down),
/// the last control repeated at the end, resized to `steps`; empty if `previous` is.
[[nodiscard]] std::vector<Control> shift_controls(const std::vector<Control>& previous,
                                                  double elapsed_s, double dt_s, std::size_t steps);

/// A comfortable stop along the path (the fallback): decelerate at `decel_mps2` until
/// standing, steering to follow the path's curvature and to bring l and phi back to 0.
/// Feasible under `config`'s limits.
[[nodiscard]] MpcSolution stop_plan(const MpcConfig& config, const PathState& x0,
                                    const ReferencePath& path, double decel_mps2);

}  // namespace cooperrisk::planner
