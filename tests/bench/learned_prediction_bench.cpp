// The learned predictors on a busy tick: 60 objects (80 % cars, 10 % cyclists, 10 %
// pedestrians) spread over 140 m x 80 m with 2 s of constant-velocity history, the
// shipped weights (deploy/models). Issue 7's target: cooperrisk with 60 objects x 6
// modes <= 10 ms on the 2-core machine.
// Run: build/learned/tests/risk/cooperrisk_learned_prediction_bench
//        --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "cooperrisk/prediction/learned_lstm.hpp"
#include "cooperrisk/prediction/learned_transformer.hpp"

namespace cooperrisk::prediction {
namespace {

std::vector<msg::TrackedObject> scene(int count) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<msg::TrackedObject> out;
  for (int i = 0; i < count; ++i) {
    msg::TrackedObject o;
    o.track_id = static_cast<std::uint32_t>(i + 1);
    const double r = unit(rng);
    o.object_class = r < 0.8   ? msg::ObjectClass::kCar
                     : r < 0.9 ? msg::ObjectClass::kCyclist
                               : msg::ObjectClass::kPedestrian;
    const double speed = o.object_class == msg::ObjectClass::kPedestrian ? 1.3 : 12.0 * unit(rng);
    const double yaw = 6.283 * unit(rng);
    o.box = {140.0 * unit(rng) - 70.0, 80.0 * unit(rng) - 40.0, 0.8, 4.5, 1.9, 1.6, yaw};
    o.vx_mps = speed * std::cos(yaw);
    o.vy_mps = speed * std::sin(yaw);
    for (int k = 4; k >= 0; --k) {
      o.history.push_back({100'000'000'000 - k * 500'000'000LL, o.box.x_m - o.vx_mps * 0.5 * k,
                           o.box.y_m - o.vy_mps * 0.5 * k, yaw, o.vx_mps, o.vy_mps});
    }
    out.push_back(o);
  }
  return out;
}

template <class P, class C>
void run(benchmark::State& state) {
  P predictor{C{}};
  const auto objects = scene(static_cast<int>(state.range(0)));
  const PredictionInput input{"cav1", 100'000'000'000, {}, objects, nullptr};
  for (auto _ : state) benchmark::DoNotOptimize(predictor.predict(input));
}

void BM_CooperRisk(benchmark::State& s) { run<CooperRiskPredictor, CooperRiskConfig>(s); }
void BM_CooperRiskMarginal(benchmark::State& s) {
  run<CooperRiskMarginalPredictor, CooperRiskMarginalConfig>(s);
}
void BM_Lstm(benchmark::State& s) { run<LstmPredictor, LstmConfig>(s); }

BENCHMARK(BM_CooperRisk)->Arg(10)->Arg(60)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CooperRiskMarginal)->Arg(60)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Lstm)->Arg(60)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cooperrisk::prediction

BENCHMARK_MAIN();
