#include "cooperrisk/agents/lidar_detector.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "cooperrisk/agents/point_cloud_adapters.hpp"
#include "cooperrisk/core/config.hpp"
#include "cooperrisk/geometry/bev_iou.hpp"
#include "cooperrisk/io/opv2v.hpp"
#include "perception_test_world.hpp"

namespace cooperrisk::agents {
namespace {

constexpr double kPi = std::numbers::pi;
using test::AgentSensor;

// Scans `scene` from `sensor` and returns the detections with world-frame boxes.
std::vector<msg::Detection> detect_in_world(const sim::LidarScene& scene, const AgentSensor& sensor,
                                            const LidarDetectorConfig& config = {}) {
  const LidarDetector detector(config);
  const DetectionResult r =
      detector.detect(to_point_cloud(test::scan_of(scene, sensor)), sensor.sensor_in_ground());
  EXPECT_TRUE(r.ok()) << r.error;
  std::vector<msg::Detection> out = r.detections;
  const geometry::Transform3 world_from_sensor = sensor.world_from_sensor_geometry();
  for (msg::Detection& d : out) d.box = geometry::box_to_parent(d.box, world_from_sensor);
  return out;
}

double best_iou(const std::vector<msg::Detection>& detections, const msg::Box3& truth,
                const msg::Detection** best = nullptr) {
  double iou = 0.0;
  for (const msg::Detection& d : detections) {
    const double v = geometry::bev_iou(d.box, truth);
    if (v > iou) {
      iou = v;
      if (best != nullptr) *best = &d;
    }
  }
  return iou;
}

msg::Box3 car_box(double x, double y, double yaw) { return {x, y, 0.75, 4.6, 1.85, 1.5, yaw}; }

TEST(LidarDetectorTest, DefaultConfigIsValidAndRoundTripsThroughYaml) {
  const LidarDetectorConfig defaults;
  EXPECT_FALSE(check_lidar_detector_config(defaults).has_value());
  LidarDetectorConfig c;
  c.box_fit.criterion = FitCriterion::kArea;
  c.classes.truck.length_m = 8.5;
  c.ground.min_inliers = 321;
  const auto back = config::load_string<LidarDetectorConfig>(config::to_yaml(c), "detector.yaml");
  EXPECT_EQ(back.box_fit.criterion, FitCriterion::kArea);
  EXPECT_DOUBLE_EQ(back.classes.truck.length_m, 8.5);
  EXPECT_EQ(back.ground.min_inliers, 321U);
  EXPECT_NE(config::describe<LidarDetectorConfig>().find("ground.max_slope_deg"),
            std::string::npos);
}

TEST(LidarDetectorTest, AbsurdConfigIsRejectedNamingTheKey) {
  const auto expect_problem = [](LidarDetectorConfig c, const char* key) {
    const auto p = check_lidar_detector_config(c);
    ASSERT_TRUE(p.has_value()) << key;
    EXPECT_NE(p->find(key), std::string::npos) << *p;
    EXPECT_THROW(LidarDetector{c}, std::invalid_argument);
  };
  LidarDetectorConfig c;
  c.max_range_m = 1.0;  // below min_range_m
  expect_problem(c, "max_range_m");
  c = {};
  c.voxel_leaf_m = 0.001;  // PCL's grid would overflow
  expect_problem(c, "voxel_leaf_m");
  c = {};
  c.voxel_leaf_m = 0.03;
  c.max_range_m = 500.0;  // 0.03 m leaves over 1 km: too many cells
  expect_problem(c, "voxel_leaf_m");
  c = {};
  c.cluster.tolerance_m = std::numeric_limits<double>::quiet_NaN();
  expect_problem(c, "cluster.tolerance_m");
  c = {};
  c.ground.max_slope_deg = 80.0;
  expect_problem(c, "ground.max_slope_deg");
  c = {};
  c.box_fit.fine_step_deg = 10.0;  // above the coarse step
  expect_problem(c, "box_fit.fine_step_deg");
  c = {};
  c.classes.car.width_m = -1.0;
  expect_problem(c, "classes.car");
  c = {};
  c.score.unknown_scale = 2.0;
  expect_problem(c, "score.unknown_scale");
}

TEST(LidarDetectorTest, EmptyNanAndBadPoseInputs) {
  const LidarDetector detector{LidarDetectorConfig{}};
  const msg::Pose3 roof{0.0, 0.0, 1.9, 0.0, 0.0, 0.0};
  const DetectionResult empty = detector.detect({}, roof);
  EXPECT_TRUE(empty.ok());
  EXPECT_TRUE(empty.detections.empty());
  EXPECT_FALSE(empty.stats.ground_plane_fitted);

  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  PointCloud bad{{nan, 0.0F, 0.0F, 0.0F},
                 {1.0F, inf, 0.0F, 0.0F},
                 {5.0F, 0.0F, nan, 0.0F},
                 {10.0F, 0.0F, -1.0F, 0.2F}};
  const DetectionResult r = detector.detect(bad, roof);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.stats.input_points, 4U);
  EXPECT_EQ(r.stats.nonfinite_points, 3U);
  EXPECT_TRUE(r.detections.empty());

