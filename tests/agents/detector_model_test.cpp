#include "cooperrisk/agents/detector_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include "cooperrisk/agents/detector_model_config.hpp"
#include "cooperrisk/core/config.hpp"
#include "cooperrisk/sim/lidar.hpp"

namespace cooperrisk::agents {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// A car centred `range_m` from the sensor at azimuth `azimuth_rad`, on the ground
// 1.9 m below a roof sensor.
VisibleObject car_at(double range_m, double azimuth_rad, std::uint32_t points,
                     bool occluded = false) {
  VisibleObject o;
  o.object_class = msg::ObjectClass::kCar;
  o.box = {
      range_m * std::cos(azimuth_rad), range_m * std::sin(azimuth_rad), -1.15, 4.5, 1.8, 1.5, 0.3};
  o.points_on_target = points;
  o.occluded = occluded;
  return o;
}

// `count` cars at `range_m`, spread over the azimuth.
std::vector<VisibleObject> ring_of_cars(std::size_t count, double range_m, std::uint32_t points,
                                        bool occluded = false) {
  std::vector<VisibleObject> v;
  for (std::size_t i = 0; i < count; ++i) {
    v.push_back(car_at(range_m, 2.0 * kPi * static_cast<double>(i) / static_cast<double>(count),
                       points, occluded));
  }
  return v;
}

// The mechanics tests use this fixed config, not the calibrated defaults (which move
// when the calibration is redone): the first-guess values of the model's design, with
// every term of every formula non-zero.
DetectorModelConfig reference_config() {
  DetectorModelConfig c;
  c.detection = {3, 8.0, 3.0, 0.01, 0.5, 0.98, false};
  c.box.center_base_m = 0.05;
  c.box.center_per_m = 0.003;
  c.box.center_sparsity_m = 0.5;
  c.box.vertical_ratio = 0.5;
  c.box.occluded_factor = 1.5;
  c.box.heading_base_deg = 2.0;
  c.box.heading_sparsity_deg = 15.0;
  c.box.heading_flip_probability = 0.03;
  c.box.size_base_rel = 0.03;
  c.box.size_sparsity_rel = 0.3;
  c.class_confusion_probability = 0.02;
  c.score = {15.0, 1.5, 0.2, 0.95, 0.05};
  FalsePositiveConfig& f = c.false_positives;
  f.rate_per_frame = 0.3;
  f.min_range_m = 3.0;
  f.max_range_m = 50.0;
  f.car = {0.5, 4.5, 1.8, 1.5};
  f.pedestrian = {0.3, 0.6, 0.6, 1.7};
  f.cyclist = {0.2, 1.8, 0.6, 1.6};
  f.size_rel_stddev = 0.15;
  f.score_mean = 0.3;
  f.score_stddev = 0.1;
  return c;
}

DetectorModelConfig no_false_positives() {
  DetectorModelConfig c = reference_config();
  c.false_positives.rate_per_frame = 0.0;
  return c;
}

struct Moments {
  double mean = 0.0;
  double stddev = 0.0;
};
Moments moments(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x;
  const double mean = sum / static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - mean) * (x - mean);
  return {mean, std::sqrt(ss / static_cast<double>(v.size() - 1))};
}

// 4 standard errors: deterministic with the fixed seeds, and valid for any seed with
// probability > 0.9999.
double stddev_tolerance(double sigma, std::size_t n) {
  return 4.0 * sigma / std::sqrt(2.0 * static_cast<double>(n));
}

TEST(DetectorModelTest, ZeroNoiseConfigReproducesGroundTruthExactly) {
  DetectorErrorModel model(DetectorModelConfig::perfect());
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> pos(-60.0, 60.0);
  std::vector<VisibleObject> truth;
  for (std::uint32_t i = 0; i < 60; ++i) {
    VisibleObject o;
    o.object_class = static_cast<msg::ObjectClass>(i % msg::kObjectClassCount);
    o.box = {pos(rng), pos(rng), -1.0, 0.05 + 0.1 * i, 1.7, 1.4, 0.05 * i - 1.5};
    o.points_on_target = i % 7 == 0 ? 0 : i * 13;  // pointless objects too: an oracle
    o.occluded = i % 3 == 0;
    truth.push_back(o);
  }
  for (int frame = 0; frame < 3; ++frame) {
    ModelDetections out;
    model.detect(truth, out);
    ASSERT_EQ(out.detections.size(), truth.size());
    for (std::size_t i = 0; i < truth.size(); ++i) {
      EXPECT_EQ(out.truth_index[i], static_cast<std::int64_t>(i));
      EXPECT_EQ(out.detections[i].box, truth[i].box);
      EXPECT_EQ(out.detections[i].object_class, truth[i].object_class);
      EXPECT_EQ(out.detections[i].score, 1.0F);
      EXPECT_FALSE(out.detections[i].has_velocity);
    }
  }
  EXPECT_EQ(model.counters().false_positives, 0U);
  EXPECT_EQ(model.counters().objects_detected, 3 * truth.size());
}

