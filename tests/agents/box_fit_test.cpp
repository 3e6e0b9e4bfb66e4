#include "cooperrisk/agents/box_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace cooperrisk::agents {
namespace {

using geometry::Vec2;
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// Heading difference modulo a quarter turn (rectangle symmetry), in [0, pi/4].
double quarter_error(double a, double b) {
  const double d = std::abs(std::remainder(a - b, kPi / 2.0));
  return d;
}
double half_error(double a, double b) { return std::abs(std::remainder(a - b, kPi)); }

// Points on the sides of a length x width rectangle centred at (cx, cy) with heading
// `yaw`, every `step` metres, with Gaussian noise `sigma`. sides: bit 0 front (+u),
// 1 left (+v), 2 rear (-u), 3 right (-v).
std::vector<Vec2> rectangle_sides(double cx, double cy, double length, double width, double yaw,
                                  unsigned sides, double step, double sigma, std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0.0, sigma);
  std::vector<Vec2> out;
  const double c = std::cos(yaw);
  const double s = std::sin(yaw);
  const auto add = [&](double u, double v) {
    const double nu = u + (sigma > 0.0 ? noise(rng) : 0.0);
    const double nv = v + (sigma > 0.0 ? noise(rng) : 0.0);
    out.push_back({cx + c * nu - s * nv, cy + s * nu + c * nv});
  };
  for (double t = -0.5 * width; t <= 0.5 * width + 1e-9; t += step) {
    if ((sides & 1U) != 0) add(0.5 * length, t);
    if ((sides & 4U) != 0) add(-0.5 * length, t);
  }
  for (double t = -0.5 * length; t <= 0.5 * length + 1e-9; t += step) {
    if ((sides & 2U) != 0) add(t, 0.5 * width);
    if ((sides & 8U) != 0) add(t, -0.5 * width);
  }
  return out;
}

TEST(BoxFitTest, FullRectangleBothCriteria) {
  std::mt19937_64 rng(1);
  for (const FitCriterion criterion : {FitCriterion::kCloseness, FitCriterion::kArea}) {
    BoxFitConfig config;
    config.criterion = criterion;
    for (const double yaw_deg : {0.0, 17.0, 44.0, 63.0, 89.0, 120.0, -35.0}) {
      const auto pts = rectangle_sides(12.0, -4.0, 4.6, 1.85, yaw_deg * kDeg, 15U, 0.1, 0.02, rng);
      const RectangleFit fit = fit_rectangle(pts, config);
      EXPECT_LT(quarter_error(fit.heading_rad, yaw_deg * kDeg), 1.01 * kDeg) << yaw_deg;
      EXPECT_GE(fit.heading_rad, 0.0);
      EXPECT_LT(fit.heading_rad, kPi / 2.0);
      const double l = std::max(fit.extent_u(), fit.extent_v());
      const double w = std::min(fit.extent_u(), fit.extent_v());
      EXPECT_NEAR(l, 4.6, 0.15) << yaw_deg;
      EXPECT_NEAR(w, 1.85, 0.15) << yaw_deg;
    }
  }
}

TEST(BoxFitTest, LShapedViewGivesHeadingAndCorner) {
  // Rear and right side of a car (what a sensor behind and to the right sees).
  std::mt19937_64 rng(2);
  BoxFitConfig config;
  for (const double yaw_deg : {5.0, 30.0, 52.0, 80.0}) {
    const auto pts =
        rectangle_sides(15.0, 6.0, 4.6, 1.85, yaw_deg * kDeg, 4U | 8U, 0.15, 0.02, rng);
    const RectangleFit fit = fit_rectangle(pts, config);
    EXPECT_LT(quarter_error(fit.heading_rad, yaw_deg * kDeg), 1.5 * kDeg) << yaw_deg;
  }
}

TEST(BoxFitTest, EmptyAndSinglePoint) {
  const RectangleFit empty = fit_rectangle({}, BoxFitConfig{});
  EXPECT_EQ(empty.extent_u(), 0.0);
  const std::vector<Vec2> one{{3.0, 4.0}};
  const RectangleFit fit = fit_rectangle(one, BoxFitConfig{});
  EXPECT_NEAR(fit.extent_u(), 0.0, 1e-12);
  EXPECT_NEAR(fit.extent_v(), 0.0, 1e-12);
}