  msg::Pose3 broken = roof;
  broken.pitch_rad = std::numeric_limits<double>::quiet_NaN();
  const DetectionResult e = detector.detect(bad, broken);
  EXPECT_FALSE(e.ok());
  EXPECT_NE(e.error.find("sensor_in_ground"), std::string::npos);
  EXPECT_TRUE(e.detections.empty());
}

TEST(LidarDetectorTest, GroundFromThePitchedRoadsideUnit) {
  sim::LidarScene scene;  // the ground alone
  const AgentSensor rsu = test::roadside_sensor(0.0, 0.0, 0.3, 5);
  const sim::LidarScan scan = test::scan_of(scene, rsu);
  const DetectionResult r =
      LidarDetector{LidarDetectorConfig{}}.detect(to_point_cloud(scan), rsu.sensor_in_ground());
  ASSERT_TRUE(r.stats.ground_plane_fitted);
  EXPECT_NEAR(r.stats.ground_plane.a, 0.0, 2e-3);
  EXPECT_NEAR(r.stats.ground_plane.b, 0.0, 2e-3);
  EXPECT_NEAR(r.stats.ground_plane.d, 0.0, 0.02);
  EXPECT_EQ(r.stats.obstacle_points, 0U);
  EXPECT_TRUE(r.detections.empty());
  EXPECT_GT(r.stats.ground_points, scan.points.size() / 2);
}

TEST(LidarDetectorTest, GroundOffsetFromAWrongMountHeightIsFitted) {
  // The sensor believes it is 1.9 m up but sits 2.2 m up: the ground appears at
  // z = -0.3 in its level frame; the fitted plane finds it and the car is still found.
  sim::LidarScene scene;
  const msg::Box3 truth = car_box(15.0, 3.0, 0.4);
  scene.participants.push_back(test::participant_box(1, truth));
  AgentSensor cav = test::cav_sensor(0.0, 0.0, 0.0, 9);
  cav.lidar.mount.z_m = 2.2;
  const LidarDetector detector{LidarDetectorConfig{}};
  msg::Pose3 believed = cav.sensor_in_ground();
  believed.z_m = 1.9;
  const DetectionResult r = detector.detect(to_point_cloud(test::scan_of(scene, cav)), believed);
  ASSERT_TRUE(r.stats.ground_plane_fitted);
  EXPECT_NEAR(r.stats.ground_plane.d, 0.3, 0.03);  // z + 0.3 = 0
  ASSERT_EQ(r.detections.size(), 1U);
  EXPECT_EQ(r.detections[0].object_class, msg::ObjectClass::kCar);
  EXPECT_NEAR(r.detections[0].box.height_m, 1.5, 0.15);
}

// A car at several positions and headings around a CAV and a roadside unit: the
// detection's BEV IoU with the truth (world frame) is high and the class is car.
TEST(LidarDetectorTest, SingleCarsAroundCavAndRoadsideUnit) {
  const AgentSensor sensors[] = {test::cav_sensor(0.0, 0.0, 0.0, 3),
                                 test::roadside_sensor(0.0, 0.0, 0.0, 4)};
  int checked = 0;
  double worst = 1.0;
  for (const AgentSensor& sensor : sensors) {
    for (const double range : {10.0, 20.0, 35.0}) {
      for (const double azimuth_deg : {0.0, 40.0, 135.0, -100.0}) {
        for (const double yaw_deg : {0.0, 30.0, 75.0}) {
          const double az = azimuth_deg * kPi / 180.0;
          const msg::Box3 truth =
              car_box(range * std::cos(az), range * std::sin(az), yaw_deg * kPi / 180.0);
          sim::LidarScene scene;
          scene.participants.push_back(test::participant_box(1, truth));
          const auto detections = detect_in_world(scene, sensor);
          const msg::Detection* best = nullptr;
          const double iou = best_iou(detections, truth, &best);
          worst = std::min(worst, iou);
          EXPECT_GE(iou, 0.5) << sensor.agent_id << " range " << range << " azimuth " << azimuth_deg
                              << " yaw " << yaw_deg;
          if (best != nullptr) {
            EXPECT_EQ(best->object_class, msg::ObjectClass::kCar);
            EXPECT_GT(best->score, 0.3F);
            EXPECT_LE(best->score, 1.0F);
          }
          ++checked;
        }
      }
    }
  }
  EXPECT_EQ(checked, 72);
  std::printf("single cars: worst BEV IoU %.3f\n", worst);
}

TEST(LidarDetectorTest, ClassesSeenFromTheRoadsideUnit) {
  const AgentSensor rsu = test::roadside_sensor(0.0, 0.0, 0.0, 6);
  struct Case {
    msg::Box3 box;
    msg::ObjectClass cls;
  };
  const Case cases[] = {
      {{18.0, 4.0, 1.75, 10.0, 2.5, 3.5, 0.2}, msg::ObjectClass::kTruck},
      {{22.0, -6.0, 1.6, 12.0, 2.55, 3.2, 1.2}, msg::ObjectClass::kBus},
      {{14.0, 8.0, 0.9, 1.8, 0.7, 1.8, 0.5}, msg::ObjectClass::kCyclist},
      {{12.0, -5.0, 0.85, 0.6, 0.6, 1.7, 0.0}, msg::ObjectClass::kPedestrian},
  };
  for (const Case& c : cases) {
    sim::LidarScene scene;
    scene.participants.push_back(test::participant_box(1, c.box));
    const auto detections = detect_in_world(scene, rsu);
    const msg::Detection* best = nullptr;
    const double iou = best_iou(detections, c.box, &best);
    ASSERT_NE(best, nullptr) << static_cast<int>(c.cls);
    EXPECT_EQ(best->object_class, c.cls);
    EXPECT_GE(iou, c.cls == msg::ObjectClass::kPedestrian ? 0.3 : 0.5) << static_cast<int>(c.cls);
  }
}

// A car hidden behind a building from a CAV is not detected by it but is detected from
// a roadside unit on the other corner that sees it.
TEST(LidarDetectorTest, OccludedFromTheCavSeenFromTheRoadsideUnit) {
  sim::LidarScene scene;
  // North-west corner block, 15 m high.
  scene.occluders.push_back(
      {100, {{-25.0, 3.0}, {-12.0, 3.0}, {-12.0, 20.0}, {-25.0, 20.0}}, 15.0});
  const msg::Box3 hidden = car_box(-1.75, 20.0, -kPi / 2.0);  // southbound on the north arm
  const msg::Box3 visible = car_box(-15.0, -1.75, 0.0);       // ahead of the CAV
  scene.participants.push_back(test::participant_box(7, hidden));
  scene.participants.push_back(test::participant_box(8, visible));
  scene.participants.push_back(test::participant_box(9, car_box(-30.0, -1.75, 0.0)));  // the CAV
  const AgentSensor cav = test::cav_sensor(-30.0, -1.75, 0.0, 11, 9);
  const AgentSensor rsu = test::roadside_sensor(12.0, 12.0, -3.0 * kPi / 4.0, 12);

  const sim::LidarScan cav_scan = test::scan_of(scene, cav);
  const sim::LidarScan rsu_scan = test::scan_of(scene, rsu);
  ASSERT_EQ(cav_scan.participant_points[0], 0U);  // the scene really hides it
  ASSERT_GT(rsu_scan.participant_points[0], 50U);

  const auto from_cav = detect_in_world(scene, cav);
  const auto from_rsu = detect_in_world(scene, rsu);
  EXPECT_GE(best_iou(from_cav, visible), 0.5);
  for (const msg::Detection& d : from_cav) {
    EXPECT_GT(std::hypot(d.box.x_m - hidden.x_m, d.box.y_m - hidden.y_m), 5.0);
  }
  EXPECT_GE(best_iou(from_rsu, hidden), 0.5);
}

TEST(LidarDetectorTest, StagesChainedByHandGiveTheSameDetections) {
  sim::LidarScene scene;
  scene.participants.push_back(test::participant_box(1, car_box(12.0, 4.0, 0.3)));
  scene.participants.push_back(test::participant_box(2, car_box(-8.0, -6.0, 1.3)));
  scene.participants.push_back(test::participant_box(3, {5.0, -9.0, 0.85, 0.6, 0.6, 1.7, 0.0}));
  const AgentSensor cav = test::cav_sensor(0.0, 0.0, 0.0, 13);
  const PointCloud cloud = to_point_cloud(test::scan_of(scene, cav));
  const LidarDetectorConfig config;
  const DetectionResult whole = LidarDetector{config}.detect(cloud, cav.sensor_in_ground());

  const GroundStageResult ground = remove_ground(cloud, cav.sensor_in_ground(), config);
  const PointCloud voxels = voxel_downsample(ground.obstacles, config.voxel_leaf_m);
  EXPECT_LT(voxels.size(), ground.obstacles.size());
  const auto clusters = euclidean_clusters(voxels, config.cluster.tolerance_m);
  const auto points = gather_cluster_points(clusters, voxels, ground.obstacles, config.voxel_leaf_m,
                                            config.cluster.min_points);
  std::size_t gathered = 0;
  for (const PointCloud& c : points) gathered += c.size();
  EXPECT_EQ(gathered, ground.obstacles.size());  // every obstacle point found its voxel
  std::vector<ObjectHypothesis> objects;
  for (const PointCloud& c : points) {
    if (auto o = fit_object(c, ground.plane, {0.0, 0.0}, config)) objects.push_back(*o);
  }
  objects = suppress_overlaps(std::move(objects), config.suppression.max_overlap);
  ASSERT_EQ(objects.size(), whole.detections.size());
  ASSERT_EQ(objects.size(), 3U);
  // The roof sensor's frame is the ground frame raised by 1.9 m.
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const msg::Detection& d = whole.detections[i];
    EXPECT_EQ(d.score, objects[i].score);
    EXPECT_EQ(d.object_class, objects[i].object_class);
    EXPECT_NEAR(d.box.x_m, objects[i].box.x_m, 1e-9);
    EXPECT_NEAR(d.box.y_m, objects[i].box.y_m, 1e-9);
    EXPECT_NEAR(d.box.z_m, objects[i].box.z_m - 1.9, 1e-9);
    EXPECT_NEAR(d.box.yaw_rad, objects[i].box.yaw_rad, 1e-9);
  }
  EXPECT_GE(whole.detections[0].score, whole.detections[1].score);
  EXPECT_GE(whole.detections[1].score, whole.detections[2].score);
}