TEST(DetectorModelTest, DetectionRateFollowsTheConfiguredCurve) {
  DetectorErrorModel model(no_false_positives());
  const DetectionProbabilityConfig& curve = model.config().detection;
  constexpr std::size_t kN = 3000;
  for (const auto& [points, occluded] :
       {std::pair{2U, false}, std::pair{3U, false}, std::pair{5U, false}, std::pair{8U, false},
        std::pair{16U, false}, std::pair{32U, false}, std::pair{200U, false},
        std::pair{16U, true}}) {
    const double range_m = 30.0;
    const std::vector<VisibleObject> truth = ring_of_cars(kN, range_m, points, occluded);
    ModelDetections out;
    model.detect(truth, out);
    const double p = detection_probability(curve, points, range_m, occluded);
    const double rate = static_cast<double>(out.detections.size()) / kN;
    EXPECT_NEAR(rate, p, 4.0 * std::sqrt(p * (1.0 - p) / kN) + 1e-12)
        << points << " points, occluded " << occluded;
  }
  // The curve itself: zero below min_points, 1/2 * max at n50 (range and occlusion
  // aside), rising with points, falling with range and occlusion.
  EXPECT_EQ(detection_probability(curve, 2, 0.0, false), 0.0);
  EXPECT_NEAR(detection_probability(curve, 8, 0.0, false), 0.5 * curve.max_probability, 1e-12);
  EXPECT_LT(detection_probability(curve, 8, 0.0, false),
            detection_probability(curve, 16, 0.0, false));
  EXPECT_LT(detection_probability(curve, 16, 60.0, false),
            detection_probability(curve, 16, 10.0, false));
  EXPECT_LT(detection_probability(curve, 16, 10.0, true),
            detection_probability(curve, 16, 10.0, false));
}

TEST(DetectorModelTest, BoxNoiseAtAGivenRangeHasTheConfiguredSigma) {
  DetectorModelConfig c = no_false_positives();
  c.detection.detect_all = true;
  c.box.heading_flip_probability = 0.0;
  DetectorErrorModel model(c);
  constexpr std::size_t kN = 4000;
  for (const auto& [range_m, points] : {std::pair{40.0, 50U}, std::pair{10.0, 400U}}) {
    const std::vector<VisibleObject> truth = ring_of_cars(kN, range_m, points);
    ModelDetections out;
    model.detect(truth, out);
    ASSERT_EQ(out.detections.size(), kN);
    std::vector<double> dx, dy, dz, dyaw, dlength;
    for (std::size_t i = 0; i < kN; ++i) {
      const msg::Box3& d = out.detections[i].box;
      const msg::Box3& t = truth[i].box;
      dx.push_back(d.x_m - t.x_m);
      dy.push_back(d.y_m - t.y_m);
      dz.push_back(d.z_m - t.z_m);
      dyaw.push_back(std::remainder(d.yaw_rad - t.yaw_rad, 2.0 * kPi));
      dlength.push_back(d.length_m / t.length_m - 1.0);
    }
    const double s_xy = center_stddev_m(c.box, points, range_m, false);
    const double s_yaw = heading_stddev_rad(c.box, points, false);
    const double s_size = size_rel_stddev(c.box, points, false);
    for (const auto& [values, sigma] :
         {std::pair{&dx, s_xy}, std::pair{&dy, s_xy}, std::pair{&dz, c.box.vertical_ratio * s_xy},
          std::pair{&dyaw, s_yaw}, std::pair{&dlength, s_size}}) {
      const Moments m = moments(*values);
      EXPECT_NEAR(m.mean, 0.0, 4.0 * sigma / std::sqrt(static_cast<double>(kN)));
      EXPECT_NEAR(m.stddev, sigma, stddev_tolerance(sigma, kN)) << "range " << range_m;
    }
  }
  // Hand-computed at the reference: sqrt(0.05^2 + (0.003 * 40)^2 + (0.5 / sqrt(50))^2).
  const BoxNoiseConfig ref = reference_config().box;
  EXPECT_NEAR(center_stddev_m(ref, 50, 40.0, false), std::sqrt(0.0219), 1e-12);
  EXPECT_NEAR(center_stddev_m(ref, 50, 40.0, true), 1.5 * std::sqrt(0.0219), 1e-12);
  EXPECT_LT(center_stddev_m(ref, 50, 10.0, false),
            center_stddev_m(ref, 50, 60.0, false));
  EXPECT_LT(center_stddev_m(ref, 400, 40.0, false),
            center_stddev_m(ref, 20, 40.0, false));
}

