#pragma once
// The inner loop of the risk maps. Internal to cooperrisk_risk.

namespace cooperrisk::risk::detail {

/// acc[i] += gain / sqrt(|z0 + i g|^2 + eps2) for i in [0, n): one row of cells against
/// one source point in the scaled offset space z (g = z step per column).
void accumulate_inverse_distance_row(float* acc, int n, float z0x, float z0y, float gx, float gy,
                                     float eps2, float gain);

}  // namespace cooperrisk::risk::detail
