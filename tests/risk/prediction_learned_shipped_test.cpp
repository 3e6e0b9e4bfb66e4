// The shipped learned predictors (deploy/models weights, default settings) through the
// registry: the PredictionSet contract (weights, joint modes, complete steps, valid
// covariances), bad input reported, determinism, and a sanity check of what they
// learned: a car cruising straight is forecast near its constant-velocity path.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "cooperrisk/core/config.hpp"
#include "cooperrisk/prediction/learned_lstm.hpp"
#include "cooperrisk/prediction/registry.hpp"

namespace cooperrisk::prediction {
namespace {

msg::TrackedObject cruising(std::uint32_t id, msg::ObjectClass c, double x, double y,
                            double heading, double speed) {
  msg::TrackedObject o;
  o.track_id = id;
  o.object_class = c;
  const bool ped = c == msg::ObjectClass::kPedestrian;
  o.box = {x, y, 0.8, ped ? 0.6 : 4.5, ped ? 0.6 : 1.9, 1.6, heading};
  o.vx_mps = speed * std::cos(heading);
  o.vy_mps = speed * std::sin(heading);
  for (int k = 4; k >= 0; --k) {
    o.history.push_back({100'000'000'000 - k * 500'000'000LL, x - o.vx_mps * 0.5 * k,
                         y - o.vy_mps * 0.5 * k, heading, o.vx_mps, o.vy_mps});
  }
  return o;
}

std::vector<msg::TrackedObject> scene() {
  return {cruising(1, msg::ObjectClass::kCar, 0.0, 0.0, 0.0, 10.0),
          cruising(2, msg::ObjectClass::kCar, 30.0, 3.5, 3.14159, 8.0),
          cruising(3, msg::ObjectClass::kPedestrian, 12.0, 8.0, -1.5708, 1.3),
          cruising(4, msg::ObjectClass::kCyclist, -15.0, -6.0, 0.5, 4.0),
          cruising(5, msg::ObjectClass::kCar, -40.0, 20.0, 1.2, 0.0)};
}

// A shipped weights file: the registered predictor with its default weights, or with
// another shipped file (`settings`).
struct Shipped {
  const char* label;
  const char* predictor;
  std::string settings;
};

PredictionResult predict(const Shipped& s, const std::vector<msg::TrackedObject>& objects) {
  const auto p = make_predictor(s.predictor, config::parse_string(s.settings, "<settings>"));
  return p->predict({"cav1", 100'000'000'000, {}, objects, nullptr});
}

class ShippedLearned : public ::testing::TestWithParam<Shipped> {};

TEST_P(ShippedLearned, KeepsThePredictionSetContract) {
  const auto objects = scene();
  const PredictionResult r = predict(GetParam(), objects);
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_EQ(r.set.predictor, GetParam().predictor);
  ASSERT_EQ(r.set.objects.size(), objects.size());
  for (const auto& o : r.set.objects) {
    ASSERT_FALSE(o.modes.empty());
    ASSERT_LE(o.modes.size(), 6U);
    double sum = 0.0;
    for (std::size_t j = 0; j < o.modes.size(); ++j) {
      const auto& m = o.modes[j];
      EXPECT_GT(m.weight, 0.0);
      sum += m.weight;
      if (r.set.joint_modes) {
        EXPECT_DOUBLE_EQ(m.weight, r.set.objects[0].modes[j].weight);
      }
      ASSERT_EQ(m.steps.size(), static_cast<std::size_t>(kFutureSteps));
      for (int k = 0; k < kFutureSteps; ++k) {
        const auto& s = m.steps[static_cast<std::size_t>(k)];
        EXPECT_NEAR(s.t_s, 0.5 * (k + 1), 1e-12);
        EXPECT_GT(s.sigma_x_m, 0.0);
        EXPECT_GT(s.sigma_y_m, 0.0);
        EXPECT_LT(std::abs(s.rho), 1.0);
        EXPECT_TRUE(std::isfinite(s.x_m) && std::isfinite(s.y_m) && std::isfinite(s.heading_rad));
        EXPECT_GE(s.speed_mps, 0.0);
      }
    }
    EXPECT_NEAR(sum, 1.0, 1e-6) << "object " << o.track_id;
  }
}

TEST_P(ShippedLearned, ReportsBadInputAndIsDeterministic) {
  auto objects = scene();
  objects[1].history[2].x_m = std::numeric_limits<double>::quiet_NaN();
  const PredictionResult a = predict(GetParam(), objects);
  EXPECT_NE(a.error.find("object 2: history[2].x_m = nan"), std::string::npos) << a.error;
  ASSERT_EQ(a.set.objects.size(), objects.size() - 1);
  EXPECT_EQ(a.set, predict(GetParam(), objects).set);
}

TEST_P(ShippedLearned, ACruisingCarStaysNearItsConstantVelocityPath) {
  const PredictionResult r = predict(GetParam(), scene());
  const auto& car = r.set.objects[0];  // (0, 0) heading +x at 10 m/s
  double best = std::numeric_limits<double>::infinity();
  for (const auto& m : car.modes) {
    const auto& last = m.steps.back();
    best = std::min(best, std::hypot(last.x_m - 30.0, last.y_m));
  }
  EXPECT_LT(best, 3.0);  // cv's end point is 30 m ahead; a junction may slow it down
}

// Multi-modal models must not collapse their modes (weight decay once zeroed the
// intention embedding and left six copies of one trajectory): some object's mode end
// points spread over more than a metre.
TEST_P(ShippedLearned, MultiModalModelsKeepDistinctModes) {
  const PredictionResult r = predict(GetParam(), scene());
  double widest = 0.0;
  for (const auto& o : r.set.objects) {
    for (const auto& a : o.modes) {
      for (const auto& b : o.modes) {
        widest = std::max(widest, std::hypot(a.steps.back().x_m - b.steps.back().x_m,
                                             a.steps.back().y_m - b.steps.back().y_m));
      }
    }
  }
  if (r.set.objects[0].modes.size() > 1) {
    EXPECT_GT(widest, 1.0) << GetParam().label;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Registered, ShippedLearned,
    ::testing::Values(Shipped{"lstm", "lstm", ""}, Shipped{"cooperrisk", "cooperrisk", ""},
                      Shipped{"cooperrisk_marginal", "cooperrisk_marginal", ""},
                      // The joint model trained with the paper's loss alone (docs/models.md).
                      Shipped{"cooperrisk_paper_loss", "cooperrisk",
                              std::string("weights_file: ") + kModelDir +
                                  "/cooperrisk_paper_loss.safetensors"}),
    [](const ::testing::TestParamInfo<Shipped>& p) { return std::string(p.param.label); });

}  // namespace
}  // namespace cooperrisk::prediction
