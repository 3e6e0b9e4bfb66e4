// Tracker and assignment cost at the fusion server's load: one tracker update with about
// 100 confirmed tracks and 100 noisy detections per tick (cv and ctrv), the snapshot of
// all tracks with their histories that the node publishes every tick, and the 100 x 100
// assignment, dense (every pair allowed) and banded (3 allowed pairs per row).
// Budget (fusion + tracking of 4 agents x 100 detections <= 2 ms per tick): the tracker
// should stay under 1 ms.
// Run: build/tracking/tests/fusion/cooperrisk_tracking_bench --benchmark_repetitions=5
//        --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "cooperrisk/assignment/assignment.hpp"
#include "cooperrisk/fusion/tracker.hpp"

namespace cooperrisk::fusion {
namespace {

constexpr std::int64_t kTickNs = 100'000'000;  // 10 Hz
constexpr int kTargets = 100;
// 100 s of ticks: every target turns a whole number of circles in that time, so the
// frames repeat seamlessly and the benchmark can run as long as it likes.
constexpr int kFrames = 1000;

struct Scene {
  std::vector<std::vector<TrackInput>> frames;
};

// Targets on circles inside the evaluation range (140 m x 80 m), 1-3 laps per 100 s at
// radii of 5-35 m (speeds of 0.3-6.6 m/s), 5 % missed detections, 0.3 m noise.
const Scene& scene() {
  static const Scene s = [] {
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> cx(-35.0, 35.0);
    std::uniform_real_distribution<double> cy(-5.0, 5.0);
    std::uniform_real_distribution<double> radius(5.0, 35.0);
    std::uniform_real_distribution<double> phase(0.0, 2.0 * std::numbers::pi);
    std::uniform_int_distribution<int> laps(1, 3);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::normal_distribution<double> noise(0.0, 0.3);
    struct Circle {
      double cx, cy, r, phase, omega;
    };
    std::vector<Circle> circles;
    for (int i = 0; i < kTargets; ++i) {
      const double omega = 2.0 * std::numbers::pi * laps(rng) / (kFrames * 0.1);
      circles.push_back({cx(rng), cy(rng), radius(rng), phase(rng), omega});
    }
    Scene out;
    for (int k = 0; k < kFrames; ++k) {
      std::vector<TrackInput> frame;
      for (const Circle& c : circles) {
        if (unit(rng) < 0.05) continue;
        const double a = c.phase + c.omega * k * 0.1;
        TrackInput d;
        d.object_class = msg::ObjectClass::kCar;
        d.score = 0.8F;
        d.box = msg::Box3{c.cx + c.r * std::cos(a) + noise(rng),
                          c.cy + c.r * std::sin(a) + noise(rng),
                          0.8,
                          4.5,
                          1.8,
                          1.6,
                          a + std::numbers::pi / 2};
        frame.push_back(d);
      }
      out.frames.push_back(std::move(frame));
    }
    return out;
  }();
  return s;
}

// A tracker after 3 s of the scene: every target has a confirmed track.
Tracker warmed_up(MotionModel model, int& tick) {
  TrackerConfig config;
  config.motion_model = model;
  Tracker tracker(config);
  for (tick = 0; tick < 30; ++tick) {
    (void)tracker.update(tick * kTickNs, scene().frames[static_cast<std::size_t>(tick)]);
  }
  return tracker;
}

void run_update(benchmark::State& state, MotionModel model) {
  int tick = 0;
  Tracker tracker = warmed_up(model, tick);
  TrackerStats stats;
  for (auto _ : state) {
    stats =
        tracker.update(tick * kTickNs, scene().frames[static_cast<std::size_t>(tick % kFrames)]);
    benchmark::DoNotOptimize(stats);
    ++tick;
  }
  state.counters["tracks"] = static_cast<double>(stats.tracks);
  state.counters["detections"] = static_cast<double>(stats.detections);
  state.counters["associated"] = static_cast<double>(stats.associated);
}

void BM_TrackerUpdateCv(benchmark::State& state) { run_update(state, MotionModel::kCv); }
BENCHMARK(BM_TrackerUpdateCv)->Unit(benchmark::kMicrosecond);

void BM_TrackerUpdateCtrv(benchmark::State& state) { run_update(state, MotionModel::kCtrv); }
BENCHMARK(BM_TrackerUpdateCtrv)->Unit(benchmark::kMicrosecond);

// What the node does after each update: every track with its 5-sample history.
void BM_TrackerSnapshot(benchmark::State& state) {
  int tick = 0;
  Tracker tracker = warmed_up(MotionModel::kCv, tick);
  for (; tick < 60; ++tick) {
    (void)tracker.update(tick * kTickNs, scene().frames[static_cast<std::size_t>(tick)]);
  }
  std::vector<Track> tracks;
  for (auto _ : state) {
    tracks = tracker.tracks();
    benchmark::DoNotOptimize(tracks.data());
  }
  state.counters["tracks"] = static_cast<double>(tracks.size());
}
BENCHMARK(BM_TrackerSnapshot)->Unit(benchmark::kMicrosecond);

// Uniform random costs, every pair allowed: the worst case of the solver.
void BM_Assignment100Dense(benchmark::State& state) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> cost(0.0, 100.0);
  std::vector<double> costs(100 * 100);
  for (double& c : costs) c = cost(rng);
  for (auto _ : state) {
    assignment::Assignment a = assignment::solve(costs, 100, 100);
    benchmark::DoNotOptimize(a.total_cost);
  }
}
BENCHMARK(BM_Assignment100Dense)->Unit(benchmark::kMicrosecond);

// A band: each row allows its own and the neighbouring columns, the rest forbidden. The
// allowed pairs form one chain, so splitting into components does not help: the
// solver's worst gated case (the tracker's scene splits into ~1 x 1 components).
void BM_Assignment100Gated(benchmark::State& state) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> cost(0.0, 10.0);
  std::vector<double> costs(100 * 100, assignment::kForbidden);
  for (int r = 0; r < 100; ++r) {
    for (int c = std::max(0, r - 1); c <= std::min(99, r + 1); ++c) costs[r * 100 + c] = cost(rng);
  }
  for (auto _ : state) {
    assignment::Assignment a = assignment::solve(costs, 100, 100);
    benchmark::DoNotOptimize(a.total_cost);
  }
}
BENCHMARK(BM_Assignment100Gated)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace cooperrisk::fusion

BENCHMARK_MAIN();