TEST(LidarDetectorTest, StaticRegionsDropWallsNotRoadUsers) {
  // A CAV facing an 8 m wide building 20 m ahead, a car 3 m in front of its wall. The
  // visible facade is 2.6 m high (the top ring at 20 m) and 8 m wide: without the map
  // its pieces pass as objects.
  sim::LidarScene scene;
  scene.occluders.push_back({100, {{20.0, -4.0}, {30.0, -4.0}, {30.0, 4.0}, {20.0, 4.0}}, 12.0});
  const msg::Box3 truth = car_box(15.0, 2.0, 1.5);  // 1.85 wide: 3 m off the wall at x = 20
  scene.participants.push_back(test::participant_box(1, truth));
  const AgentSensor cav = test::cav_sensor(0.0, 0.0, 0.0, 21);
  const PointCloud cloud = to_point_cloud(test::scan_of(scene, cav));
  const LidarDetector detector{LidarDetectorConfig{}};
  const std::vector<geometry::Polygon> regions = test::static_regions(scene, cav);
  const DetectionResult with_map = detector.detect(cloud, cav.sensor_in_ground(), regions);
  const DetectionResult without = detector.detect(cloud, cav.sensor_in_ground());
  EXPECT_GT(with_map.stats.static_points, 500U);  // ~64 columns x 15 rings, minus the car's shadow
  EXPECT_EQ(without.stats.static_points, 0U);
  ASSERT_EQ(with_map.detections.size(), 1U);
  EXPECT_EQ(with_map.detections[0].object_class, msg::ObjectClass::kCar);
  EXPECT_GE(geometry::bev_iou(with_map.detections[0].box, truth), 0.5);  // level: sensor = ground
  EXPECT_GT(without.detections.size(), 1U);                              // the wall became objects
}

