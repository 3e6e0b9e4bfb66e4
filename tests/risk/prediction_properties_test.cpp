// Properties every predictor keeps, checked on cv and map (created by the registry) over
// a random scene of 60 objects on the default crossroad: weights normalised, joint modes
// consistent, covariances positive definite, standing objects predicted standing,
// non-finite input rejected with a clear error (the rest still predicted), determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "cooperrisk/core/config.hpp"
#include "cooperrisk/prediction/registry.hpp"
#include "cooperrisk/sim/layout.hpp"

namespace cooperrisk::prediction {
namespace {

constexpr std::int64_t kStampNs = 100'000'000'000;
constexpr std::int64_t kHalfSecondNs = 500'000'000;

const sim::Layout& crossroad() {
  static const sim::Layout layout = *sim::build_layout(sim::LayoutConfig{}, 1).layout;
  return layout;
}

// An object at arc length s of `lane`, moving along it at `speed`, with a 2 s history
// that is its constant-velocity past (ego frame = world frame here).
msg::TrackedObject on_lane(std::uint32_t id, const map::Lane& lane, double s, double speed,
                           msg::ObjectClass c) {
  const map::Point2 p = lane.centre.point_at(s);
  const double h = lane.centre.heading_at(s);
  msg::TrackedObject o;
  o.track_id = id;
  o.object_class = c;
  const bool ped = c == msg::ObjectClass::kPedestrian;
  o.box = {p.x_m, p.y_m, 0.8, ped ? 0.6 : 4.6, ped ? 0.6 : 1.9, 1.6, h};
  o.vx_mps = speed * std::cos(h);
  o.vy_mps = speed * std::sin(h);
  for (int k = 4; k >= 0; --k) {
    const double t = -0.5 * k;
    o.history.push_back({kStampNs - k * kHalfSecondNs, p.x_m + o.vx_mps * t, p.y_m + o.vy_mps * t,
                         h, o.vx_mps, o.vy_mps});
  }
  return o;
}

std::vector<msg::TrackedObject> random_scene(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const auto& lanes = crossroad().graph.lanes();
  std::uniform_int_distribution<std::size_t> pick(0, lanes.size() - 1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<msg::TrackedObject> out;
  for (std::uint32_t id = 1; id <= 60; ++id) {
    const map::Lane& lane = lanes[pick(rng)];
    const double r = unit(rng);
    const auto c = r < 0.1   ? msg::ObjectClass::kPedestrian
                   : r < 0.2 ? msg::ObjectClass::kCyclist
                             : msg::ObjectClass::kCar;
    const double speed = unit(rng) < 0.2 ? 0.0 : 1.0 + 12.0 * unit(rng);
    out.push_back(on_lane(id, lane, unit(rng) * lane.centre.length_m(), speed, c));
  }
  return out;
}

PredictionInput input_of(const std::vector<msg::TrackedObject>& objects) {
  PredictionInput in;
  in.ego_id = "cav1";
  in.stamp_ns = kStampNs;
  in.objects = objects;
  in.lanes = &crossroad().graph;
  return in;
}

std::unique_ptr<Predictor> make(const std::string& name) {
  return make_predictor(name, config::parse_string("", "<defaults>"));
}

class PredictorProperties : public ::testing::TestWithParam<std::string> {};

TEST_P(PredictorProperties, WeightsSumToOneAndJointModesAgree) {
  const auto objects = random_scene(7);
  const PredictionResult r = make(GetParam())->predict(input_of(objects));
  ASSERT_TRUE(r.error.empty()) << r.error;
  ASSERT_EQ(r.set.objects.size(), objects.size());
  EXPECT_EQ(r.set.predictor, GetParam());
  for (const msg::ObjectPrediction& o : r.set.objects) {
    ASSERT_FALSE(o.modes.empty());
    EXPECT_LE(o.modes.size(), 6U);
    double sum = 0.0;
    for (const msg::PredictedMode& m : o.modes) {
      EXPECT_GT(m.weight, 0.0);
      sum += m.weight;
    }
    EXPECT_NEAR(sum, 1.0, 1e-9) << "object " << o.track_id;
  }
  if (!r.set.joint_modes) return;
  const auto& first = r.set.objects.front().modes;
  for (const msg::ObjectPrediction& o : r.set.objects) {
    ASSERT_EQ(o.modes.size(), first.size());
    for (std::size_t j = 0; j < first.size(); ++j)
      EXPECT_DOUBLE_EQ(o.modes[j].weight, first[j].weight);
  }
}

TEST_P(PredictorProperties, CovariancesArePositiveDefiniteAndStepsComplete) {
  auto objects = random_scene(8);
  objects[3].covariance = {0.3,  0.05, 0.01, 0, 0.05, 0.2,  0, 0.01,
                           0.01, 0,    0.5,  0, 0,    0.01, 0, 0.4};
  const PredictionResult r = make(GetParam())->predict(input_of(objects));
  for (const msg::ObjectPrediction& o : r.set.objects) {
    for (const msg::PredictedMode& m : o.modes) {
      ASSERT_EQ(m.steps.size(), static_cast<std::size_t>(kFutureSteps));
      for (int k = 0; k < kFutureSteps; ++k) {
        const msg::PredictedStep& s = m.steps[static_cast<std::size_t>(k)];
        EXPECT_NEAR(s.t_s, 0.5 * (k + 1), 1e-12);
        EXPECT_GT(s.sigma_x_m, 0.0);
        EXPECT_GT(s.sigma_y_m, 0.0);
        EXPECT_LT(std::abs(s.rho), 1.0);
        EXPECT_TRUE(std::isfinite(s.x_m) && std::isfinite(s.y_m) && std::isfinite(s.heading_rad));
        EXPECT_GE(s.speed_mps, 0.0);
        if (k > 0) {  // uncertainty never shrinks with the horizon
          const msg::PredictedStep& p = m.steps[static_cast<std::size_t>(k - 1)];
          EXPECT_GE(s.sigma_x_m * s.sigma_x_m + s.sigma_y_m * s.sigma_y_m,
                    p.sigma_x_m * p.sigma_x_m + p.sigma_y_m * p.sigma_y_m - 1e-12);
        }
      }
    }
  }
}

TEST_P(PredictorProperties, StandingObjectIsPredictedStandingInEveryMode) {
  const auto& lane = *crossroad().graph.lane(7);  // south approach, at its stop line
  for (const auto c :
       {msg::ObjectClass::kCar, msg::ObjectClass::kCyclist, msg::ObjectClass::kPedestrian}) {
    const std::vector<msg::TrackedObject> objects = {
        on_lane(5, lane, *lane.stop_line_s_m - 2.5, 0.0, c)};
    const PredictionResult r = make(GetParam())->predict(input_of(objects));
    ASSERT_EQ(r.set.objects.size(), 1U);
    for (const msg::PredictedMode& m : r.set.objects[0].modes) {
      for (const msg::PredictedStep& s : m.steps) {
        EXPECT_NEAR(s.x_m, objects[0].box.x_m, 1e-9);
        EXPECT_NEAR(s.y_m, objects[0].box.y_m, 1e-9);
        EXPECT_EQ(s.speed_mps, 0.0);
      }
    }
  }
}

TEST_P(PredictorProperties, NonFiniteInputIsReportedAndTheOthersArePredicted) {
  auto objects = random_scene(9);
  objects[2].history[3].x_m = std::numeric_limits<double>::quiet_NaN();
  objects[5].box.yaw_rad = std::numeric_limits<double>::infinity();
  objects[8].vy_mps = std::numeric_limits<double>::quiet_NaN();
  const PredictionResult r = make(GetParam())->predict(input_of(objects));
  EXPECT_NE(r.error.find("object 3: history[3].x_m = nan, expected a finite number"),
            std::string::npos)
      << r.error;
  EXPECT_NE(r.error.find("object 6: box.yaw_rad = inf"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("object 9: vy_mps = nan"), std::string::npos) << r.error;
  ASSERT_EQ(r.set.objects.size(), objects.size() - 3);
  for (const msg::ObjectPrediction& o : r.set.objects) {
    EXPECT_NE(o.track_id, 3U);
    EXPECT_NE(o.track_id, 6U);
    EXPECT_NE(o.track_id, 9U);
  }
}

TEST_P(PredictorProperties, SameInputSameOutput) {
  const auto objects = random_scene(10);
  const PredictionResult a = make(GetParam())->predict(input_of(objects));
  auto predictor = make(GetParam());
  const PredictionResult b = predictor->predict(input_of(objects));
  const PredictionResult c = predictor->predict(input_of(objects));
  EXPECT_EQ(a.set, b.set);
  EXPECT_EQ(b.set, c.set);
}

TEST_P(PredictorProperties, WithoutAMapEveryObjectMovesFreely) {
  const auto objects = random_scene(11);
  PredictionInput in = input_of(objects);
  in.lanes = nullptr;
  const PredictionResult r = make(GetParam())->predict(in);
  ASSERT_EQ(r.set.objects.size(), objects.size());
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const msg::PredictedStep& last = r.set.objects[i].modes.front().steps.back();
    const bool standing = std::hypot(objects[i].vx_mps, objects[i].vy_mps) < 0.3;
    EXPECT_NEAR(last.x_m, objects[i].box.x_m + (standing ? 0.0 : objects[i].vx_mps * 3.0), 1e-9);
    EXPECT_NEAR(last.y_m, objects[i].box.y_m + (standing ? 0.0 : objects[i].vy_mps * 3.0), 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(Registered, PredictorProperties, ::testing::Values("cv", "map"),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

}  // namespace
}  // namespace cooperrisk::prediction