TEST(DetectorModelTest, HeadingFlipsAtTheConfiguredRate) {
  DetectorModelConfig c = no_false_positives();
  c.detection.detect_all = true;
  c.box.heading_flip_probability = 0.1;
  DetectorErrorModel model(c);
  constexpr std::size_t kN = 4000;
  const std::vector<VisibleObject> truth = ring_of_cars(kN, 20.0, 500);
  ModelDetections out;
  model.detect(truth, out);
  std::size_t flips = 0;
  for (std::size_t i = 0; i < kN; ++i) {
    const double d =
        std::remainder(out.detections[i].box.yaw_rad - truth[i].box.yaw_rad, 2.0 * kPi);
    flips += std::abs(d) > kPi / 2.0 ? 1 : 0;  // heading sigma here is ~2 deg
  }
  EXPECT_NEAR(static_cast<double>(flips) / kN, 0.1, 4.0 * std::sqrt(0.1 * 0.9 / kN));
}

TEST(DetectorModelTest, FalsePositiveRateAndPlacementMatchTheConfig) {
  DetectorModelConfig c = reference_config();
  c.false_positives.rate_per_frame = 0.8;
  DetectorErrorModel model(c);
  const FalsePositiveConfig& f = c.false_positives;
  constexpr std::size_t kFrames = 5000;
  std::vector<double> counts;
  std::vector<double> range_sq;
  std::size_t cars = 0;
  std::size_t pedestrians = 0;
  ModelDetections out;
  for (std::size_t frame = 0; frame < kFrames; ++frame) {
    model.detect({}, out);
    counts.push_back(static_cast<double>(out.detections.size()));
    for (std::size_t i = 0; i < out.detections.size(); ++i) {
      EXPECT_EQ(out.truth_index[i], -1);
      const msg::Detection& d = out.detections[i];
      const double r = std::hypot(d.box.x_m, d.box.y_m);
      EXPECT_GE(r, f.min_range_m - 1e-9);
      EXPECT_LE(r, f.max_range_m + 1e-9);
      range_sq.push_back(r * r);
      EXPECT_NEAR(d.box.z_m - 0.5 * d.box.height_m, -f.sensor_height_m, 1e-9);  // on the ground
      EXPECT_GT(d.box.length_m, 0.0);
      EXPECT_GE(d.score, 0.0F);
      EXPECT_LE(d.score, 1.0F);
      cars += d.object_class == msg::ObjectClass::kCar ? 1 : 0;
      pedestrians += d.object_class == msg::ObjectClass::kPedestrian ? 1 : 0;
      const bool plausible = d.object_class == msg::ObjectClass::kCar ||
                             d.object_class == msg::ObjectClass::kPedestrian ||
                             d.object_class == msg::ObjectClass::kCyclist;
      EXPECT_TRUE(plausible);
    }
  }
  const double lambda = f.rate_per_frame;
  const Moments m = moments(counts);
  EXPECT_NEAR(m.mean, lambda, 4.0 * std::sqrt(lambda / kFrames));
  // Poisson: variance = mean. Var of the sample variance ~ (lambda + 2 lambda^2) / N.
  EXPECT_NEAR(m.stddev * m.stddev, lambda,
              4.0 * std::sqrt((lambda + 2 * lambda * lambda) / kFrames));
  // Area-uniform in the ring: r^2 uniform in [r0^2, r1^2].
  const std::size_t n = range_sq.size();
  const double r0 = f.min_range_m * f.min_range_m;
  const double r1 = f.max_range_m * f.max_range_m;
  EXPECT_NEAR(moments(range_sq).mean, 0.5 * (r0 + r1),
              4.0 * (r1 - r0) / std::sqrt(12.0 * static_cast<double>(n)));
  // Shape shares follow the weights (0.5 car, 0.3 pedestrian, 0.2 cyclist).
  const double nd = static_cast<double>(n);
  EXPECT_NEAR(static_cast<double>(cars) / nd, 0.5, 4.0 * std::sqrt(0.25 / nd));
  EXPECT_NEAR(static_cast<double>(pedestrians) / nd, 0.3, 4.0 * std::sqrt(0.21 / nd));
  EXPECT_EQ(model.counters().false_positives, n);
}

