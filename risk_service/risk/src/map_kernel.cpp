#include "map_kernel.hpp"

#include <cmath>

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#include <immintrin.h>
#define COOPERRISK_RISK_AVX512 1
#endif

// Compiled with -O3 and relaxed float math (CMakeLists.txt) so that the portable loops
// vectorize, and cloned per instruction set (the project builds for baseline x86-64).
// On AVX-512 machines (the 2-core VM included) hand-written versions take over: GCC 12
// writes 1/sqrt as rsqrt + Newton for sqrt followed by rcp + Newton for the division,
// and finishes short rows with a scalar loop; rsqrt14 + one Newton step (23 bits) and a
// masked last vector do the same work in about half the instructions (README.md,
// performance). The portable loops are the specification of the AVX-512 ones.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define COOPERRISK_RISK_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define COOPERRISK_RISK_CLONES
#endif

namespace cooperrisk::risk::detail {
namespace {

COOPERRISK_RISK_CLONES
void hermite_row_portable(float* acc, int n, float z0x, float z0y, float gx, float gy, float eps2,
                          const float* offset_x, const float* offset_y, const float* weight) {
  // Copies with a constant trip count: the point loop unrolls and the cell loop vectorizes.
  float ox[kHermitePoints];
  float oy[kHermitePoints];
  float w[kHermitePoints];
  for (int k = 0; k < kHermitePoints; ++k) {
    ox[k] = z0x + offset_x[k];
    oy[k] = z0y + offset_y[k];
    w[k] = weight[k];
  }
  for (int i = 0; i < n; ++i) {
    const float dx = static_cast<float>(i) * gx;
    const float dy = static_cast<float>(i) * gy;
    float sum = 0.0F;
    for (int k = 0; k < kHermitePoints; ++k) {
      const float zx = ox[k] + dx;
      const float zy = oy[k] + dy;
      sum += w[k] / std::sqrt(zx * zx + zy * zy + eps2);
    }
    acc[i] += sum;
  }
}

COOPERRISK_RISK_CLONES
void model_row_portable(float* acc, int n, float z0x, float z0y, float gx, float gy, float eps2,
                        float gain, float sxx, float sxy, float syy) {
  const float trace = sxx + syy;
  const float two_sxy = 2.0F * sxy;
  for (int i = 0; i < n; ++i) {
    const float zx = z0x + static_cast<float>(i) * gx;
    const float zy = z0y + static_cast<float>(i) * gy;
    const float u = 1.0F / std::sqrt(zx * zx + zy * zy + eps2);
    const float u2 = u * u;
    const float zsz = sxx * zx * zx + two_sxy * zx * zy + syy * zy * zy;
    acc[i] += gain * u * (1.0F + 0.5F * u2 * (3.0F * u2 * zsz - trace));
  }
}

#ifdef COOPERRISK_RISK_AVX512
#define COOPERRISK_AVX512 __attribute__((target("avx512f")))

constexpr int kLanes = 16;

// 1 / sqrt(x) for x > 0: rsqrt14 (relative error < 2^-14) and one Newton step
// y (3 - x y^2) / 2, which squares the error (a few float ulps).
COOPERRISK_AVX512 inline __m512 inverse_sqrt(__m512 x) {
  // The maskz form: the plain intrinsic's undefined pass-through trips -Wmaybe-uninitialized.
  const __m512 y = _mm512_maskz_rsqrt14_ps(static_cast<__mmask16>(0xFFFF), x);
  const __m512 xyy = _mm512_mul_ps(_mm512_mul_ps(x, y), y);
  return _mm512_mul_ps(_mm512_mul_ps(_mm512_set1_ps(0.5F), y),
                       _mm512_sub_ps(_mm512_set1_ps(3.0F), xyy));
}

// Lanes [0, n - i) of the vector starting at cell i.
COOPERRISK_AVX512 inline __mmask16 lanes_left(int n, int i) {
  const int left = n - i;
  return left >= kLanes ? static_cast<__mmask16>(0xFFFF)
                        : static_cast<__mmask16>((1U << static_cast<unsigned>(left)) - 1U);
}

// Column offsets i, i + 1, ..., i + 15 as floats.
COOPERRISK_AVX512 inline __m512 columns_from(int i) {
  const __m512 lane = _mm512_setr_ps(0.0F, 1.0F, 2.0F, 3.0F, 4.0F, 5.0F, 6.0F, 7.0F, 8.0F, 9.0F,
                                     10.0F, 11.0F, 12.0F, 13.0F, 14.0F, 15.0F);
  return _mm512_add_ps(_mm512_set1_ps(static_cast<float>(i)), lane);
}

COOPERRISK_AVX512 void hermite_row_avx512(float* acc, int n, float z0x, float z0y, float gx,
                                          float gy, float eps2, const float* offset_x,
                                          const float* offset_y, const float* weight) {
  __m512 ox[kHermitePoints];
  __m512 oy[kHermitePoints];
  __m512 w[kHermitePoints];
  for (int k = 0; k < kHermitePoints; ++k) {
    ox[k] = _mm512_set1_ps(z0x + offset_x[k]);
    oy[k] = _mm512_set1_ps(z0y + offset_y[k]);
    w[k] = _mm512_set1_ps(weight[k]);
  }
  const __m512 e2 = _mm512_set1_ps(eps2);
  for (int i = 0; i < n; i += kLanes) {
    const __mmask16 mask = lanes_left(n, i);
    const __m512 c = columns_from(i);
    const __m512 dx = _mm512_mul_ps(c, _mm512_set1_ps(gx));
    const __m512 dy = _mm512_mul_ps(c, _mm512_set1_ps(gy));
    __m512 sum = _mm512_setzero_ps();
    for (int k = 0; k < kHermitePoints; ++k) {
      const __m512 zx = _mm512_add_ps(ox[k], dx);
      const __m512 zy = _mm512_add_ps(oy[k], dy);
      const __m512 r2 = _mm512_fmadd_ps(zx, zx, _mm512_fmadd_ps(zy, zy, e2));
      sum = _mm512_fmadd_ps(w[k], inverse_sqrt(r2), sum);
    }
    const __m512 old = _mm512_maskz_loadu_ps(mask, acc + i);
    _mm512_mask_storeu_ps(acc + i, mask, _mm512_add_ps(old, sum));
  }
}

COOPERRISK_AVX512 void model_row_avx512(float* acc, int n, float z0x, float z0y, float gx,
                                        float gy, float eps2, float gain, float sxx, float sxy,
                                        float syy) {
  const __m512 half = _mm512_set1_ps(0.5F);
  const __m512 three = _mm512_set1_ps(3.0F);
  const __m512 one = _mm512_set1_ps(1.0F);
  const __m512 trace = _mm512_set1_ps(sxx + syy);
  for (int i = 0; i < n; i += kLanes) {
    const __mmask16 mask = lanes_left(n, i);
    const __m512 c = columns_from(i);
    const __m512 zx = _mm512_fmadd_ps(c, _mm512_set1_ps(gx), _mm512_set1_ps(z0x));
    const __m512 zy = _mm512_fmadd_ps(c, _mm512_set1_ps(gy), _mm512_set1_ps(z0y));
    const __m512 r2 = _mm512_fmadd_ps(zx, zx, _mm512_fmadd_ps(zy, zy, _mm512_set1_ps(eps2)));
    const __m512 u = inverse_sqrt(r2);
    const __m512 u2 = _mm512_mul_ps(u, u);
    // z'Sz = zx (sxx zx + 2 sxy zy) + syy zy^2
    const __m512 sx = _mm512_fmadd_ps(_mm512_set1_ps(sxx), zx,
                                      _mm512_mul_ps(_mm512_set1_ps(2.0F * sxy), zy));
    const __m512 zsz = _mm512_fmadd_ps(zx, sx, _mm512_mul_ps(_mm512_set1_ps(syy),
                                                             _mm512_mul_ps(zy, zy)));
    // 1 + u^2 (3 u^2 z'Sz - tr S) / 2
    const __m512 inner = _mm512_fmsub_ps(_mm512_mul_ps(three, u2), zsz, trace);
    const __m512 factor = _mm512_fmadd_ps(_mm512_mul_ps(half, u2), inner, one);
    const __m512 value = _mm512_mul_ps(_mm512_mul_ps(_mm512_set1_ps(gain), u), factor);
    const __m512 old = _mm512_maskz_loadu_ps(mask, acc + i);
    _mm512_mask_storeu_ps(acc + i, mask, _mm512_add_ps(old, value));
  }
}

const bool kHaveAvx512 = __builtin_cpu_supports("avx512f");
#else
constexpr bool kHaveAvx512 = false;
#endif

}  // namespace

void accumulate_hermite_row(float* acc, int n, float z0x, float z0y, float gx, float gy, float eps2,
                            const float* offset_x, const float* offset_y, const float* weight) {
#ifdef COOPERRISK_RISK_AVX512
  if (kHaveAvx512) {
    return hermite_row_avx512(acc, n, z0x, z0y, gx, gy, eps2, offset_x, offset_y, weight);
  }
#endif
  hermite_row_portable(acc, n, z0x, z0y, gx, gy, eps2, offset_x, offset_y, weight);
}

void accumulate_model_row(float* acc, int n, float z0x, float z0y, float gx, float gy, float eps2,
                          float gain, float sxx, float sxy, float syy) {
#ifdef COOPERRISK_RISK_AVX512
  if (kHaveAvx512) {
    return model_row_avx512(acc, n, z0x, z0y, gx, gy, eps2, gain, sxx, sxy, syy);
  }
#endif
  model_row_portable(acc, n, z0x, z0y, gx, gy, eps2, gain, sxx, sxy, syy);
}

}  // namespace cooperrisk::risk::detail
