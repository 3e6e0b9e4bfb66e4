#pragma once
// Position uncertainty of a forecast that grows with the horizon, split into the
// along-track (along the predicted heading) and the cross-track direction, and its
// rotation into the (sigma_x, sigma_y, rho) of msg::PredictedStep.
//
// Model, per direction:   sigma(t)^2 = s0^2 + (v * t)^2 + (a * t^2 / 2)^2
//   s0 [m]      the error already present at t = 0 (position, box centre),
//   v  [m/s]    a constant velocity error (speed / heading error),
//   a  [m/s^2]  an unmodelled constant acceleration (braking, turning).
// fit_sigma_model() finds s0, v, a >= 0 from measured RMS errors (the cv calibration,
// README.md). Pure functions; metres, seconds, radians; any planar frame.

#include <array>
#include <span>

namespace cooperrisk::prediction {

/// sigma(t) of one direction (see the file comment). All three terms >= 0.
struct SigmaModel {
  double s0_m = 0.0;
  double v_mps = 0.0;
  double a_mps2 = 0.0;

  /// sigma at `t_s` [s] after the prediction stamp [m]; never below `kMinSigmaM`.
  [[nodiscard]] double at(double t_s) const;
};

/// Floor of every predicted sigma [m], so covariances stay positive definite.
inline constexpr double kMinSigmaM = 0.05;

/// Along- and cross-track sigma models of one class of objects (config protocol:
/// core/config.hpp; the defaults live in the member initializers of the owners).
struct MotionUncertainty {
  SigmaModel along;
  SigmaModel cross;

  template <class V>
  void visit_config(V& v) {
    v("along_s0_m", along.s0_m, "along-track sigma at t = 0 [m]");
    v("along_v_mps", along.v_mps, "along-track sigma growth, velocity term [m/s]");
    v("along_a_mps2", along.a_mps2, "along-track sigma growth, acceleration term [m/s^2]");
    v("cross_s0_m", cross.s0_m, "cross-track sigma at t = 0 [m]");
    v("cross_v_mps", cross.v_mps, "cross-track sigma growth, velocity term [m/s]");
    v("cross_a_mps2", cross.a_mps2, "cross-track sigma growth, acceleration term [m/s^2]");
  }
};

/// A 2D Gaussian's spread in the msg::PredictedStep convention.
struct PlanarSigma {
  double sigma_x_m = 0.0;
  double sigma_y_m = 0.0;
  double rho = 0.0;  ///< correlation, |rho| < 1
};

/// The covariance R(heading) diag(along^2, cross^2) R^T as (sigma_x, sigma_y, rho).
/// along, cross > 0 give |rho| < 1 (clamped to 0.999 against rounding).
[[nodiscard]] PlanarSigma rotate_sigma(double along_m, double cross_m, double heading_rad);

/// The spread of a forecast step `t_s` after the stamp with heading `heading_rad`: the
/// motion part R diag(along(t)^2, cross(t)^2) R^T plus the track's own uncertainty moved
/// at constant velocity, A(t) P A(t)^T with A = [I, t I], where `track_covariance` is the
/// tracker's 4x4 row-major covariance over (x, y, vx, vy) in the same frame (zeros from
/// ground truth). A track covariance that would make the sum indefinite (not a
/// covariance) is ignored.
[[nodiscard]] PlanarSigma step_sigma(const MotionUncertainty& model, double t_s, double heading_rad,
                                     const std::array<double, 16>& track_covariance);

/// Least-squares fit of SigmaModel to RMS errors `rms_m[k]` measured at `t_s[k]`:
/// minimises sum_k ((sigma(t_k)^2 - rms_k^2) / rms_k^2)^2 (relative, so short horizons
/// count as much as long ones) over s0^2, v^2, a^2 >= 0 (every subset of active terms
/// is solved and the best non-negative one kept). Entries with rms <= 0 are ignored;
/// fewer than one usable entry gives a zero model.
[[nodiscard]] SigmaModel fit_sigma_model(std::span<const double> t_s,
                                         std::span<const double> rms_m);

}  // namespace cooperrisk::prediction
