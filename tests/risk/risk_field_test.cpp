// The deterministic field (Eq. 4-9), the masses and the config checks.
#include "cooperrisk/risk/risk_field.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "cooperrisk/risk/risk_config.hpp"

namespace cooperrisk::risk {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(RiskConfigTest, DefaultsAreValid) {
  EXPECT_EQ(validate(RiskFieldConfig{}), std::nullopt);
  EXPECT_EQ(validate(RiskMapConfig{}), std::nullopt);
}

TEST(RiskConfigTest, ProblemsNameTheKey) {
  RiskFieldConfig c;
  c.c3 = -1.0;
  EXPECT_EQ(validate(c), "risk.c3 = -1, expected >= 0");
  c = {};
  c.masses.truck_kg = 0.0;
  EXPECT_EQ(validate(c), "risk.masses.truck_kg = 0, expected finite and > 0");
  c = {};
  c.softening_m = std::nan("");
  EXPECT_EQ(validate(c), "risk.softening_m = nan, expected finite and > 0");
  RiskMapConfig m;
  m.step_times_s = {0.0, 1.0, 1.0};
  EXPECT_EQ(validate(m),
            "risk_map.step_times_s[2] = 1, expected in [0, 3600] and above the "
            "previous time");
  m = {};
  m.truncation_fraction = 1.0;
  EXPECT_EQ(validate(m), "risk_map.truncation_fraction = 1, expected in [0, 1)");
  RiskFieldConfig no_floor;
  no_floor.c1 = 0.0;
  EXPECT_THROW(RiskField{no_floor}, std::invalid_argument);
}

TEST(RiskFieldTest, MassesByClassUnknownIsACar) {
  const MassConfig m;
  EXPECT_EQ(mass_for_class(m, msg::ObjectClass::kUnknown), 1500.0);
  EXPECT_EQ(mass_for_class(m, msg::ObjectClass::kCar), 1500.0);
  EXPECT_EQ(mass_for_class(m, msg::ObjectClass::kTruck), 4500.0);
  EXPECT_EQ(mass_for_class(m, msg::ObjectClass::kBus), 12000.0);
  EXPECT_EQ(mass_for_class(m, msg::ObjectClass::kMotorcycle), 200.0);
  EXPECT_EQ(mass_for_class(m, msg::ObjectClass::kCyclist), 85.0);
  EXPECT_EQ(mass_for_class(m, msg::ObjectClass::kPedestrian), 70.0);
}

TEST(RiskFieldTest, SeverityIsEquationFive) {
  const RiskField field{RiskFieldConfig{}};
  // Ego 10 m/s along x, a truck at 6 m/s crossing at 90 deg: |dv| = sqrt(100 + 36).
  const EgoState ego{0, 0, 0.0, 10.0};
  const double paper = field.severity_delta_v(ego, kPi / 2, 6.0, 4500.0);
  EXPECT_NEAR(paper, 1500.0 / 6000.0 * std::sqrt(136.0), 1e-12);
  RiskFieldConfig own;
  own.severity = SeverityForm::kEgoDeltaV;
  EXPECT_NEAR(RiskField(own).severity_delta_v(ego, kPi / 2, 6.0, 4500.0),
              4500.0 / 6000.0 * std::sqrt(136.0), 1e-12);
  // Head-on doubles the closing speed; same velocity gives zero.
  EXPECT_NEAR(field.severity_delta_v(ego, kPi, 10.0, 1500.0), 0.5 * 20.0, 1e-12);
  EXPECT_NEAR(field.severity_delta_v(ego, 0.0, 10.0, 1500.0), 0.0, 1e-7);
}

TEST(RiskFieldTest, PaperExposureRotatesEachPositionByItsHeading) {
  RiskFieldConfig paper;
  paper.exposure = ExposureForm::kPaper;
  const RiskField field{paper};
  // Eq. 8-9: [s*; l*] = [cos sin; -sin cos] [s; l].
  const EgoState ego{3.0, 4.0, 0.3, 5.0};
  const ParticipantState p{10.0, -2.0, 1.1, 7.0, 1500.0};
  const double s_star = std::cos(0.3) * 3.0 + std::sin(0.3) * 4.0;
  const double l_star = -std::sin(0.3) * 3.0 + std::cos(0.3) * 4.0;
  const double s0 = std::cos(1.1) * 10.0 + std::sin(1.1) * -2.0;
  const double l0 = -std::sin(1.1) * 10.0 + std::cos(1.1) * -2.0;
  const ExposureOffset e = field.exposure(ego, p);
  EXPECT_NEAR(e.ds_m, s_star - s0, 1e-12);
  EXPECT_NEAR(e.dl_m, l_star - l0, 1e-12);
  // Eq. 4 with the softening.
  const double dv = field.severity_delta_v(ego, p.heading_rad, p.speed_mps, p.mass_kg);
  const double expected = (dv * dv + 9.0) / std::sqrt(std::pow(e.ds_m / std::exp(0.1 * dv), 2) +
                                                      6.25 * e.dl_m * e.dl_m + 1.0);
  EXPECT_NEAR(field.value(ego, p), expected, 1e-12);
}

TEST(RiskFieldTest, ObjectFrameExposureIsTranslationInvariant) {
  RiskFieldConfig c;
  c.exposure = ExposureForm::kObjectFrame;
  const RiskField field(c);
  const ParticipantState p{10.0, -2.0, 1.1, 7.0, 1500.0};
  const ParticipantState moved{p.x_m + 30.0, p.y_m - 12.0, p.heading_rad, 7.0, 1500.0};
  const EgoState ego{3.0, 4.0, 0.3, 5.0};
  const EgoState ego_moved{33.0, -8.0, 0.3, 5.0};
  EXPECT_NEAR(field.value(ego, p), field.value(ego_moved, moved), 1e-12);
  // In the object's frame: 2 m ahead of it is (ds, dl) = (2, 0).
  const ExposureOffset e =
      field.exposure({p.x_m + 2 * std::cos(1.1), p.y_m + 2 * std::sin(1.1), 0, 0}, p);
  EXPECT_NEAR(e.ds_m, 2.0, 1e-12);
  EXPECT_NEAR(e.dl_m, 0.0, 1e-12);
}

TEST(RiskFieldTest, PeakIsAmplitudeOverSoftening) {
  const RiskField field{RiskFieldConfig{}};
  const ParticipantState p{0.0, 0.0, 0.0, 4.0, 1500.0};
  const EgoState ego{0.0, 0.0, 0.0, 10.0};
  const double dv = 0.5 * 6.0;
  EXPECT_NEAR(field.value(ego, p), (dv * dv + 9.0) / 1.0, 1e-12);
}

TEST(RiskFieldTest, RiskDecreasesWithDistanceInEveryDirection) {
  for (const ExposureForm form : {ExposureForm::kPaper, ExposureForm::kObjectFrame}) {
    RiskFieldConfig c;
    c.exposure = form;
    const RiskField field(c);
    const ParticipantState p{0.0, 0.0, 0.0, 5.0, 1500.0};
    for (double angle = 0.0; angle < 2 * kPi; angle += 0.25) {
      double previous = field.value({0, 0, 0.0, 8.0}, p);
      for (double r = 0.5; r < 60.0; r += 0.5) {
        const double v = field.value({r * std::cos(angle), r * std::sin(angle), 0.0, 8.0}, p);
        EXPECT_LT(v, previous) << "angle " << angle << " r " << r;
        previous = v;
      }
    }
  }
}

TEST(RiskFieldTest, RiskIncreasesWithDeltaV) {
  const RiskField field{RiskFieldConfig{}};
  const ParticipantState p{0.0, 0.0, 0.0, 0.0, 1500.0};
  // At the source and laterally (where the stretch does not apply) V grows with dv.
  for (const double lateral : {0.0, 2.0, 5.0}) {
    double previous = 0.0;
    for (double v = 0.0; v < 30.0; v += 1.0) {
      const double risk = field.value({0.0, lateral, 0.0, v}, p);
      EXPECT_GT(risk, previous) << "lateral " << lateral << " v " << v;
      previous = risk;
    }
  }
  // Ahead, the stretch e^{c3 dv} makes it grow faster still.
  EXPECT_GT(field.value({20.0, 0.0, 0.0, 20.0}, p) / field.value({20.0, 0.0, 0.0, 5.0}, p),
            field.value({0.0, 0.0, 0.0, 20.0}, p) / field.value({0.0, 0.0, 0.0, 5.0}, p));
}

TEST(RiskFieldTest, SymmetricCasesAreSymmetric) {
  const RiskField field{RiskFieldConfig{}};
  const ParticipantState p{0.0, 0.0, 0.0, 5.0, 1500.0};
  for (double d = 0.5; d < 20.0; d += 1.5) {
    EXPECT_DOUBLE_EQ(field.value({d, 1.0, 0.0, 9.0}, p), field.value({d, -1.0, 0.0, 9.0}, p));
    EXPECT_DOUBLE_EQ(field.value({d, 0.5, 0.0, 9.0}, p), field.value({-d, 0.5, 0.0, 9.0}, p));
  }
  // Swapping ego and participant of equal mass and heading leaves V unchanged.
  const ParticipantState other{4.0, 1.0, 0.0, 9.0, 1500.0};
  EXPECT_DOUBLE_EQ(field.value({0.0, 0.0, 0.0, 5.0}, other), field.value({4.0, 1.0, 0.0, 9.0}, p));
}

}  // namespace
}  // namespace cooperrisk::risk
