#pragma once
// Portable random primitives: written out rather than taken from <random>'s
// distributions, so the engine outputs per draw are fixed and a seed reproduces a run
// with any standard library (std::mt19937_64 itself is specified exactly).
// Header-only (target cooperrisk_random); pure functions of their arguments.
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace cooperrisk::random {

/// SplitMix64 (Steele, Lea, Flood 2014): a bijective mix; decorrelates neighbouring seeds.
[[nodiscard]] constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27U)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31U);
}

/// Seed of sub-stream `stream` of `seed` (unrelated for neighbouring seeds and streams).
[[nodiscard]] constexpr std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream) {
  return splitmix64(seed ^ splitmix64(stream + 1));
}

/// Uniform in the open interval (0, 1) from one engine output (53 bits): never 0, so its
/// logarithm is finite; `u < p` never holds for p = 0 and always holds for p = 1.
[[nodiscard]] inline double uniform_open(std::mt19937_64& rng) {
  constexpr double kScale = 1.0 / 9007199254740992.0;  // 2^-53
  return (static_cast<double>(rng() >> 11U) + 0.5) * kScale;
}

/// Standard normal from two engine outputs (Box-Muller, cosine branch).
[[nodiscard]] inline double standard_normal(std::mt19937_64& rng) {
  const double u1 = uniform_open(rng);
  const double u2 = uniform_open(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace cooperrisk::random
