// The risk node's work for one ego view, as it runs at every fusion tick: predict 60
// tracked objects (80 % cars, 10 % cyclists, 10 % pedestrians, a fifth standing, placed
// on the lanes and crosswalks of the built-in crossroad, 2 s of history), screen the
// forecasts, publish the PredictionSet, build the full risk map stack (282 x 160 x 7,
// defaults) and publish it, on the in-process bus with a subscriber for both.
// Run: build/risknode/tests/risk/cooperrisk_risk_node_bench --benchmark_repetitions=5
//        --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "cooperrisk/bus/inproc_bus.hpp"
#include "cooperrisk/prediction/cv_predictor.hpp"
#include "cooperrisk/prediction/map_predictor.hpp"
#include "cooperrisk/risk/risk_node.hpp"
#include "cooperrisk/sim/layout.hpp"

namespace cooperrisk::risk {
namespace {

constexpr std::int64_t kStampNs = 100'000'000'000;
constexpr std::int64_t kHalfSecondNs = 500'000'000;
constexpr int kObjects = 60;

const sim::Layout& crossroad() {
  static const sim::Layout layout = *sim::build_layout(sim::LayoutConfig{}, 1).layout;
  return layout;
}

// An object at world point `p` heading `heading` at `speed`, in the frame of `ego`.
msg::TrackedObject tracked(std::uint32_t id, msg::ObjectClass c, map::Point2 p, double heading,
                           double speed, const msg::Pose3& ego) {
  const double ce = std::cos(ego.yaw_rad), se = std::sin(ego.yaw_rad);
  const double x = ce * (p.x_m - ego.x_m) + se * (p.y_m - ego.y_m);
  const double y = -se * (p.x_m - ego.x_m) + ce * (p.y_m - ego.y_m);
  const double yaw = heading - ego.yaw_rad;
  const bool walker = c == msg::ObjectClass::kPedestrian;
  msg::TrackedObject o;
  o.track_id = id;
  o.object_class = c;
  o.score = 0.9F;
  o.box = {x, y, 0.8, walker ? 0.6 : 4.6, walker ? 0.6 : 1.9, 1.6, yaw};
  o.vx_mps = speed * std::cos(yaw);
  o.vy_mps = speed * std::sin(yaw);
  for (int k = 4; k >= 0; --k) {
    o.history.push_back({kStampNs - k * kHalfSecondNs, x - o.vx_mps * 0.5 * k,
                         y - o.vy_mps * 0.5 * k, yaw, o.vx_mps, o.vy_mps});
  }
  return o;
}

msg::FusedObjects busy_view(const map::LaneGraph& g) {
  msg::FusedObjects view;
  view.ego_id = "cav1";
  view.stamp_ns = view.capture_stamp_ns = kStampNs;
  view.ego_pose = {-20.0, 5.0, 0.0, 0.0, 0.0, 0.7};
  view.perception_mode = "v2x";
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < kObjects; ++i) {
    const auto id = static_cast<std::uint32_t>(i + 1);
    const double speed = unit(rng) < 0.2 ? 0.0 : 1.0 + 11.0 * unit(rng);
    if (i % 10 == 0) {
      const map::Crosswalk& cw =
          g.crosswalks()[static_cast<std::size_t>(i / 10) % g.crosswalks().size()];
      const double s = unit(rng) * cw.centre.length_m();
      view.objects.push_back(tracked(id, msg::ObjectClass::kPedestrian, cw.centre.point_at(s),
                                     cw.centre.heading_at(s), std::min(speed, 1.5), view.ego_pose));
      continue;
    }
    const map::Lane& lane = g.lanes()[static_cast<std::size_t>(unit(rng) * g.lanes().size())];
    const double s = unit(rng) * lane.centre.length_m();
    view.objects.push_back(
        tracked(id, i % 10 == 5 ? msg::ObjectClass::kCyclist : msg::ObjectClass::kCar,
                lane.centre.point_at(s), lane.centre.heading_at(s), speed, view.ego_pose));
  }
  return view;
}

void run(benchmark::State& state, std::unique_ptr<prediction::Predictor> predictor,
         const RiskNodeConfig& config) {
  const map::LaneGraph& g = crossroad().graph;
  const msg::FusedObjects view = busy_view(g);
  SystemClock clock;
  bus::InProcessBus bus(clock);
  std::size_t modes = 0;
  auto predictions = bus.subscribe<msg::PredictionSet>(
      config.predictions_topic, bus::QoS::reliable(1),
      [&modes](const msg::PredictionSet& p, const bus::SampleInfo&) {
        modes = 0;
        for (const auto& o : p.objects) modes += o.modes.size();
      });
  auto maps = bus.subscribe<msg::RiskMap>(config.risk_map_topic, bus::QoS::reliable(1),
                                          [](const msg::RiskMap&, const bus::SampleInfo&) {});
  RiskNode node(bus, config, std::move(predictor), &g);
  for (auto _ : state) {
    node.process_view(view);
    bus.spin_until_idle();  // delivery (validation + copy) of both messages is part of it
  }
  const EgoCounters& e = node.ego_counters().at("cav1");
  state.counters["objects"] = kObjects;
  state.counters["modes"] = static_cast<double>(modes);
  state.counters["predict_ms"] = 1e3 * e.predict_s_sum / static_cast<double>(e.views);
  state.counters["risk_map_ms"] =
      e.maps > 0 ? 1e3 * e.risk_map_s_sum / static_cast<double>(e.maps) : 0.0;
}

void BM_RiskNodeView60Map(benchmark::State& state) {
  run(state, std::make_unique<prediction::MapPredictor>(prediction::MapConfig{}), {});
}
void BM_RiskNodeView60MapUint16(benchmark::State& state) {
  RiskNodeConfig c;
  c.risk_map.encoding = MapEncoding::kUint16;
  run(state, std::make_unique<prediction::MapPredictor>(prediction::MapConfig{}), c);
}
void BM_RiskNodeView60Cv(benchmark::State& state) {
  run(state, std::make_unique<prediction::CvPredictor>(prediction::CvConfig{}), {});
}
void BM_RiskNodeView60PredictOnly(benchmark::State& state) {
  RiskNodeConfig c;
  c.publish_maps = false;
  run(state, std::make_unique<prediction::MapPredictor>(prediction::MapConfig{}), c);
}

BENCHMARK(BM_RiskNodeView60Map)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RiskNodeView60MapUint16)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RiskNodeView60Cv)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RiskNodeView60PredictOnly)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace cooperrisk::risk

BENCHMARK_MAIN();
