// The LiDAR detector on a realistic scan: cav1 and rsu1 of the shipped scenario
// crossroad_signal_dense at t = 0 (about 90 participants), scanned by sim/lidar at
// 64 x 1024. Whole-pipeline runs with and without the static map (building
// footprints), each stage on its own input, and baselines in the same run: clustering
// without the voxel grid, and the whole pipeline without it.
// Run: build/perception/tests/agents/cooperrisk_perception_bench --benchmark_repetitions=5
//        --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <random>
#include <string>

#include "../agents/perception_test_world.hpp"
#include "cooperrisk/agents/lidar_detector.hpp"
#include "cooperrisk/agents/point_cloud_adapters.hpp"
#include "cooperrisk/core/config.hpp"
#include "cooperrisk/geometry/bev_iou.hpp"
#include "cooperrisk/sim/scenario.hpp"

namespace cooperrisk::agents {
namespace {

// One agent's scan and what the detector needs besides it.
struct AgentInput {
  PointCloud cloud;
  msg::Pose3 sensor_in_ground;
  std::vector<geometry::Polygon> regions;
};

struct BenchInputs {
  AgentInput cav;
  AgentInput rsu;
};

const BenchInputs& inputs() {
  static const BenchInputs in = [] {
    const auto scenario = config::load_file<sim::ScenarioConfig>(
        std::string(COOPERRISK_SCENARIO_DIR) + "/crossroad_signal_dense.yaml");
    std::string error;
    auto world = sim::make_generated_world(scenario, &error);
    if (!world) throw std::runtime_error(error);
    const sim::LidarScene scene = test::scene_of(*world);
    BenchInputs out;
    for (const sim::AgentState& agent : world->agents()) {
      AgentInput* target = agent.agent_id == "cav1"   ? &out.cav
                           : agent.agent_id == "rsu1" ? &out.rsu
                                                      : nullptr;
      if (target == nullptr) continue;
      const test::AgentSensor sensor = test::sensor_for(agent, 1);
      target->cloud = to_point_cloud(test::scan_of(scene, sensor));
      target->sensor_in_ground = sensor.sensor_in_ground();
      target->regions = test::static_regions(scene, sensor);
    }
    return out;
  }();
  return in;
}

void run_detect(benchmark::State& state, const AgentInput& in, const LidarDetectorConfig& config,
                bool with_map) {
  const LidarDetector detector(config);
  const std::span<const geometry::Polygon> regions =
      with_map ? std::span<const geometry::Polygon>(in.regions)
               : std::span<const geometry::Polygon>();
  DetectionResult r;
  for (auto _ : state) {
    r = detector.detect(in.cloud, in.sensor_in_ground, regions);
    benchmark::DoNotOptimize(r.detections.data());
  }
  state.counters["points"] = static_cast<double>(in.cloud.size());
  state.counters["obstacles"] = static_cast<double>(r.stats.obstacle_points);
  state.counters["voxels"] = static_cast<double>(r.stats.voxels);
  state.counters["clusters"] = static_cast<double>(r.stats.clusters);
  state.counters["detections"] = static_cast<double>(r.detections.size());
}

void BM_DetectCav(benchmark::State& state) {
  run_detect(state, inputs().cav, LidarDetectorConfig{}, true);
}
BENCHMARK(BM_DetectCav)->Unit(benchmark::kMillisecond);

void BM_DetectCavNoMap(benchmark::State& state) {
  run_detect(state, inputs().cav, LidarDetectorConfig{}, false);
}
BENCHMARK(BM_DetectCavNoMap)->Unit(benchmark::kMillisecond);

// Baseline: the same pipeline clustering every obstacle point (no voxel grid).
void BM_DetectCavNoVoxel(benchmark::State& state) {
  LidarDetectorConfig config;
  config.voxel_leaf_m = 0.0;
  run_detect(state, inputs().cav, config, true);
}
BENCHMARK(BM_DetectCavNoVoxel)->Unit(benchmark::kMillisecond);

void BM_DetectRsu(benchmark::State& state) {
  run_detect(state, inputs().rsu, LidarDetectorConfig{}, true);
}
BENCHMARK(BM_DetectRsu)->Unit(benchmark::kMillisecond);

void BM_DetectRsuNoMap(benchmark::State& state) {
  run_detect(state, inputs().rsu, LidarDetectorConfig{}, false);
}
BENCHMARK(BM_DetectRsuNoMap)->Unit(benchmark::kMillisecond);

// ---- stages of BM_DetectCav, each on the previous stage's output ----------------------

struct Stages {
  GroundStageResult ground;  // obstacles after the static map
  PointCloud voxels;
  std::vector<ClusterIndices> clusters;
  std::vector<PointCloud> cluster_points;
};

const Stages& cav_stages() {
  static const Stages s = [] {
    const LidarDetectorConfig c;
    const AgentInput& in = inputs().cav;
    Stages out;
    out.ground = remove_ground(in.cloud, in.sensor_in_ground, c);
    (void)remove_static_points(out.ground.obstacles, in.regions, c.static_margin_m);
    out.voxels = voxel_downsample(out.ground.obstacles, c.voxel_leaf_m);
    out.clusters = euclidean_clusters(out.voxels, c.cluster.tolerance_m);
    out.cluster_points = gather_cluster_points(out.clusters, out.voxels, out.ground.obstacles,
                                               c.voxel_leaf_m, c.cluster.min_points);
    return out;
  }();
  return s;
}

void BM_StageGround(benchmark::State& state) {
  const AgentInput& in = inputs().cav;
  const LidarDetectorConfig c;
  for (auto _ : state) {
    GroundStageResult g = remove_ground(in.cloud, in.sensor_in_ground, c);
    benchmark::DoNotOptimize(g.obstacles.data());
  }
}
BENCHMARK(BM_StageGround)->Unit(benchmark::kMillisecond);

// Includes copying the obstacle cloud the stage filters in place.
void BM_StageStaticMap(benchmark::State& state) {
  const AgentInput& in = inputs().cav;
  const GroundStageResult g = remove_ground(in.cloud, in.sensor_in_ground, LidarDetectorConfig{});
  for (auto _ : state) {
    PointCloud obstacles = g.obstacles;
    benchmark::DoNotOptimize(remove_static_points(obstacles, in.regions, 0.3));
  }
  state.counters["input"] = static_cast<double>(g.obstacles.size());
  state.counters["regions"] = static_cast<double>(in.regions.size());
}
BENCHMARK(BM_StageStaticMap)->Unit(benchmark::kMillisecond);

void BM_StageVoxel(benchmark::State& state) {
  const Stages& s = cav_stages();
  for (auto _ : state) {
    PointCloud v = voxel_downsample(s.ground.obstacles, LidarDetectorConfig{}.voxel_leaf_m);
    benchmark::DoNotOptimize(v.data());
  }
  state.counters["input"] = static_cast<double>(s.ground.obstacles.size());
}
BENCHMARK(BM_StageVoxel)->Unit(benchmark::kMillisecond);

void BM_StageCluster(benchmark::State& state) {
  const Stages& s = cav_stages();
  for (auto _ : state) {
    auto c = euclidean_clusters(s.voxels, LidarDetectorConfig{}.cluster.tolerance_m);
    benchmark::DoNotOptimize(c.data());
  }
  state.counters["input"] = static_cast<double>(s.voxels.size());
}
BENCHMARK(BM_StageCluster)->Unit(benchmark::kMillisecond);

// Baseline: the same clustering on every obstacle point.
void BM_StageClusterNoVoxel(benchmark::State& state) {
  const Stages& s = cav_stages();
  for (auto _ : state) {
    auto c = euclidean_clusters(s.ground.obstacles, LidarDetectorConfig{}.cluster.tolerance_m);
    benchmark::DoNotOptimize(c.data());
  }
  state.counters["input"] = static_cast<double>(s.ground.obstacles.size());
}
BENCHMARK(BM_StageClusterNoVoxel)->Unit(benchmark::kMillisecond);

void BM_StageGather(benchmark::State& state) {
  const Stages& s = cav_stages();
  const LidarDetectorConfig c;
  for (auto _ : state) {
    auto p = gather_cluster_points(s.clusters, s.voxels, s.ground.obstacles, c.voxel_leaf_m,
                                   c.cluster.min_points);
    benchmark::DoNotOptimize(p.data());
  }
}
BENCHMARK(BM_StageGather)->Unit(benchmark::kMillisecond);

// Box fit, class, score for every cluster, then the duplicate suppression.
void BM_StageBoxFit(benchmark::State& state) {
  const Stages& s = cav_stages();
  const LidarDetectorConfig c;
  const geometry::Vec2 sensor{inputs().cav.sensor_in_ground.x_m, inputs().cav.sensor_in_ground.y_m};
  for (auto _ : state) {
    std::vector<ObjectHypothesis> objects;
    for (const PointCloud& cluster : s.cluster_points) {
      if (auto o = fit_object(cluster, s.ground.plane, sensor, c)) objects.push_back(*o);
    }
    objects = suppress_overlaps(std::move(objects), c.suppression.max_overlap);
    benchmark::DoNotOptimize(objects.data());
  }
  state.counters["clusters"] = static_cast<double>(s.cluster_points.size());
}
BENCHMARK(BM_StageBoxFit)->Unit(benchmark::kMillisecond);

// One rotated-box BEV IoU of two overlapping boxes (the metric's and NMS's kernel).
void BM_BevIou(benchmark::State& state) {
  const msg::Box3 a{10.0, 5.0, 0.0, 4.6, 1.85, 1.5, 0.3};
  const msg::Box3 b{10.8, 5.4, 0.0, 4.4, 1.8, 1.5, 0.7};
  for (auto _ : state) benchmark::DoNotOptimize(geometry::bev_iou(a, b));
}
BENCHMARK(BM_BevIou)->Unit(benchmark::kNanosecond);

}  // namespace
}  // namespace cooperrisk::agents

BENCHMARK_MAIN();
