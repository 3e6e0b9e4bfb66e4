#include "cooperrisk/fusion/motion_filter.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "cooperrisk/fusion/state_history.hpp"
#include "kalman.hpp"

namespace cooperrisk::fusion {
namespace {

using detail::covariance_map;
using detail::Matrix;
using detail::Vector;

constexpr double kNsPerS = 1e9;
constexpr double kPi = std::numbers::pi;
// Below this turn rate [rad/s] the CTRV arc is replaced by its second-order expansion:
// v / w * (sin(yaw + w dt) - sin(yaw)) loses all its digits as w -> 0.
constexpr double kStraightTurnRate = 1e-4;

double deg_to_rad(double deg) { return deg * kPi / 180.0; }
double square(double x) { return x * x; }

}  // namespace

MotionFilter::MotionFilter(const TrackerConfig& config, const TrackInput& first,
                           std::int64_t stamp_ns)
    : model_(config.motion_model), stamp_ns_(stamp_ns) {
  noise_.accel_psd = config.process_noise.accel_psd_m2ps3;
  noise_.yaw_accel_psd = config.process_noise.yaw_accel_psd_rad2ps3;
  noise_.position_var = square(config.measurement_noise.position_m);
  noise_.heading_var = square(deg_to_rad(config.measurement_noise.heading_deg));
  noise_.velocity_var = square(config.measurement_noise.velocity_mps);
  noise_.flip_speed = config.heading_from_velocity_min_speed_mps;

  const double yaw = wrap_angle(first.box.yaw_rad);
  const double vx = first.has_velocity ? first.vx_mps : 0.0;
  const double vy = first.has_velocity ? first.vy_mps : 0.0;
  const double velocity_var =
      first.has_velocity ? noise_.velocity_var : square(config.initial_speed_stddev_mps);
  const double yaw_rate_var = square(deg_to_rad(config.initial_yaw_rate_stddev_degps));
  if (model_ == MotionModel::kCv) {
    s_ = {first.box.x_m, first.box.y_m, vx, vy, 0.0};
    auto p = covariance_map<4>(p_);
    p.setZero();
    p.diagonal() << noise_.position_var, noise_.position_var, velocity_var, velocity_var;
    yaw_s_ = {yaw, 0.0};
    yaw_p_ = {noise_.heading_var, 0.0, 0.0, yaw_rate_var};
  } else {
    // Speed along the box heading; a clearly backward speed turns the heading below.
    s_ = {first.box.x_m, first.box.y_m, vx * std::cos(yaw) + vy * std::sin(yaw), yaw, 0.0};
    auto p = covariance_map<5>(p_);
    p.setZero();
    p.diagonal() << noise_.position_var, noise_.position_var, velocity_var, noise_.heading_var,
        yaw_rate_var;
  }
  align_heading_with_velocity();
}

void MotionFilter::predict(std::int64_t stamp_ns) {
  if (stamp_ns <= stamp_ns_) return;
  const double dt = static_cast<double>(stamp_ns - stamp_ns_) / kNsPerS;
  if (model_ == MotionModel::kCv) {
    predict_cv(dt);
  } else {
    predict_ctrv(dt);
  }
  stamp_ns_ = stamp_ns;
}

void MotionFilter::predict_cv(double dt) {
  Matrix<4, 4> f = Matrix<4, 4>::Identity();
  f(0, 2) = dt;
  f(1, 3) = dt;
  Vector<4> x(s_[0], s_[1], s_[2], s_[3]);
  x = f * x;
  auto p = covariance_map<4>(p_);
  Matrix<4, 4> q = Matrix<4, 4>::Zero();
  const Matrix<2, 2> axis = detail::white_noise_block(noise_.accel_psd, dt);
  for (int a = 0; a < 2; ++a) {  // (x, vx) and (y, vy)
    q(a, a) = axis(0, 0);
    q(a, a + 2) = axis(0, 1);
    q(a + 2, a) = axis(1, 0);
    q(a + 2, a + 2) = axis(1, 1);
  }
  p = (f * p * f.transpose() + q).eval();
  s_ = {x(0), x(1), x(2), x(3), 0.0};

  Matrix<2, 2> fy;
  fy << 1.0, dt, 0.0, 1.0;
  auto py = covariance_map<2>(yaw_p_);
  py = (fy * py * fy.transpose() + detail::white_noise_block(noise_.yaw_accel_psd, dt)).eval();
  yaw_s_ = {wrap_angle(yaw_s_[0] + dt * yaw_s_[1]), yaw_s_[1]};
}

void MotionFilter::predict_ctrv(double dt) {
  const double v = s_[2];
  const double yaw = s_[3];
  const double w = s_[4];
  const double s0 = std::sin(yaw);
  const double c0 = std::cos(yaw);
  Matrix<5, 5> f = Matrix<5, 5>::Identity();
  double dx = 0.0;
  double dy = 0.0;
  if (std::abs(w) < kStraightTurnRate) {
    dx = v * c0 * dt - 0.5 * v * s0 * w * dt * dt;
    dy = v * s0 * dt + 0.5 * v * c0 * w * dt * dt;
    f(0, 2) = c0 * dt;
    f(0, 3) = -v * s0 * dt;
    f(0, 4) = -0.5 * v * s0 * dt * dt;
    f(1, 2) = s0 * dt;
    f(1, 3) = v * c0 * dt;
    f(1, 4) = 0.5 * v * c0 * dt * dt;
  } else {
    const double s1 = std::sin(yaw + w * dt);
    const double c1 = std::cos(yaw + w * dt);
    dx = v / w * (s1 - s0);
    dy = v / w * (c0 - c1);
    f(0, 2) = (s1 - s0) / w;
    f(0, 3) = v / w * (c1 - c0);
    f(0, 4) = v / w * dt * c1 - v / (w * w) * (s1 - s0);
    f(1, 2) = (c0 - c1) / w;
    f(1, 3) = v / w * (s1 - s0);
    f(1, 4) = v / w * dt * s1 - v / (w * w) * (c0 - c1);
  }
  f(3, 4) = dt;

  // Acceleration noise along the mean heading of the step (position and speed), also
  // across it for the position so that a slow target's heading error is absorbed; yaw
  // acceleration noise on (yaw, yaw rate). Positive semi-definite: the Schur complement
  // of the (position, speed) block is q dt / 4.
  const double mid_yaw = yaw + 0.5 * w * dt;
  const Matrix<2, 2> lin = detail::white_noise_block(noise_.accel_psd, dt);
  const Matrix<2, 2> ang = detail::white_noise_block(noise_.yaw_accel_psd, dt);
  Matrix<5, 5> q = Matrix<5, 5>::Zero();
  q(0, 0) = lin(0, 0);
  q(1, 1) = lin(0, 0);
  q(0, 2) = q(2, 0) = lin(0, 1) * std::cos(mid_yaw);
  q(1, 2) = q(2, 1) = lin(0, 1) * std::sin(mid_yaw);
  q(2, 2) = lin(1, 1);
  q(3, 3) = ang(0, 0);
  q(3, 4) = q(4, 3) = ang(0, 1);
  q(4, 4) = ang(1, 1);

  auto p = covariance_map<5>(p_);
  p = (f * p * f.transpose() + q).eval();
  s_ = {s_[0] + dx, s_[1] + dy, v, wrap_angle(yaw + w * dt), w};
}

bool MotionFilter::update(const TrackInput& m) {
  double measured_yaw = wrap_angle(m.box.yaw_rad);
  const bool flipped = std::abs(wrap_angle(measured_yaw - yaw_rad())) > 0.5 * kPi;
  if (flipped) measured_yaw = wrap_angle(measured_yaw + kPi);
  if (model_ == MotionModel::kCv) {
    update_cv(m, measured_yaw);
  } else {
    update_ctrv(m, measured_yaw);
  }
  align_heading_with_velocity();
  return flipped;
}

void MotionFilter::update_cv(const TrackInput& m, double measured_yaw) {
  Vector<4> x(s_[0], s_[1], s_[2], s_[3]);
  Matrix<4, 4> p = covariance_map<4>(p_);
  Matrix<2, 4> h = Matrix<2, 4>::Zero();
  h(0, 0) = 1.0;
  h(1, 1) = 1.0;
  const Matrix<2, 2> r_pos = noise_.position_var * Matrix<2, 2>::Identity();
  detail::kalman_update<4, 2>(x, p, Vector<2>(m.box.x_m - x(0), m.box.y_m - x(1)), h, r_pos);
  if (m.has_velocity) {
    Matrix<2, 4> hv = Matrix<2, 4>::Zero();
    hv(0, 2) = 1.0;
    hv(1, 3) = 1.0;
    const Matrix<2, 2> r_vel = noise_.velocity_var * Matrix<2, 2>::Identity();
    detail::kalman_update<4, 2>(x, p, Vector<2>(m.vx_mps - x(2), m.vy_mps - x(3)), hv, r_vel);
  }
  covariance_map<4>(p_) = p;
  s_ = {x(0), x(1), x(2), x(3), 0.0};

  Vector<2> y(yaw_s_[0], yaw_s_[1]);
  Matrix<2, 2> py = covariance_map<2>(yaw_p_);
  const Matrix<1, 2> hy(1.0, 0.0);
  detail::kalman_update<2, 1>(y, py, Vector<1>(wrap_angle(measured_yaw - y(0))), hy,
                              Matrix<1, 1>(noise_.heading_var));
  covariance_map<2>(yaw_p_) = py;
  yaw_s_ = {wrap_angle(y(0)), y(1)};
}

void MotionFilter::update_ctrv(const TrackInput& m, double measured_yaw) {
  Vector<5> x;
  x << s_[0], s_[1], s_[2], s_[3], s_[4];
  Matrix<5, 5> p = covariance_map<5>(p_);
  Matrix<3, 5> h = Matrix<3, 5>::Zero();
  h(0, 0) = 1.0;
  h(1, 1) = 1.0;
  h(2, 3) = 1.0;
  const Vector<3> innovation(m.box.x_m - x(0), m.box.y_m - x(1), wrap_angle(measured_yaw - x(3)));
  Matrix<3, 3> r = Matrix<3, 3>::Zero();
  r.diagonal() << noise_.position_var, noise_.position_var, noise_.heading_var;
  detail::kalman_update<5, 3>(x, p, innovation, h, r);
  x(3) = wrap_angle(x(3));
  if (m.has_velocity) {
    // h(s) = (v cos yaw, v sin yaw), linearised at the updated state.
    const double c = std::cos(x(3));
    const double s = std::sin(x(3));
    Matrix<2, 5> hv = Matrix<2, 5>::Zero();
    hv(0, 2) = c;
    hv(0, 3) = -x(2) * s;
    hv(1, 2) = s;
    hv(1, 3) = x(2) * c;
    const Vector<2> vel_innovation(m.vx_mps - x(2) * c, m.vy_mps - x(2) * s);
    const Matrix<2, 2> r_vel = noise_.velocity_var * Matrix<2, 2>::Identity();
    detail::kalman_update<5, 2>(x, p, vel_innovation, hv, r_vel);
    x(3) = wrap_angle(x(3));
  }
  covariance_map<5>(p_) = p;
  s_ = {x(0), x(1), x(2), x(3), x(4)};
}

void MotionFilter::align_heading_with_velocity() {
  if (model_ == MotionModel::kCv) {
    const double speed = std::hypot(s_[2], s_[3]);
    if (speed <= noise_.flip_speed) return;
    const double course = std::atan2(s_[3], s_[2]);
    if (std::abs(wrap_angle(yaw_s_[0] - course)) > 0.5 * kPi) {
      yaw_s_[0] = wrap_angle(yaw_s_[0] + kPi);
    }
    return;
  }
  if (s_[2] >= -noise_.flip_speed) return;
  // (v, yaw) -> (-v, yaw + pi) describes the same motion; the Jacobian diag(1, 1, -1, 1, 1)
  // negates the speed's row and column of P.
  s_[2] = -s_[2];
  s_[3] = wrap_angle(s_[3] + kPi);
  auto p = covariance_map<5>(p_);
  p.row(2) *= -1.0;
  p.col(2) *= -1.0;
}

PositionFit MotionFilter::position_fit(double x_m, double y_m) const {
  // The (x, y) block leads P in both layouts; only the row stride differs.
  const std::size_t stride = model_ == MotionModel::kCv ? 4 : 5;
  const double sxx = p_[0] + noise_.position_var;
  const double sxy = p_[1];
  const double syy = p_[stride + 1] + noise_.position_var;
  const double rx = x_m - s_[0];
  const double ry = y_m - s_[1];
  const double det = sxx * syy - sxy * sxy;
  PositionFit fit;
  fit.mahalanobis2 = (syy * rx * rx - 2.0 * sxy * rx * ry + sxx * ry * ry) / det;
  fit.log_det_s = std::log(det);
  return fit;
}

double MotionFilter::vx_mps() const {
  return model_ == MotionModel::kCv ? s_[2] : s_[2] * std::cos(s_[3]);
}

double MotionFilter::vy_mps() const {
  return model_ == MotionModel::kCv ? s_[3] : s_[2] * std::sin(s_[3]);
}

double MotionFilter::yaw_rad() const { return model_ == MotionModel::kCv ? yaw_s_[0] : s_[3]; }

double MotionFilter::yaw_rate_radps() const {
  return model_ == MotionModel::kCv ? yaw_s_[1] : s_[4];
}

std::array<double, 16> MotionFilter::covariance() const {
  std::array<double, 16> out{};
  if (model_ == MotionModel::kCv) {
    std::copy_n(p_.begin(), 16, out.begin());
    return out;
  }
  // (x, y, vx, vy) = g(x, y, v, yaw, w): the Jacobian maps the covariance to first order.
  const double c = std::cos(s_[3]);
  const double s = std::sin(s_[3]);
  Matrix<4, 5> j = Matrix<4, 5>::Zero();
  j(0, 0) = 1.0;
  j(1, 1) = 1.0;
  j(2, 2) = c;
  j(2, 3) = -s_[2] * s;
  j(3, 2) = s;
  j(3, 3) = s_[2] * c;
  const Matrix<4, 4> cov = j * covariance_map<5>(p_) * j.transpose();
  covariance_map<4>(out) = cov;
  return out;
}

}  // namespace cooperrisk::fusion
