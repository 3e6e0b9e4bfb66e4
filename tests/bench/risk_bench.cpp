// Risk maps and the query API on the dense scene (dense_scene.hpp): 60 participants
// (cars, trucks, cyclists, pedestrians) anywhere on the default 282 x 160 grid, 6 modes
// each fanning out over 3 s, 7 map steps. Baseline in the same run: the straightforward
// map (every cell x every mode through RiskField::expected_value, fast method, no
// truncation, one thread).
// Run: build/risk/tests/risk/cooperrisk_risk_bench --benchmark_repetitions=5
//        --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "cooperrisk/risk/risk_map_builder.hpp"
#include "cooperrisk/risk/risk_query.hpp"
#include "dense_scene.hpp"

namespace cooperrisk::risk {
namespace {

const EgoState kEgo{0.0, 0.0, 0.0, 10.0};
using bench::dense_scene;

void BM_RiskMapTruncated(benchmark::State& state) {
  RiskMapConfig map;
  map.threads = static_cast<int>(state.range(0));
  RiskMapBuilder builder(RiskFieldConfig{}, map);
  const msg::PredictionSet set = dense_scene();
  for (auto _ : state) {
    RiskMapResult r = builder.build(set, kEgo);
    benchmark::DoNotOptimize(r.map.cells_f32.data());
  }
  state.counters["threads"] = static_cast<double>(map.threads);
}
BENCHMARK(BM_RiskMapTruncated)->Arg(2)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// Also reports how far the truncated map is from this one: the largest cell error, the
// bound of the worst step, and the largest cell value, over all 7 steps.
void BM_RiskMapStraightforward(benchmark::State& state) {
  const RiskField field{RiskFieldConfig{}};
  const RiskMapConfig map;
  const ModeTracks tracks = make_mode_tracks(dense_scene(), field.config());
  std::vector<double> cells;
  for (auto _ : state) {
    cells = reference_risk_grid(field, map, tracks, kEgo);
    benchmark::DoNotOptimize(cells.data());
  }
  RiskMapBuilder builder(RiskFieldConfig{}, map);
  const std::vector<float> truncated = builder.fill(tracks, kEgo);
  double max_error = 0.0;
  double max_value = 0.0;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    max_error = std::max(max_error, std::abs(truncated[i] - cells[i]));
    max_value = std::max(max_value, cells[i]);
  }
  double bound = 0.0;
  for (std::size_t s = 0; s < map.step_times_s.size(); ++s) {
    bound = std::max(bound, truncation_error_bound(field, map, tracks, kEgo, s));
  }
  state.counters["max_error"] = max_error;
  state.counters["bound"] = bound;
  state.counters["max_value"] = max_value;
}
BENCHMARK(BM_RiskMapStraightforward)->Unit(benchmark::kMillisecond)->Iterations(1);

// One E[V] evaluation; the ego walks over 64 positions from the centre to 40 m out.
void BM_Expectation(benchmark::State& state) {
  RiskFieldConfig config;
  config.expectation = state.range(0) == 0 ? ExpectationMethod::kExact : ExpectationMethod::kFast;
  const RiskField field(config);
  const GaussianParticipant p = gaussian_from_sigmas(5.0, 2.0, 1.0, 0.6, 0.3, 0.4, 6.0, 1500.0);
  std::vector<EgoState> egos;
  for (int i = 0; i < 64; ++i) egos.push_back({5.0 + 0.6 * i, 2.0 - 0.2 * i, 0.1, 9.0});
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(field.expected_value_and_gradient(egos[i++ % egos.size()], p));
  }
  state.SetLabel(state.range(0) == 0 ? "exact (32 nodes)" : "fast (3x3 Gauss-Hermite)");
}
BENCHMARK(BM_Expectation)->Arg(0)->Arg(1);

// The planner's call: value + gradient at one trajectory point, 60 x 6 modes summed.
void BM_QueryValueAndGradient(benchmark::State& state) {
  RiskFieldConfig config;
  config.expectation = state.range(0) == 0 ? ExpectationMethod::kExact : ExpectationMethod::kFast;
  const RiskQuery query(config, dense_scene());
  double t = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(query.evaluate({3.0 * t, 0.5, 0.05, 10.0}, t));
    t = t > 3.0 ? 0.0 : t + 0.1;
  }
  state.SetLabel(state.range(0) == 0 ? "exact" : "fast");
}
BENCHMARK(BM_QueryValueAndGradient)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace cooperrisk::risk

BENCHMARK_MAIN();
