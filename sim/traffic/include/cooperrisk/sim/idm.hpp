#pragma once
// Intelligent Driver Model (Treiber, Hennecke, Helbing 2000) for longitudinal car
// following, the curve speed limit for turns, per-driver parameter sampling and a
// SUMO-like driver imperfection. Defaults and ranges follow /work/shared/REFERENCE.md
// §7 ("Simulation defaults", urban traffic). Pure functions: no state, no logging,
// randomness only through the std::mt19937_64 passed in. Thread-safe as long as
// each thread uses its own generator.

#include <optional>
#include <random>

namespace cooperrisk::sim {

/// Hardest braking idm_acceleration() ever returns [m/s^2, as a positive number]:
/// about the friction limit of a car on dry asphalt (mu ~ 0.9). Returned as-is
/// when the gap is <= 0 (overlap, or a leader already touching), where the IDM
/// interaction term is undefined, and used as a floor for every other result so
/// tiny gaps cannot produce unphysical values.
inline constexpr double kMaxBrakingMps2 = 9.0;

/// Parameters of one IDM driver. All values must be > 0.
struct IdmParams {
  /// Desired speed v0 on a free road [m/s]. Urban default 13.9 m/s (50 km/h);
  /// REFERENCE samples it per driver as v0 x N(1, 0.1).
  double desired_speed_mps = 13.9;
  /// Desired time headway T [s]. REFERENCE range 1.2-1.5 s.
  double time_headway_s = 1.35;
  /// Maximum acceleration a_max [m/s^2]. REFERENCE range 1.0-1.5 m/s^2.
  double max_accel_mps2 = 1.25;
  /// Comfortable deceleration b [m/s^2, positive]. REFERENCE range 1.5-2.0 m/s^2.
  double comfort_decel_mps2 = 1.75;
  /// Minimum bumper-to-bumper gap s0 at standstill [m]. REFERENCE: 2 m.
  double min_gap_m = 2.0;
  /// Acceleration exponent delta of the free-road term. IDM standard: 4.
  double accel_exponent = 4.0;

  template <class V>
  void visit_config(V& v) {
    v("desired_speed_mps", desired_speed_mps, "desired free-road speed v0 [m/s]");
    v("time_headway_s", time_headway_s, "desired time headway T [s] (1.2-1.5)");
    v("max_accel_mps2", max_accel_mps2, "maximum acceleration a_max [m/s^2] (1.0-1.5)");
    v("comfort_decel_mps2", comfort_decel_mps2, "comfortable deceleration b [m/s^2] (1.5-2.0)");
    v("min_gap_m", min_gap_m, "standstill bumper-to-bumper gap s0 [m]");
    v("accel_exponent", accel_exponent, "free-road acceleration exponent delta");
  }
};

/// The vehicle directly ahead in the same lane.
struct Leader {
  /// Bumper-to-bumper distance from the follower's front to the leader's rear [m].
  double gap_m;
  /// Leader speed along the lane [m/s].
  double speed_mps;
};

/// Desired dynamic gap s* = s0 + max(0, v T + v dv / (2 sqrt(a_max b))) [m], with
/// `approach_rate_mps` dv = v_follower - v_leader (positive when closing in).
/// A negative speed is treated as 0.
[[nodiscard]] double desired_gap_m(const IdmParams& p, double speed_mps, double approach_rate_mps);

/// IDM acceleration [m/s^2]:
///   a = a_max [1 - (v/v0)^delta - (s*/s)^2]
/// Without a leader only the free-road term a_max [1 - (v/v0)^delta] applies.
/// Guards: a negative speed is treated as 0; gap <= 0 returns -kMaxBrakingMps2;
/// every result is clamped to >= -kMaxBrakingMps2, so it is always finite for
/// finite, positive parameters. The caller integrates and must keep the speed >= 0.
[[nodiscard]] double idm_acceleration(const IdmParams& p, double speed_mps,
                                      std::optional<Leader> leader);

/// Highest speed through a curve of radius `radius_m` [m] at the lateral
/// acceleration `lateral_accel_mps2` [m/s^2] a driver accepts (REFERENCE: 2-3):
/// sqrt(a_lat R) [m/s]. A radius <= 0, infinite or NaN means a straight road: no
/// limit, +infinity. A lateral acceleration <= 0 (or NaN) allows no turning: 0.
[[nodiscard]] double curve_speed_limit_mps(double radius_m, double lateral_accel_mps2);

/// How driver parameters spread over a population (REFERENCE §7, urban).
/// Each min must be <= its max.
struct DriverSpread {
  /// The nominal driver: its v0 is the mean desired speed (each driver gets
  /// v0 x N(1, rel_stddev)); its s0 and exponent are shared by every driver; its T,
  /// a_max and b are replaced by draws from the ranges below. Defaults: IdmParams.
  IdmParams nominal;
  /// Relative standard deviation of the desired-speed factor.
  double desired_speed_rel_stddev = 0.1;
  /// The desired-speed factor is clamped to [min_factor, max_factor].
  double desired_speed_min_factor = 0.5;
  double desired_speed_max_factor = 1.5;
  /// Time headway T, uniform in [min, max] [s].
  double time_headway_min_s = 1.2;
  double time_headway_max_s = 1.5;
  /// Maximum acceleration a_max, uniform in [min, max] [m/s^2].
  double max_accel_min_mps2 = 1.0;
  double max_accel_max_mps2 = 1.5;
  /// Comfortable deceleration b, uniform in [min, max] [m/s^2].
  double comfort_decel_min_mps2 = 1.5;
  double comfort_decel_max_mps2 = 2.0;