TEST(BoxFitTest, ClassesFromSize) {
  const ClassifierConfig c;
  using C = msg::ObjectClass;
  EXPECT_EQ(classify_by_size(4.5, 1.8, 1.5, c), C::kCar);
  EXPECT_EQ(classify_by_size(1.8, 0.3, 1.5, c), C::kCar);  // a rear face
  EXPECT_EQ(classify_by_size(1.8, 0.6, 1.8, c), C::kCyclist);
  EXPECT_EQ(classify_by_size(0.6, 0.5, 1.7, c), C::kPedestrian);
  EXPECT_EQ(classify_by_size(9.0, 2.5, 3.5, c), C::kTruck);
  EXPECT_EQ(classify_by_size(2.5, 0.4, 3.2, c), C::kTruck);  // rear of a large vehicle
  EXPECT_EQ(classify_by_size(12.0, 2.5, 3.2, c), C::kBus);
  EXPECT_EQ(classify_by_size(8.0, 2.0, 1.6, c), C::kUnknown);
  EXPECT_FALSE(classify_by_size(4.5, 1.8, 0.2, c).has_value());   // too low
  EXPECT_FALSE(classify_by_size(4.5, 1.8, 4.4, c).has_value());   // a wall
  EXPECT_FALSE(classify_by_size(30.0, 0.5, 3.0, c).has_value());  // too long
  EXPECT_FALSE(classify_by_size(std::nan(""), 1.0, 1.5, c).has_value());
}

TEST(BoxFitTest, RearFaceIsCompletedAwayFromTheSensor) {
  // A car heading +x at (20, 0) seen from the origin: only its rear face x = 17.7,
  // y in [-0.9, 0.9] is visible (a line of points).
  std::vector<Vec2> rear;
  for (int i = 0; i <= 18; ++i) rear.push_back({17.7, -0.9 + 0.1 * i});
  const RectangleFit fit = fit_rectangle(rear, BoxFitConfig{});
  const ClassifierConfig c;
  const auto done = complete_footprint(fit, msg::ObjectClass::kCar, {0.0, 0.0}, c);
  EXPECT_NEAR(done.box.x_m, 17.7 + 0.5 * c.car.length_m, 1e-6);
  EXPECT_NEAR(done.box.y_m, 0.0, 1e-9);
  EXPECT_NEAR(done.box.length_m, c.car.length_m, 1e-9);
  EXPECT_NEAR(done.box.width_m, 1.85, 1e-9);
  EXPECT_LT(half_error(done.box.yaw_rad, 0.0), 1e-6);
  EXPECT_GT(done.box.yaw_rad, -kPi / 2.0);
  EXPECT_LE(done.box.yaw_rad, kPi / 2.0);
  EXPECT_NEAR(done.completeness, 1.8 / (4.6 + 1.85), 1e-6);
}

TEST(BoxFitTest, SideViewIsCompletedInWidthOnly) {
  // The left side of a car heading +x at (0, -10) seen from the origin: y = -9.075.
  std::vector<Vec2> side;
  for (int i = 0; i <= 46; ++i) side.push_back({-2.3 + 0.1 * i, -9.075});
  const ClassifierConfig c;
  const auto done = complete_footprint(fit_rectangle(side, BoxFitConfig{}), msg::ObjectClass::kCar,
                                       {0.0, 0.0}, c);
  EXPECT_NEAR(done.box.x_m, 0.0, 1e-6);
  EXPECT_NEAR(done.box.y_m, -9.075 - 0.925, 1e-6);  // extended away from the sensor
  EXPECT_NEAR(done.box.length_m, 4.6, 1e-6);
  EXPECT_NEAR(done.box.width_m, 1.85, 1e-9);
  EXPECT_LT(half_error(done.box.yaw_rad, 0.0), 1e-6);
}

TEST(BoxFitTest, LargerThanTypicalIsKept) {
  RectangleFit fit;
  fit.heading_rad = 0.3;
  fit.min_u = 10.0;
  fit.max_u = 16.0;  // 6 m long car (van)
  fit.min_v = -1.0;
  fit.max_v = 1.1;
  const auto done = complete_footprint(fit, msg::ObjectClass::kCar, {0.0, 0.0}, ClassifierConfig{});
  EXPECT_NEAR(done.box.length_m, 6.0, 1e-12);
  EXPECT_NEAR(done.box.width_m, 2.1, 1e-12);
  EXPECT_NEAR(done.completeness, 1.0, 1e-12);
  EXPECT_NEAR(done.box.yaw_rad, 0.3, 1e-12);
  // Unknown objects keep their observed rectangle.
  const auto unknown =
      complete_footprint(fit, msg::ObjectClass::kUnknown, {0.0, 0.0}, ClassifierConfig{});
  EXPECT_NEAR(unknown.box.length_m, 6.0, 1e-12);
}

}  // namespace
}  // namespace cooperrisk::agents