TEST(DetectorModelTest, TiltedRoadsideSensorStillPutsFalsePositivesOnTheGround) {
  DetectorModelConfig c = reference_config();
  c.false_positives.rate_per_frame = 5.0;
  c.false_positives.sensor_height_m = 5.0;
  c.false_positives.sensor_pitch_deg = 6.0;
  c.false_positives.sensor_roll_deg = -2.0;
  DetectorErrorModel model(c);
  const double cp = std::cos(6.0 * kDeg);
  const double sp = std::sin(6.0 * kDeg);
  const double cr = std::cos(-2.0 * kDeg);
  const double sr = std::sin(-2.0 * kDeg);
  std::size_t checked = 0;
  for (int frame = 0; frame < 50; ++frame) {
    for (const msg::Detection& d : model.detect({})) {
      // ground <- sensor: p = Ry(pitch) Rx(roll) p_s + (0, 0, h).
      const double y1 = cr * d.box.y_m - sr * d.box.z_m;
      const double z1 = sr * d.box.y_m + cr * d.box.z_m;
      const double gz = -sp * d.box.x_m + cp * z1 + 5.0;
      EXPECT_NEAR(gz, 0.5 * d.box.height_m, 1e-9);
      const double gx = cp * d.box.x_m + sp * z1;
      const double r = std::hypot(gx, y1);
      EXPECT_GE(r, c.false_positives.min_range_m - 1e-9);
      EXPECT_LE(r, c.false_positives.max_range_m + 1e-9);
      ++checked;
    }
  }
  EXPECT_GT(checked, 150U);
}

TEST(DetectorModelTest, ClassConfusionPicksASimilarClassAtTheConfiguredRate) {
  DetectorModelConfig c = no_false_positives();
  c.detection.detect_all = true;
  c.class_confusion_probability = 0.1;
  DetectorErrorModel model(c);
  constexpr std::size_t kN = 4000;
  std::vector<VisibleObject> truth = ring_of_cars(kN, 20.0, 300);
  for (std::size_t i = 0; i < kN; i += 2) truth[i].object_class = msg::ObjectClass::kCyclist;
  ModelDetections out;
  model.detect(truth, out);
  std::size_t wrong = 0;
  std::size_t to_pedestrian = 0;
  std::size_t cyclists_wrong = 0;
  for (std::size_t i = 0; i < kN; ++i) {
    const msg::ObjectClass t = truth[i].object_class;
    const msg::ObjectClass d = out.detections[i].object_class;
    if (d == t) continue;
    ++wrong;
    if (t == msg::ObjectClass::kCar) {
      EXPECT_EQ(d, msg::ObjectClass::kTruck);
    } else {
      ++cyclists_wrong;
      EXPECT_TRUE(d == msg::ObjectClass::kPedestrian || d == msg::ObjectClass::kMotorcycle);
      to_pedestrian += d == msg::ObjectClass::kPedestrian ? 1 : 0;
    }
  }
  EXPECT_NEAR(static_cast<double>(wrong) / kN, 0.1, 4.0 * std::sqrt(0.1 * 0.9 / kN));
  EXPECT_NEAR(static_cast<double>(to_pedestrian) / static_cast<double>(cyclists_wrong), 0.5,
              4.0 * std::sqrt(0.25 / static_cast<double>(cyclists_wrong)));
  EXPECT_EQ(model.counters().class_confusions, wrong);
  EXPECT_EQ(confused_class(msg::ObjectClass::kUnknown, 0.3), msg::ObjectClass::kUnknown);
}