  template <class V>
  void visit_config(V& v) {
    v("nominal", nominal, "nominal driver: mean v0, shared s0 and exponent");
    v("desired_speed_rel_stddev", desired_speed_rel_stddev, "std dev of the v0 factor N(1, s)");
    v("desired_speed_min_factor", desired_speed_min_factor, "lower clamp of the v0 factor");
    v("desired_speed_max_factor", desired_speed_max_factor, "upper clamp of the v0 factor");
    v("time_headway_min_s", time_headway_min_s, "time headway T lower bound [s]");
    v("time_headway_max_s", time_headway_max_s, "time headway T upper bound [s]");
    v("max_accel_min_mps2", max_accel_min_mps2, "a_max lower bound [m/s^2]");
    v("max_accel_max_mps2", max_accel_max_mps2, "a_max upper bound [m/s^2]");
    v("comfort_decel_min_mps2", comfort_decel_min_mps2, "b lower bound [m/s^2]");
    v("comfort_decel_max_mps2", comfort_decel_max_mps2, "b upper bound [m/s^2]");
  }
};

/// Draws one driver: v0 = desired_speed_mps x clamp(N(1, rel_stddev), min, max);
/// T, a_max and b uniform in their ranges; s0 and delta copied. Draws in that fixed
/// order, so a seed reproduces a population (with the same standard library: std
/// distributions are not portable across implementations).
[[nodiscard]] IdmParams sample_driver(const DriverSpread& spread, std::mt19937_64& rng);

/// SUMO-like dawdling (Krauss model, sigma ~ 0.5): a driver who could accelerate
/// gives away a random part of it, returning a - sigma a_max U(0, 1); this may be a
/// mild deceleration (at most sigma a_max), as when a SUMO driver dawdles while
/// cruising. A braking command (a <= 0) is returned unchanged: weakening it could
/// cause a collision and strengthening it is not dawdling, so the result is never
/// below the IDM braking value. `sigma` is clamped to [0, 1]. The result is never
/// greater than `a_mps2`. One uniform is drawn on every call, braking or not, so
/// the random stream does not depend on the traffic state.
[[nodiscard]] double imperfect_acceleration(double a_mps2, const IdmParams& p, double sigma,
                                            std::mt19937_64& rng);

}  // namespace cooperrisk::sim