TEST(LidarDetectorTest, SuppressionKeepsTheHigherScoreOfOverlappingBoxes) {
  const auto hyp = [](double x, double y, double length, float score) {
    ObjectHypothesis h;
    h.box = {x, y, 0.75, length, 2.0, 1.5, 0.0};
    h.score = score;
    return h;
  };
  // a covers x in [-2.3, 2.3]; b [1.3, 3.3] overlaps it by 1 m x 2 m = 50 % of b's
  // 2 x 2 footprint; c [3.1, 5.1] overlaps only b, which is gone; d overlaps nothing.
  const std::vector<ObjectHypothesis> in{hyp(4.1, 0.0, 2.0, 0.5F), hyp(0.0, 0.0, 4.6, 0.9F),
                                         hyp(2.3, 0.0, 2.0, 0.6F), hyp(20.0, 0.0, 4.0, 0.1F)};
  const auto out = suppress_overlaps(in, 0.2);
  ASSERT_EQ(out.size(), 3U);
  EXPECT_EQ(out[0].score, 0.9F);
  EXPECT_EQ(out[1].score, 0.5F);
  EXPECT_EQ(out[2].score, 0.1F);
  EXPECT_EQ(suppress_overlaps(in, 1.0).size(), 4U);  // off
}

TEST(LidarDetectorTest, SameInputSameOutput) {
  sim::LidarScene scene;
  scene.participants.push_back(test::participant_box(1, car_box(12.0, 4.0, 0.3)));
  scene.participants.push_back(test::participant_box(2, car_box(-15.0, -3.0, 2.0)));
  const AgentSensor rsu = test::roadside_sensor(0.0, 0.0, 0.0, 22);
  const PointCloud cloud = to_point_cloud(test::scan_of(scene, rsu));
  const LidarDetector detector{LidarDetectorConfig{}};
  const DetectionResult a = detector.detect(cloud, rsu.sensor_in_ground());
  const DetectionResult b = detector.detect(cloud, rsu.sensor_in_ground());
  EXPECT_EQ(a.detections, b.detections);
  EXPECT_EQ(a.detections.size(), 2U);
}