TEST(DetectorModelTest, ScoreRisesWithPointsOnTarget) {
  DetectorModelConfig c = no_false_positives();
  c.detection.detect_all = true;
  DetectorErrorModel model(c);
  constexpr std::size_t kN = 2000;
  double previous = 0.0;
  for (std::uint32_t points : {3U, 15U, 60U, 1000U}) {
    std::vector<double> scores;
    for (const msg::Detection& d : model.detect(ring_of_cars(kN, 20.0, points))) {
      scores.push_back(d.score);
    }
    const Moments m = moments(scores);
    // Clamping at 0 and 1 is negligible: the mean is >= 0.22 from both ends, 4 sigma.
    EXPECT_NEAR(m.mean, mean_score(c.score, points), 4.0 * 0.05 / std::sqrt(double{kN}));
    EXPECT_GT(m.mean, previous);
    previous = m.mean;
  }
  EXPECT_NEAR(mean_score(c.score, 15), 0.5 * (c.score.min + c.score.max), 1e-12);
}

TEST(DetectorModelTest, SameSeedGivesTheSameFramesAndFalsePositivesDoNotShiftTrueDetections) {
  DetectorModelConfig a;
  a.false_positives.rate_per_frame = 2.0;
  DetectorModelConfig b = a;
  b.false_positives.rate_per_frame = 0.0;
  DetectorErrorModel m1(a);
  DetectorErrorModel m2(a);
  DetectorErrorModel m3(b);
  const std::vector<VisibleObject> truth = ring_of_cars(30, 25.0, 20);
  for (int frame = 0; frame < 20; ++frame) {
    ModelDetections o1;
    ModelDetections o2;
    ModelDetections o3;
    m1.detect(truth, o1);
    m2.detect(truth, o2);
    m3.detect(truth, o3);
    EXPECT_EQ(o1.detections, o2.detections);
    // Without the false positives the true detections are exactly the same.
    std::vector<msg::Detection> true_only;
    for (std::size_t i = 0; i < o1.detections.size(); ++i) {
      if (o1.truth_index[i] >= 0) true_only.push_back(o1.detections[i]);
    }
    EXPECT_EQ(true_only, o3.detections);
  }
  DetectorModelConfig other = a;
  other.seed = 2;
  DetectorErrorModel m4(other);
  DetectorErrorModel m5(a);
  EXPECT_NE(m4.detect(truth), m5.detect(truth));
}

TEST(DetectorModelTest, BadObjectsAreSkippedCountedAndDrawNothing) {
  DetectorErrorModel model(no_false_positives());
  DetectorErrorModel reference(no_false_positives());
  std::vector<VisibleObject> truth = ring_of_cars(5, 15.0, 300);
  std::vector<VisibleObject> with_bad = truth;
  VisibleObject nan_box = car_at(10.0, 0.0, 100);
  nan_box.box.y_m = std::numeric_limits<double>::quiet_NaN();
  VisibleObject negative = car_at(10.0, 0.0, 100);
  negative.box.width_m = -1.0;
  VisibleObject bad_class = car_at(10.0, 0.0, 100);
  bad_class.object_class = static_cast<msg::ObjectClass>(42);
  with_bad.insert(with_bad.begin() + 1, nan_box);
  with_bad.insert(with_bad.begin() + 3, negative);
  with_bad.push_back(bad_class);

  ModelDetections out;
  std::string error;
  model.detect(with_bad, out, &error);
  EXPECT_EQ(error,
            "detector model: object 1: box.y_m = nan, expected a finite number; "
            "object skipped");
  EXPECT_EQ(model.counters().objects_rejected, 3U);
  EXPECT_EQ(model.counters().objects, 5U);
  ModelDetections expected;
  reference.detect(truth, expected);
  EXPECT_EQ(out.detections, expected.detections);

  model.detect(truth, out, &error);
  EXPECT_EQ(error, "");
}

