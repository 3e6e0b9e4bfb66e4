// Single-agent AP@0.5 of the LiDAR detector on every shipped generated scenario: each
// V2X agent (2 CAVs, 2 roadside units) scans the world with sim/lidar at t = 0, 5 and
// 10 s, detects, and is scored against the ground truth within 50 m of its sensor
// (REFERENCE.md section 4, global score sort, BEV IoU in the world frame). Prints the
// numbers (agents/perception/README.md quotes them) and asserts only sane bounds.
//
// Ground truth, two variants: objects within range with >= 5 LiDAR points (those with
// fewer are "don't care": detecting them is neither a TP nor an FP), and every object
// within range. Parked cars are map occluders, not world objects: they are "don't care"
// in both variants (a detector is right to see them). The agent's own vehicle is left
// out.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "cooperrisk/agents/lidar_detector.hpp"
#include "cooperrisk/agents/point_cloud_adapters.hpp"
#include "cooperrisk/core/config.hpp"
#include "cooperrisk/eval/average_precision.hpp"
#include "cooperrisk/sim/scenario.hpp"
#include "perception_test_world.hpp"

namespace cooperrisk::agents {
namespace {

namespace fs = std::filesystem;
constexpr double kRangeM = 50.0;
constexpr std::uint32_t kMinPoints = 5;

struct Tally {
  std::vector<eval::ApFrame> with_points;
  std::vector<eval::ApFrame> all_in_range;
  std::vector<eval::ApFrame> vehicles;  // car/truck/bus only, with points
  double detect_ms = 0.0;
  int scans = 0;
};

bool is_vehicle(msg::ObjectClass c) {
  return c == msg::ObjectClass::kCar || c == msg::ObjectClass::kTruck ||
         c == msg::ObjectClass::kBus;
}

std::vector<fs::path> generated_scenarios() {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(COOPERRISK_SCENARIO_DIR)) {
    if (e.path().extension() != ".yaml") continue;
    try {
      if (config::load_file<sim::ScenarioConfig>(e.path()).world == sim::WorldKind::kGenerated) {
        out.push_back(e.path());
      }
    } catch (const config::ConfigError&) {
      // Not a scenario (e.g. the held-out seed suite).
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

void print(const std::string& name, const Tally& t) {
  const auto line = [&](const char* gt, const std::vector<eval::ApFrame>& frames) {
    const eval::ApResult r = eval::average_precision(frames);
    eval::ApConfig per_frame;
    per_frame.score_order = eval::ScoreOrder::kPerFrame;
    const eval::ApResult p = eval::average_precision(frames, per_frame);
    std::printf(
        "%-11s %-22s frames %3zu  GT %4zu  TP %4zu  FP %4zu  AP@0.5 %.3f (per-frame order %.3f)\n",
        name.c_str(), gt, frames.size(), r.ground_truth, r.true_positives, r.false_positives,
        r.ap.value_or(0.0), p.ap.value_or(0.0));
  };
  line("GT with >= 5 points", t.with_points);
  line("GT all within 50 m", t.all_in_range);
  line("vehicles, >= 5 points", t.vehicles);
  std::printf("%-11s detect %.1f ms per scan (mean of %d, wall clock, this test's build)\n",
              name.c_str(), t.detect_ms / t.scans, t.scans);
}

// One agent's scan scored into `tally`.
void score_scan(const LidarDetector& detector, const test::AgentSensor& sensor,
                const sim::AgentState& agent, const sim::LidarScan& scan,
                const std::vector<msg::GroundTruthObject>& objects,
                const std::vector<msg::Box3>& parked, std::span<const geometry::Polygon> regions,
                Tally& tally) {
  const PointCloud cloud = to_point_cloud(scan);
  const auto start = std::chrono::steady_clock::now();
  const DetectionResult result = detector.detect(cloud, sensor.sensor_in_ground(), regions);
  const auto stop = std::chrono::steady_clock::now();
  ASSERT_TRUE(result.ok()) << result.error;
  tally.detect_ms += std::chrono::duration<double, std::milli>(stop - start).count();
  ++tally.scans;

  const geometry::Transform3 world_from_sensor = sensor.world_from_sensor_geometry();
  const double sx = world_from_sensor.translation.x;
  const double sy = world_from_sensor.translation.y;
  const auto in_range = [&](const msg::Box3& b) {
    return std::hypot(b.x_m - sx, b.y_m - sy) <= kRangeM;
  };
  eval::ApFrame with_points;
  eval::ApFrame all;
  eval::ApFrame vehicles;
  for (msg::Detection d : result.detections) {
    d.box = geometry::box_to_parent(d.box, world_from_sensor);
    if (!in_range(d.box)) continue;
    with_points.detections.push_back(d);
    all.detections.push_back(d);
    if (is_vehicle(d.object_class) || d.object_class == msg::ObjectClass::kUnknown) {
      vehicles.detections.push_back(d);
    }
  }
  for (std::size_t k = 0; k < objects.size(); ++k) {
    const msg::GroundTruthObject& o = objects[k];
    if (!sensor.roadside && o.object_id == agent.object_id) continue;  // the CAV itself
    if (!in_range(o.box)) continue;
    const bool seen = scan.participant_points[k] >= kMinPoints;
    all.ground_truth.push_back(o.box);
    (seen ? with_points.ground_truth : with_points.ignored).push_back(o.box);
    (seen && is_vehicle(o.object_class) ? vehicles.ground_truth : vehicles.ignored)
        .push_back(o.box);
  }
  for (const msg::Box3& p : parked) {
    if (!in_range(p)) continue;
    with_points.ignored.push_back(p);
    all.ignored.push_back(p);
    vehicles.ignored.push_back(p);
  }
  tally.with_points.push_back(std::move(with_points));
  tally.all_in_range.push_back(std::move(all));
  tally.vehicles.push_back(std::move(vehicles));
}

double ap(const std::vector<eval::ApFrame>& frames) {
  return eval::average_precision(frames).ap.value_or(0.0);
}

TEST(PerceptionApTest, SingleAgentApOnTheShippedScenarios) {
  const auto scenarios = generated_scenarios();
  ASSERT_GE(scenarios.size(), 6U);
  const LidarDetector detector{LidarDetectorConfig{}};
  // "cav", "rsu": with the static map (building footprints); "... no map": without.
  std::map<std::string, Tally> tallies;
  for (const fs::path& path : scenarios) {
    const auto scenario = config::load_file<sim::ScenarioConfig>(path);
    std::string error;
    auto world = sim::make_generated_world(scenario, &error);
    ASSERT_NE(world, nullptr) << error;
    for (const double t : {0.0, 5.0, 10.0}) {
      world->advance_to(t);
      const sim::LidarScene scene = test::scene_of(*world);
      const auto objects = world->objects();
      std::vector<msg::Box3> parked;
      for (const map::Occluder& o : scene.occluders) {
        if (test::is_parked_car(o)) parked.push_back(test::parked_car_box(o));
      }
      const auto agents = world->agents();
      for (std::size_t a = 0; a < agents.size(); ++a) {
        const test::AgentSensor sensor = test::sensor_for(agents[a], 100 + a);
        const sim::LidarScan scan = test::scan_of(scene, sensor);
        const std::string kind = sensor.roadside ? "rsu" : "cav";
        score_scan(detector, sensor, agents[a], scan, objects, parked,
                   test::static_regions(scene, sensor), tallies[kind]);
        score_scan(detector, sensor, agents[a], scan, objects, parked, {},
                   tallies[kind + " no map"]);
      }
    }
  }
  for (const auto& [name, tally] : tallies) print(name, tally);
  for (const auto& [name, tally] : tallies) {
    EXPECT_EQ(tally.scans, static_cast<int>(scenarios.size()) * 3 * 2) << name;
  }
  EXPECT_GT(ap(tallies["cav"].with_points), 0.3);
  EXPECT_GT(ap(tallies["rsu"].with_points), 0.3);
  EXPECT_GT(ap(tallies["cav no map"].with_points), 0.3);
  EXPECT_GT(ap(tallies["rsu no map"].with_points), 0.3);
  // Sanity: more ground truth counts without the point filter, so AP cannot rise.
  EXPECT_LE(ap(tallies["cav"].all_in_range), ap(tallies["cav"].with_points));
}

}  // namespace
}  // namespace cooperrisk::agents