TEST(LidarDetectorTest, AdaptersCopyPointsInOrder) {
  io::Opv2vPointCloud dataset;
  dataset.points = {{1.0F, 2.0F, 3.0F, 0.5F}, {-4.0F, 5.0F, -6.0F, 0.25F}};
  EXPECT_EQ(to_point_cloud(dataset),
            (PointCloud{{1.0F, 2.0F, 3.0F, 0.5F}, {-4.0F, 5.0F, -6.0F, 0.25F}}));
  sim::LidarScan scan;
  scan.points.push_back({7.0F, 8.0F, 9.0F, 0.1F, 3, 4, sim::HitKind::kParticipant, 12});
  EXPECT_EQ(to_point_cloud(scan), (PointCloud{{7.0F, 8.0F, 9.0F, 0.1F}}));
}

TEST(LidarDetectorTest, CarrierFootprintIsCropped) {
  // Points on a 4.6 x 1.9 car body around a sensor at its centre (as in a real dataset).
  PointCloud body;
  for (float x = -2.2F; x <= 2.2F; x += 0.05F) {
    for (float z = -1.5F; z <= -0.5F; z += 0.1F) {
      body.push_back({x, 0.9F, z, 0.1F});
      body.push_back({x, -0.9F, z, 0.1F});
    }
  }
  LidarDetectorConfig config;
  config.min_range_m = 0.0;
  const msg::Pose3 roof{0.0, 0.0, 1.9, 0.0, 0.0, 0.0};
  EXPECT_FALSE(LidarDetector{config}.detect(body, roof).detections.empty());
  config.carrier_length_m = 4.8;
  config.carrier_width_m = 2.0;
  const DetectionResult r = LidarDetector{config}.detect(body, roof);
  EXPECT_TRUE(r.detections.empty());
  EXPECT_EQ(r.stats.carrier_points, body.size());
}

}  // namespace
}  // namespace cooperrisk::agents
