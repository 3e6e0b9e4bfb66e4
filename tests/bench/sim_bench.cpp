// Simulation step cost with ~100 participants (issue 3 target: one step <= 1 ms), beside
// the cost of the snapshot the world publishes every tick (a baseline in the same run).
#include <benchmark/benchmark.h>

#include "cooperrisk/sim/scenario.hpp"

namespace cooperrisk::sim {
namespace {

// A saturated crossroad: 200 m arms, demand above capacity, warmed up until about 100
// participants are present.
std::unique_ptr<TrafficSim> dense_sim(const Layout& layout) {
  TrafficConfig tc;
  tc.target_participants = 100;
  tc.arrival_rate_per_arm_hz = 0.6;
  auto sim = std::make_unique<TrafficSim>(layout, tc, 5);
  sim->populate();
  sim->run_until(150.0);
  return sim;
}

Layout dense_layout() {
  LayoutConfig lc;
  lc.approach_length_m = 200.0;
  return std::move(*build_layout(lc, 5).layout);
}

void BM_TrafficStep(benchmark::State& state) {
  const Layout layout = dense_layout();
  auto sim = dense_sim(layout);
  for (auto _ : state) sim->step();
  state.counters["participants"] = static_cast<double>(sim->participants().size());
}
BENCHMARK(BM_TrafficStep)->Unit(benchmark::kMicrosecond);

// One published 0.1 s tick: two 0.05 s steps and the ground-truth snapshot.
void BM_WorldTick(benchmark::State& state) {
  const Layout layout = dense_layout();
  auto sim = dense_sim(layout);
  for (auto _ : state) {
    sim->run_until(sim->time_s() + 0.1);
    std::vector<msg::GroundTruthObject> objects;
    for (const ParticipantState& p : sim->participants()) objects.push_back(to_ground_truth(p));
    benchmark::DoNotOptimize(objects.data());
  }
  state.counters["participants"] = static_cast<double>(sim->participants().size());
}
BENCHMARK(BM_WorldTick)->Unit(benchmark::kMicrosecond);

// Baseline: the snapshot alone.
void BM_Snapshot(benchmark::State& state) {
  const Layout layout = dense_layout();
  auto sim = dense_sim(layout);
  for (auto _ : state) {
    std::vector<msg::GroundTruthObject> objects;
    for (const ParticipantState& p : sim->participants()) objects.push_back(to_ground_truth(p));
    benchmark::DoNotOptimize(objects.data());
  }
}
BENCHMARK(BM_Snapshot)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace cooperrisk::sim

BENCHMARK_MAIN();
