// Micro-benchmarks of the per-sample work every bus does on receive, with a memcpy
// of the same bytes as the baseline in the same run (the machine is noisy; compare
// ratios). Run: build/default/tests/cooperrisk_msg_bench
#include <cstring>
#include <vector>

#include <benchmark/benchmark.h>

#include "../bus/sample_messages.hpp"
#include "cooperrisk/msg/validate.hpp"

namespace {

using cooperrisk::test::sample_risk_map;

// Baseline: copying the cells once (what any receive path costs at least).
void BM_CopyRiskMapCells(benchmark::State& state) {
  const auto map = sample_risk_map(1);
  std::vector<float> dst(map.cells_f32.size());
  for (auto _ : state) {
    std::memcpy(dst.data(), map.cells_f32.data(), dst.size() * sizeof(float));
    benchmark::DoNotOptimize(dst.data());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * dst.size() * sizeof(float)));
}
BENCHMARK(BM_CopyRiskMapCells);

// validate() of a 282 x 160 x 7 float risk map (1.26 MB).
void BM_ValidateRiskMap(benchmark::State& state) {
  const auto map = sample_risk_map(1);
  for (auto _ : state) benchmark::DoNotOptimize(cooperrisk::msg::validate(map));
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * map.cells_f32.size() * sizeof(float)));
}
BENCHMARK(BM_ValidateRiskMap);

// Copying the whole plain message (what the in-process bus does per subscription).
void BM_CopyRiskMapMessage(benchmark::State& state) {
  const auto map = sample_risk_map(1);
  for (auto _ : state) {
    auto copy = map;
    benchmark::DoNotOptimize(copy.cells_f32.data());
  }
}
BENCHMARK(BM_CopyRiskMapMessage);

void BM_ValidateDetectionFrame(benchmark::State& state) {
  const auto frame = cooperrisk::test::sample_detection_frame(1);
  for (auto _ : state) benchmark::DoNotOptimize(cooperrisk::msg::validate(frame));
}
BENCHMARK(BM_ValidateDetectionFrame);

}  // namespace

BENCHMARK_MAIN();
