#pragma once
// The inner loops of the risk maps. Internal to cooperrisk_risk.

namespace cooperrisk::risk::detail {

/// One row of cells (z = z0 + i g in the scaled offset space, g = z step per column)
/// against the 9 points of the 3 x 3 Gauss-Hermite rule in one pass:
/// acc[i] += sum_k weight[k] / sqrt(|z0 + i g + o_k|^2 + eps2), o_k = (offset_x[k],
/// offset_y[k]); one load and store per cell instead of nine.
inline constexpr int kHermitePoints = 9;
void accumulate_hermite_row(float* acc, int n, float z0x, float z0y, float gx, float gy, float eps2,
                            const float* offset_x, const float* offset_y, const float* weight);

/// acc[i] += gain * (f + tr(H S) / 2) at z = z0 + i g, f = 1 / sqrt(|z|^2 + eps2) and H
/// its Hessian: the second-order Taylor model of E[f] for z ~ N(mean, S) (S = 0: f).
/// With u = 1 / sqrt(|z|^2 + eps2), tr(H S) = u^3 (3 u^2 z'Sz - tr S).
void accumulate_model_row(float* acc, int n, float z0x, float z0y, float gx, float gy, float eps2,
                          float gain, float sxx, float sxy, float syy);

}  // namespace cooperrisk::risk::detail
