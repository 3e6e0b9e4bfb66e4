// One 64 x 1024 revolution over a 100-participant intersection with 8 buildings:
// the culled scan and the brute-force scan (every ray against every object) in the
// same run, so their ratio is measured on the same machine state; and the occlusion
// flags of all participants (participant_visibility), culled and brute force.
// Run: build/lidar/tests/sim/cooperrisk_lidar_bench --benchmark_repetitions=5
//        --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "../sim/lidar_test_scenes.hpp"
#include "cooperrisk/sim/lidar.hpp"
#include "cooperrisk/sim/lidar_visibility.hpp"

namespace {

using cooperrisk::sim::LidarConfig;
using cooperrisk::sim::LidarScan;
using cooperrisk::sim::LidarSimulator;
namespace test = cooperrisk::sim::test;

enum class Method { kFast, kBruteForce };

void run(benchmark::State& state, Method method, const LidarConfig& config,
         const cooperrisk::sim::Pose3& carrier) {
  const LidarSimulator lidar(config);
  const auto scene = test::make_intersection_scene(100, 1);
  const auto pose = cooperrisk::sim::sensor_in_world(carrier, config.mount);
  std::mt19937_64 rng(config.seed);
  LidarScan scan;
  for (auto _ : state) {
    if (method == Method::kFast) {
      lidar.scan(scene, pose, rng, scan, test::kEgoId);
    } else {
      lidar.scan_brute_force(scene, pose, rng, scan, test::kEgoId);
    }
    benchmark::DoNotOptimize(scan.points.data());
    benchmark::ClobberMemory();
  }
  std::uint32_t visible = 0;
  for (const auto n : scan.participant_points) visible += n > 0 ? 1U : 0U;
  state.counters["points"] = static_cast<double>(scan.points.size());
  state.counters["visible_participants"] = visible;
  state.counters["rays_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * config.channels * config.azimuth_columns,
      benchmark::Counter::kIsRate);
}

void BM_LidarScanCav(benchmark::State& state) {
  run(state, Method::kFast, LidarConfig{}, test::kEgoPose);
}
BENCHMARK(BM_LidarScanCav)->Unit(benchmark::kMillisecond);

void BM_LidarScanCavBruteForce(benchmark::State& state) {
  run(state, Method::kBruteForce, LidarConfig{}, test::kEgoPose);
}
BENCHMARK(BM_LidarScanCavBruteForce)->Unit(benchmark::kMillisecond);

// Without noise and dropout: the ray casting alone (the generator costs the rest).
void BM_LidarScanCavNoiseless(benchmark::State& state) {
  LidarConfig config;
  config.range_noise_stddev_m = 0.0;
  config.dropout_probability = 0.0;
  run(state, Method::kFast, config, test::kEgoPose);
}
BENCHMARK(BM_LidarScanCavNoiseless)->Unit(benchmark::kMillisecond);

// Roadside unit on the south-west corner, facing the centre of the intersection.
constexpr cooperrisk::sim::Pose3 kPolePose{-12.0, -12.0, 0.0, 0.0, 0.0, 0.785};

void BM_LidarScanRoadside(benchmark::State& state) {
  run(state, Method::kFast, cooperrisk::sim::roadside_lidar_config(), kPolePose);
}
BENCHMARK(BM_LidarScanRoadside)->Unit(benchmark::kMillisecond);

void BM_LidarScanRoadsideBruteForce(benchmark::State& state) {
  run(state, Method::kBruteForce, cooperrisk::sim::roadside_lidar_config(), kPolePose);
}
BENCHMARK(BM_LidarScanRoadsideBruteForce)->Unit(benchmark::kMillisecond);

// Occlusion flags of the 99 other participants, seen from the ego car or the pole.
void run_visibility(benchmark::State& state, Method method, const LidarConfig& config,
                    const cooperrisk::sim::Pose3& carrier) {
  const auto scene = test::make_intersection_scene(100, 1);
  const auto pose = cooperrisk::sim::sensor_in_world(carrier, config.mount);
  std::vector<cooperrisk::sim::ParticipantVisibility> out;
  for (auto _ : state) {
    if (method == Method::kFast) {
      cooperrisk::sim::participant_visibility(scene, pose, config, out, test::kEgoId);
    } else {
      cooperrisk::sim::participant_visibility_brute_force(scene, pose, config, out,
                                                          test::kEgoId);
    }
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  std::uint32_t occluded = 0;
  for (const auto& v : out) occluded += v.occluded() ? 1U : 0U;
  state.counters["occluded_participants"] = occluded;
}

void BM_VisibilityCav(benchmark::State& state) {
  run_visibility(state, Method::kFast, LidarConfig{}, test::kEgoPose);
}
BENCHMARK(BM_VisibilityCav)->Unit(benchmark::kMicrosecond);

void BM_VisibilityCavBruteForce(benchmark::State& state) {
  run_visibility(state, Method::kBruteForce, LidarConfig{}, test::kEgoPose);
}
BENCHMARK(BM_VisibilityCavBruteForce)->Unit(benchmark::kMicrosecond);

void BM_VisibilityRoadside(benchmark::State& state) {
  run_visibility(state, Method::kFast, cooperrisk::sim::roadside_lidar_config(), kPolePose);
}
BENCHMARK(BM_VisibilityRoadside)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
