#include "map_kernel.hpp"

#include <cmath>

// Compiled with -O3 and relaxed float math (CMakeLists.txt) so that the loop vectorizes, and
// cloned per instruction set: the project builds for baseline x86-64, and the AVX-512 /
// AVX2 versions are 3-4 times faster on the machines we run on (README.md, performance).
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define COOPERRISK_RISK_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define COOPERRISK_RISK_CLONES
#endif

namespace cooperrisk::risk::detail {

COOPERRISK_RISK_CLONES
void accumulate_inverse_distance_row(float* acc, int n, float z0x, float z0y, float gx, float gy,
                                     float eps2, float gain) {
  for (int i = 0; i < n; ++i) {
    const float zx = z0x + static_cast<float>(i) * gx;
    const float zy = z0y + static_cast<float>(i) * gy;
    acc[i] += gain / std::sqrt(zx * zx + zy * zy + eps2);
  }
}

}  // namespace cooperrisk::risk::detail
