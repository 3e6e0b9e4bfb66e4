#pragma once
// Small fixed-size Kalman filter helpers on Eigen (private to cooperrisk_tracking: the
// public headers keep plain arrays so that users do not need Eigen).

#include <Eigen/Core>
#include <Eigen/LU>
#include <array>

namespace cooperrisk::fusion::detail {

template <int N>
using Vector = Eigen::Matrix<double, N, 1>;
template <int R, int C>
using Matrix = Eigen::Matrix<double, R, C>;

/// A row-major N x N covariance stored in the leading N * N values of `storage`.
template <int N, std::size_t S>
Eigen::Map<Eigen::Matrix<double, N, N, Eigen::RowMajor>> covariance_map(
    std::array<double, S>& storage) {
  static_assert(static_cast<std::size_t>(N) * N <= S);
  return Eigen::Map<Eigen::Matrix<double, N, N, Eigen::RowMajor>>(storage.data());
}
template <int N, std::size_t S>
Eigen::Map<const Eigen::Matrix<double, N, N, Eigen::RowMajor>> covariance_map(
    const std::array<double, S>& storage) {
  static_assert(static_cast<std::size_t>(N) * N <= S);
  return Eigen::Map<const Eigen::Matrix<double, N, N, Eigen::RowMajor>>(storage.data());
}

/// Continuous white noise of spectral density q on the rate of a (value, rate) pair,
/// integrated over dt: q * [[dt^3/3, dt^2/2], [dt^2/2, dt]].
inline Matrix<2, 2> white_noise_block(double q, double dt) {
  Matrix<2, 2> b;
  b << dt * dt * dt / 3.0, dt * dt / 2.0, dt * dt / 2.0, dt;
  return q * b;
}

/// The Kalman update x += K innovation, P = (I - K H) P (I - K H)^T + K R K^T. The Joseph
/// form keeps P symmetric positive semi-definite under rounding, which the short form
/// (I - K H) P does not after many updates with small position variances.
template <int N, int M>
void kalman_update(Vector<N>& x, Matrix<N, N>& p, const Vector<M>& innovation,
                   const Matrix<M, N>& h, const Matrix<M, M>& r) {
  const Matrix<M, M> s = h * p * h.transpose() + r;
  const Matrix<N, M> k = p * h.transpose() * s.inverse();
  x += k * innovation;
  const Matrix<N, N> a = Matrix<N, N>::Identity() - k * h;
  p = a * p * a.transpose() + k * r * k.transpose();
  p = 0.5 * (p + p.transpose()).eval();
}

}  // namespace cooperrisk::fusion::detail