TEST(DetectorModelConfigTest, ValidateNamesTheKeyAndYamlLoads) {
  EXPECT_EQ(validate(DetectorModelConfig{}), std::nullopt);
  EXPECT_EQ(validate(DetectorModelConfig::roadside()), std::nullopt);
  // The roadside preset puts its false positives on the ground under the 5 m, 6 deg
  // mast of sim::roadside_lidar_config().
  EXPECT_EQ(DetectorModelConfig::roadside().false_positives.sensor_height_m, 5.0);
  EXPECT_EQ(DetectorModelConfig::roadside().false_positives.sensor_pitch_deg, 6.0);
  EXPECT_EQ(validate(DetectorModelConfig::perfect()), std::nullopt);
  DetectorModelConfig c;
  c.box.occluded_factor = 0.5;
  EXPECT_EQ(validate(c).value_or(""),
            "detector_model.box.occluded_factor = 0.5, expected finite and >= 1");
  EXPECT_THROW(DetectorErrorModel{c}, std::invalid_argument);
  c = DetectorModelConfig{};
  c.false_positives.max_range_m = 2.0;
  EXPECT_NE(validate(c).value_or("").find("false_positives.max_range_m"), std::string::npos);
  c = DetectorModelConfig{};
  c.score.max = 0.05;  // below score.min
  EXPECT_NE(validate(c).value_or("").find("score.max"), std::string::npos);
  c = DetectorModelConfig{};
  c.false_positives.pedestrian.height_m = 0.0;
  EXPECT_NE(validate(c).value_or("").find("false_positives.pedestrian.height_m"),
            std::string::npos);

  const DetectorModelConfig y = config::load_string<DetectorModelConfig>(
      "detection: {points_at_half: 12, detect_all: false}\n"
      "box: {center_per_m: 0.01}\n"
      "false_positives: {rate_per_frame: 1.5, sensor_height_m: 5.0, cyclist: {weight: 0}}\n",
      "model.yaml");
  EXPECT_DOUBLE_EQ(y.detection.points_at_half, 12.0);
  EXPECT_DOUBLE_EQ(y.box.center_per_m, 0.01);
  EXPECT_DOUBLE_EQ(y.false_positives.cyclist.weight, 0.0);
  EXPECT_DOUBLE_EQ(y.false_positives.cyclist.length_m, 1.8);  // default kept
  EXPECT_EQ(validate(y), std::nullopt);
}

TEST(DetectorModelTest, TakesPointsOnTargetFromTheSimulatedLidar) {
  // A car 15 m ahead of a roof LiDAR and a pedestrian 70 m away behind it: the scan's
  // participant_points feed the model; the near car is seen by ~hundreds of rays.
  sim::LidarConfig lidar_config;
  lidar_config.range_noise_stddev_m = 0.0;
  lidar_config.dropout_probability = 0.0;
  const sim::LidarSimulator lidar(lidar_config);
  sim::LidarScene scene;
  scene.participants.push_back({1, 15.0, 0.0, 0.75, 4.5, 1.8, 1.5, 0.0});
  scene.participants.push_back({2, -70.0, 3.0, 0.9, 0.6, 0.6, 1.8, 0.0});
  const sim::Rigid3 world_from_sensor = sim::sensor_in_world({}, lidar_config.mount);
  std::mt19937_64 rng(lidar_config.seed);
  const sim::LidarScan scan = lidar.scan(scene, world_from_sensor, rng);

  std::vector<VisibleObject> truth;
  for (std::size_t i = 0; i < scene.participants.size(); ++i) {
    const sim::ParticipantBox& p = scene.participants[i];
    const sim::Vec3 c = world_from_sensor.apply_inverse({p.x_m, p.y_m, p.z_m});
    VisibleObject o;
    o.object_class = i == 0 ? msg::ObjectClass::kCar : msg::ObjectClass::kPedestrian;
    o.box = {c.x, c.y, c.z, p.length_m, p.width_m, p.height_m, p.yaw_rad};
    o.points_on_target = scan.participant_points[i];
    truth.push_back(o);
  }
  EXPECT_GT(truth[0].points_on_target, 100U);
  EXPECT_LT(truth[1].points_on_target, truth[0].points_on_target / 10);
  const DetectionProbabilityConfig curve;
  EXPECT_GT(detection_probability(curve, truth[0].points_on_target, 15.0, false), 0.95);

  DetectorModelConfig c = no_false_positives();
  c.detection.detect_all = true;  // the curve is tested above; here: the box errors
  DetectorErrorModel model(c);
  ModelDetections out;
  model.detect(truth, out);
  ASSERT_EQ(out.detections.size(), 2U);
  const double sigma = center_stddev_m(c.box, truth[0].points_on_target, 15.0, false);
  EXPECT_NEAR(out.detections[0].box.x_m, 15.0, 5.0 * sigma);
  EXPECT_NEAR(out.detections[0].box.z_m, 0.75 - 1.9, 5.0 * c.box.vertical_ratio * sigma);
}

}  // namespace
}  // namespace cooperrisk::agents
