// Predictors on a busy tick: 60 objects (80 % cars, 10 % cyclists, 10 % pedestrians; a
// fifth of them standing) on the lanes and crosswalks of a built-in layout, 2 s of
// constant-velocity history, the ego frame away from the world frame.
// Run: build/prediction/tests/risk/cooperrisk_prediction_bench --benchmark_repetitions=5
//        --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "cooperrisk/prediction/cv_predictor.hpp"
#include "cooperrisk/prediction/map_predictor.hpp"
#include "cooperrisk/sim/layout.hpp"

namespace cooperrisk::prediction {
namespace {

constexpr std::int64_t kStampNs = 100'000'000'000;
constexpr std::int64_t kHalfSecondNs = 500'000'000;
constexpr int kObjects = 60;

const sim::Layout& layout(sim::LayoutKind kind) {
  static const sim::Layout crossroad = *sim::build_layout(sim::LayoutConfig{}, 1).layout;
  static const sim::Layout roundabout = [] {
    sim::LayoutConfig c;
    c.kind = sim::LayoutKind::kRoundabout;
    return *sim::build_layout(c, 1).layout;
  }();
  return kind == sim::LayoutKind::kRoundabout ? roundabout : crossroad;
}

// Point p heading h at `speed` (world), written in the ego frame of (ex, ey, eyaw).
msg::TrackedObject object(std::uint32_t id, msg::ObjectClass c, map::Point2 p, double h,
                          double speed, const msg::Pose3& ego) {
  const double ce = std::cos(ego.yaw_rad);
  const double se = std::sin(ego.yaw_rad);
  auto to_ego = [&](double x, double y) {
    return std::pair{ce * (x - ego.x_m) + se * (y - ego.y_m),
                     -se * (x - ego.x_m) + ce * (y - ego.y_m)};
  };
  msg::TrackedObject o;
  o.track_id = id;
  o.object_class = c;
  const bool ped = c == msg::ObjectClass::kPedestrian;
  const auto [x, y] = to_ego(p.x_m, p.y_m);
  const double yaw = h - ego.yaw_rad;
  o.box = {x, y, 0.8, ped ? 0.6 : 4.6, ped ? 0.6 : 1.9, 1.6, yaw};
  o.vx_mps = speed * std::cos(yaw);
  o.vy_mps = speed * std::sin(yaw);
  for (int k = 4; k >= 0; --k) {
    o.history.push_back({kStampNs - k * kHalfSecondNs, x - o.vx_mps * 0.5 * k,
                         y - o.vy_mps * 0.5 * k, yaw, o.vx_mps, o.vy_mps});
  }
  return o;
}

std::vector<msg::TrackedObject> scene(const map::LaneGraph& g, const msg::Pose3& ego) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<msg::TrackedObject> out;
  for (int i = 0; i < kObjects; ++i) {
    const auto id = static_cast<std::uint32_t>(i + 1);
    const double speed = unit(rng) < 0.2 ? 0.0 : 1.0 + 11.0 * unit(rng);
    if (i % 10 == 0 && !g.crosswalks().empty()) {
      const map::Crosswalk& cw =
          g.crosswalks()[static_cast<std::size_t>(i / 10) % g.crosswalks().size()];
      const double s = unit(rng) * cw.centre.length_m();
      out.push_back(object(id, msg::ObjectClass::kPedestrian, cw.centre.point_at(s),
                           cw.centre.heading_at(s), std::min(speed, 1.5), ego));
      continue;
    }
    const map::Lane& lane =
        g.lanes()[static_cast<std::size_t>(unit(rng) * g.lanes().size()) % g.lanes().size()];
    const double s = unit(rng) * lane.centre.length_m();
    const auto c = i % 10 == 5 ? msg::ObjectClass::kCyclist : msg::ObjectClass::kCar;
    out.push_back(object(id, c, lane.centre.point_at(s), lane.centre.heading_at(s), speed, ego));
  }
  return out;
}

template <class P, class Config>
void run(benchmark::State& state, sim::LayoutKind kind, Config config) {
  const msg::Pose3 ego{-20.0, 5.0, 0.0, 0.0, 0.0, 0.7};
  const map::LaneGraph& g = layout(kind).graph;
  const std::vector<msg::TrackedObject> objects = scene(g, ego);
  PredictionInput in;
  in.ego_id = "cav1";
  in.stamp_ns = kStampNs;
  in.ego_pose = ego;
  in.objects = objects;
  in.lanes = &g;
  P predictor(config);
  std::size_t modes = 0;
  for (auto _ : state) {
    PredictionResult r = predictor.predict(in);
    modes = 0;
    for (const auto& o : r.set.objects) modes += o.modes.size();
    benchmark::DoNotOptimize(r);
  }
  state.counters["objects"] = kObjects;
  state.counters["modes"] = static_cast<double>(modes);
}

void BM_Cv60(benchmark::State& state) {
  run<CvPredictor>(state, sim::LayoutKind::kCrossroad, CvConfig{});
}
void BM_Map60Crossroad(benchmark::State& state) {
  run<MapPredictor>(state, sim::LayoutKind::kCrossroad, MapConfig{});
}
void BM_Map60CrossroadMarginal(benchmark::State& state) {
  MapConfig c;
  c.scene.enabled = false;
  run<MapPredictor>(state, sim::LayoutKind::kCrossroad, c);
}
void BM_Map60Roundabout(benchmark::State& state) {
  run<MapPredictor>(state, sim::LayoutKind::kRoundabout, MapConfig{});
}

BENCHMARK(BM_Cv60)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Map60Crossroad)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Map60CrossroadMarginal)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Map60Roundabout)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace cooperrisk::prediction

BENCHMARK_MAIN();
