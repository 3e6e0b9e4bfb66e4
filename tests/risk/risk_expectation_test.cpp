// E[V] over a Gaussian position (exact integral and 3x3 Gauss-Hermite) against brute
// force Monte Carlo, analytic gradients against central differences, and the query API.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "cooperrisk/risk/risk_query.hpp"
#include "risk_test_support.hpp"

namespace cooperrisk::risk {
namespace {

struct Case {
  const char* name;
  EgoState ego;
  GaussianParticipant participant;
  int pairs;  // Monte Carlo pairs for a standard error 3x under 0.1 % (near the centre
              // of a wide Gaussian 1/r varies most, so it needs the most)
};

GaussianParticipant gaussian(double x, double y, double sx, double sy, double rho, double h,
                             double v, double mass = 1500.0) {
  return gaussian_from_sigmas(x, y, sx, sy, rho, h, v, mass);
}

// Near the centre, at a few sigma, far, anisotropic and correlated, a truck, slow ego.
std::vector<Case> cases() {
  return {
      {"at_centre", {0.0, 0.0, 0.0, 8.0}, gaussian(0.0, 0.0, 1.0, 0.6, 0.3, 0.2, 5.0), 1'200'000},
      {"one_sigma", {1.0, 0.5, 0.1, 9.0}, gaussian(0.0, 0.0, 1.0, 0.6, 0.3, 0.4, 6.0), 1'500'000},
      {"near_wide", {2.0, -1.0, 0.0, 4.0}, gaussian(0.5, 0.0, 3.0, 2.0, -0.5, 1.0, 3.0), 4'000'000},
      {"ahead_10m", {12.0, 2.0, 0.2, 10.0}, gaussian(2.0, 1.0, 0.8, 0.4, 0.6, 0.0, 2.0), 200'000},
      {"far_40m",
       {-30.0, 25.0, 1.0, 7.0},
       gaussian(4.0, 0.0, 1.5, 1.5, 0.0, 2.5, 9.0, 4500),
       200'000},
      {"tight", {0.3, 0.2, 0.0, 6.0}, gaussian(0.0, 0.0, 0.05, 0.05, 0.0, 0.0, 6.0, 70), 200'000}};
}

// The scaled distance that defines "away from the source" for the fast method:
// q = |z| / sqrt(lambda_max(S_z) + eps^2), z = W Delta (README.md, accuracy).
double scaled_distance(const RiskField& field, const EgoState& ego, const GaussianParticipant& p) {
  const RiskFieldConfig& c = field.config();
  const double dv = field.severity_delta_v(ego, p.heading_rad, p.speed_mps, p.mass_kg);
  const double a = std::sqrt(c.c2) * std::exp(-c.c3 * dv);
  const double b = std::sqrt(c.c4);
  const ExposureOffset d = field.exposure(ego, {p.x_m, p.y_m, p.heading_rad, p.speed_mps, 0});
  const double largest_variance = std::max(p.var_x_m2, p.var_y_m2) + std::abs(p.cov_xy_m2);
  const double lambda = std::max(a * a, b * b) * largest_variance;  // an upper bound
  return std::hypot(a * d.ds_m, b * d.dl_m) / std::sqrt(lambda + c.softening_m * c.softening_m);
}

RiskFieldConfig with_method(ExpectationMethod method, ExposureForm form = ExposureForm::kPaper) {
  RiskFieldConfig c;
  c.expectation = method;
  c.exposure = form;
  return c;
}

TEST(RiskExpectationTest, DefaultNodesConvergeTo1e5) {
  const RiskField field(with_method(ExpectationMethod::kExact));
  RiskFieldConfig fine = with_method(ExpectationMethod::kExact);
  fine.exact_nodes = 256;
  const RiskField reference(fine);
  for (const double sigma : {0.05, 0.3, 1.0, 3.0, 6.0}) {
    for (const double r : {0.0, 0.5, 2.0, 5.0, 20.0, 80.0}) {
      const EgoState ego{r, 0.3 * r, 0.2, 8.0};
      const GaussianParticipant p = gaussian(0, 0, sigma, 0.5 * sigma + 0.05, 0.8, 0.7, 5.0);
      EXPECT_NEAR(field.expected_value(ego, p) / reference.expected_value(ego, p), 1.0, 1e-5)
          << "sigma " << sigma << " r " << r;
    }
  }
}

TEST(RiskExpectationTest, ExactMatchesMonteCarloWithin0p1Percent) {
  for (const ExposureForm form : {ExposureForm::kPaper, ExposureForm::kObjectFrame}) {
    const RiskField field(with_method(ExpectationMethod::kExact, form));
    std::uint64_t seed = 11;
    for (const Case& c : cases()) {
      // The object-frame form differs only in the offset's mean; the cheaper cases cover it.
      if (form == ExposureForm::kObjectFrame && c.pairs > 2'000'000) continue;
      const test::MonteCarlo mc = test::monte_carlo(field, c.ego, c.participant, c.pairs, seed++);
      const double exact = field.expected_value(c.ego, c.participant);
      ASSERT_LT(mc.standard_error, 3.3e-4 * mc.mean) << c.name;  // 3x under the tolerance
      EXPECT_NEAR(exact / mc.mean, 1.0, 1e-3) << c.name << " se " << mc.standard_error;
      std::printf("exact vs MC %-10s %-5s rel %+.2e (se %.1e)\n", c.name,
                  form == ExposureForm::kPaper ? "paper" : "obj", exact / mc.mean - 1.0,
                  mc.standard_error / mc.mean);
    }
  }
}

TEST(RiskExpectationTest, FastMatchesMonteCarloWithin1PercentAwayFromTheCentre) {
  const RiskField field(with_method(ExpectationMethod::kFast));
  std::uint64_t seed = 101;
  int checked = 0;
  double worst = 0.0;
  for (const double sigma : {0.2, 0.7, 1.5, 3.0}) {
    for (const double r : {3.0, 8.0, 15.0, 30.0, 60.0}) {
      for (const double angle : {0.0, 0.9, 1.6, 2.7}) {
        const EgoState ego{r * std::cos(angle), r * std::sin(angle), 0.1, 9.0};
        const GaussianParticipant p = gaussian(0.0, 0.0, sigma, 0.7 * sigma, 0.4, 0.5, 4.0);
        if (scaled_distance(field, ego, p) < 6.0) continue;
        const test::MonteCarlo mc = test::monte_carlo(field, ego, p, 20'000, seed++);
        ASSERT_LT(mc.standard_error, 2.5e-3 * mc.mean);
        const double relative = field.expected_value(ego, p) / mc.mean - 1.0;
        EXPECT_NEAR(relative, 0.0, 1e-2) << "sigma " << sigma << " r " << r << " angle " << angle;
        worst = std::max(worst, std::abs(relative));
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 30);
  std::printf("fast vs MC: %d cases with q >= 6, worst |rel| %.2e\n", checked, worst);
}

// The documented limit: at the centre of a wide Gaussian 3x3 Gauss-Hermite is far off.
TEST(RiskExpectationTest, FastIsCoarseAtTheCentreOfAWideGaussian) {
  const RiskField fast(with_method(ExpectationMethod::kFast));
  const RiskField exact(with_method(ExpectationMethod::kExact));
  const GaussianParticipant p = gaussian(0.0, 0.0, 3.0, 3.0, 0.0, 0.0, 5.0);
  const EgoState ego{0.0, 0.0, 0.0, 8.0};
  EXPECT_GT(fast.expected_value(ego, p) / exact.expected_value(ego, p), 1.5);
}

void expect_gradient_matches_differences(const RiskField& field, const EgoState& ego,
                                         const GaussianParticipant& p, const char* name) {
  const RiskGradient g = field.expected_value_and_gradient(ego, p);
  EXPECT_DOUBLE_EQ(g.value, field.expected_value(ego, p));
  auto at = [&](double dx, double dy, double dh, double dv) {
    return field.expected_value(
        {ego.x_m + dx, ego.y_m + dy, ego.heading_rad + dh, ego.speed_mps + dv}, p);
  };
  const double h = 1e-5;
  const double fd[4] = {
      (at(h, 0, 0, 0) - at(-h, 0, 0, 0)) / (2 * h), (at(0, h, 0, 0) - at(0, -h, 0, 0)) / (2 * h),
      (at(0, 0, h, 0) - at(0, 0, -h, 0)) / (2 * h), (at(0, 0, 0, h) - at(0, 0, 0, -h)) / (2 * h)};
  const double analytic[4] = {g.d_x, g.d_y, g.d_heading, g.d_speed};
  const char* names[4] = {"x", "y", "heading", "speed"};
  for (int i = 0; i < 4; ++i) {
    // Central differences carry ~1e-9 relative truncation and rounding error; the exact
    // method's scale L also moves with the ego, which the analytic gradient holds fixed.
    EXPECT_NEAR(analytic[i], fd[i], 2e-5 * (std::abs(fd[i]) + 1e-2 * g.value))
        << name << " d/d" << names[i];
  }
}

TEST(RiskExpectationTest, GradientsMatchCentralDifferences) {
  for (const ExpectationMethod method : {ExpectationMethod::kExact, ExpectationMethod::kFast}) {
    for (const ExposureForm form : {ExposureForm::kPaper, ExposureForm::kObjectFrame}) {
      for (const SeverityForm severity : {SeverityForm::kPaper, SeverityForm::kEgoDeltaV}) {
        RiskFieldConfig c = with_method(method, form);
        c.severity = severity;
        const RiskField field(c);
        for (const Case& k : cases())
          expect_gradient_matches_differences(field, k.ego, k.participant, k.name);
      }
    }
  }
}

// Two steps of one mode; the query samples the track in between and beyond.
msg::PredictionSet one_object(double weight = 1.0) {
  msg::PredictionSet set;
  msg::ObjectPrediction object;
  object.track_id = 7;
  object.object_class = msg::ObjectClass::kCar;
  msg::PredictedMode mode;
  mode.weight = weight;
  mode.steps = {{0.5, 5.0, 1.0, 0.4, 0.3, 0.1, 0.0, 4.0}, {1.0, 7.0, 1.5, 0.8, 0.5, 0.2, 0.2, 5.0}};
  object.modes = {mode};
  set.objects = {object};
  return set;
}

TEST(RiskQueryTest, InterpolatesLinearlyAndStartsFromTheExtrapolatedCurrentState) {
  const RiskFieldConfig c;
  const RiskQuery query(c, one_object());
  ASSERT_TRUE(query.rejected().empty());
  const RiskField field(c);
  const EgoState ego{3.0, -1.0, 0.0, 8.0};
  const GaussianParticipant mid = gaussian_from_sigmas(6.0, 1.25, 0.0, 0.0, 0.0, 0.1, 4.5, 1500);
  const GaussianParticipant at_075 = query.tracks().modes[0].at(0.75);
  EXPECT_NEAR(at_075.x_m, mid.x_m, 1e-12);
  EXPECT_NEAR(at_075.y_m, mid.y_m, 1e-12);
  EXPECT_NEAR(at_075.heading_rad, 0.1, 1e-12);
  EXPECT_NEAR(at_075.var_x_m2, 0.5 * (0.16 + 0.64), 1e-12);
  EXPECT_NEAR(query.value(ego, 0.75), field.expected_value(ego, at_075), 1e-12);
  // t = 0: 0.5 s back along the first step's heading at its speed, sigma 0.3 m.
  const GaussianParticipant now = query.tracks().modes[0].at(0.0);
  EXPECT_NEAR(now.x_m, 5.0 - 0.5 * 4.0, 1e-12);
  EXPECT_NEAR(now.var_y_m2, 0.09, 1e-12);
  // Beyond the last step the track holds.
  EXPECT_DOUBLE_EQ(query.value(ego, 5.0), query.value(ego, 1.0));
}

TEST(RiskQueryTest, SumsWeightedModesAndItsGradientMatchesDifferences) {
  msg::PredictionSet set = one_object(0.7);
  msg::PredictedMode other = set.objects[0].modes[0];
  other.weight = 0.3;
  for (msg::PredictedStep& s : other.steps) s.y_m -= 3.0;
  set.objects[0].modes.push_back(other);
  for (const ExpectationMethod method : {ExpectationMethod::kExact, ExpectationMethod::kFast}) {
    const RiskQuery query(with_method(method), set);
    const EgoState ego{4.0, 0.5, 0.3, 7.0};
    const RiskGradient g = query.evaluate(ego, 0.8);
    const RiskField field(with_method(method));
    const double expected = 0.7 * field.expected_value(ego, query.tracks().modes[0].at(0.8)) +
                            0.3 * field.expected_value(ego, query.tracks().modes[1].at(0.8));
    EXPECT_NEAR(g.value, expected, 1e-12 * expected);
    const double h = 1e-5;
    const double fd_x = (query.value({ego.x_m + h, ego.y_m, 0.3, 7.0}, 0.8) -
                         query.value({ego.x_m - h, ego.y_m, 0.3, 7.0}, 0.8)) /
                        (2 * h);
    const double fd_v = (query.value({ego.x_m, ego.y_m, 0.3, 7.0 + h}, 0.8) -
                         query.value({ego.x_m, ego.y_m, 0.3, 7.0 - h}, 0.8)) /
                        (2 * h);
    EXPECT_NEAR(g.d_x, fd_x, 2e-5 * std::abs(fd_x) + 1e-7);
    EXPECT_NEAR(g.d_speed, fd_v, 2e-5 * std::abs(fd_v) + 1e-7);
  }
}

}  // namespace
}  // namespace cooperrisk::risk
