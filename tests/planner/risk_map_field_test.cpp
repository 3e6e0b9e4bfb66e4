// RiskMapField: affine maps reproduced exactly in a moved frame, a hand-computed cell quad,
// cell centres, the gradient against central differences in both encodings, time
// interpolation and holding, the grid edge, non-finite cells and malformed maps.
#include "cooperrisk/planner/risk_map_field.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "cooperrisk/risk/risk_map_builder.hpp"

namespace cooperrisk::planner {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Cell value of step `step` at the map-frame cell centre (x, y).
using CellFn = std::function<double(std::size_t step, double x, double y)>;

msg::RiskMap make_map(std::uint32_t rows, std::uint32_t cols, double origin_x, double origin_y,
                      double cell, std::vector<double> times, const CellFn& fn) {
  msg::RiskMap map;
  map.ego_id = "cav1";
  map.origin_x_m = origin_x;
  map.origin_y_m = origin_y;
  map.cell_size_m = cell;
  map.rows = rows;
  map.cols = cols;
  map.step_times_s = std::move(times);
  for (std::size_t k = 0; k < map.step_times_s.size(); ++k) {
    for (std::uint32_t r = 0; r < rows; ++r) {
      for (std::uint32_t c = 0; c < cols; ++c) {
        const double x = origin_x + (c + 0.5) * cell;
        const double y = origin_y + (r + 0.5) * cell;
        map.cells_f32.push_back(static_cast<float>(fn(k, x, y)));
      }
    }
  }
  return map;
}

msg::RiskMap to_u16(msg::RiskMap map) {
  const std::vector<float> cells = map.cells_f32;
  risk::encode_cells(cells, risk::MapEncoding::kUint16, map);
  return map;
}

// The world pose of map-frame point (x, y) for a frame at `pose`.
EgoPose world(const msg::Pose3& pose, double x, double y) {
  const double c = std::cos(pose.yaw_rad);
  const double s = std::sin(pose.yaw_rad);
  return {pose.x_m + c * x - s * y, pose.y_m + s * x + c * y, 0.3, 7.0};
}

msg::Pose3 moved_frame() {
  msg::Pose3 p;
  p.x_m = 12.3;
  p.y_m = -4.5;
  p.yaw_rad = 0.7;
  p.z_m = 3.0;  // ignored, like roll and pitch
  p.roll_rad = 0.2;
  p.pitch_rad = -0.1;
  return p;
}

double smooth(std::size_t step, double x, double y) {
  return 2.0 + std::sin(0.31 * x + 0.2 * static_cast<double>(step)) * std::cos(0.23 * y) +
         0.01 * x * y;
}

TEST(RiskMapField, AffineMapReproducedExactlyInAMovedFrame) {
  // Dyadic centres and coefficients: every cell is exact in float.
  const double a = 20.0;
  const double b = 0.25;
  const double c = -0.125;
  const msg::RiskMap map =
      make_map(16, 40, -10.0, -4.0, 0.5, {0.5, 1.0},
               [&](std::size_t, double x, double y) { return a + b * x + c * y; });
  const msg::Pose3 pose = moved_frame();
  const RiskMapField field(map, pose, 0.0);
  EXPECT_EQ(field.non_finite_cells(), 0U);

  std::mt19937_64 rng(7);
  // Between the outermost centres: x in [-9.75, 9.75], y in [-3.75, 3.75].
  std::uniform_real_distribution<double> ux(-9.75, 9.75);
  std::uniform_real_distribution<double> uy(-3.75, 3.75);
  std::uniform_real_distribution<double> ut(-1.0, 2.0);
  const double expected_dx = std::cos(pose.yaw_rad) * b - std::sin(pose.yaw_rad) * c;
  const double expected_dy = std::sin(pose.yaw_rad) * b + std::cos(pose.yaw_rad) * c;
  for (int i = 0; i < 500; ++i) {
    const double x = ux(rng);
    const double y = uy(rng);
    const RiskSample s = field.evaluate(world(pose, x, y), ut(rng));
    ASSERT_NEAR(s.value, a + b * x + c * y, 1e-9) << x << ", " << y;
    ASSERT_NEAR(s.d_x, expected_dx, 1e-9) << x << ", " << y;
    ASSERT_NEAR(s.d_y, expected_dy, 1e-9) << x << ", " << y;
    ASSERT_EQ(s.d_yaw, 0.0);
    ASSERT_EQ(s.d_speed, 0.0);
  }
}

TEST(RiskMapField, HandComputedCellQuad) {
  // 2 rows x 3 cols of 2 m from (0, 0); centres x = 1, 3, 5 and y = 1, 3.
  msg::RiskMap map = make_map(2, 3, 0.0, 0.0, 2.0, {0.0}, [](auto...) { return 0.0; });
  map.cells_f32 = {1, 3,  7,  //
                   2, 10, 4};
  const RiskMapField field(map, msg::Pose3{}, 0.0);
  // (3.5, 2): a quarter from centre x = 3 to 5, half from y = 1 to 3.
  // Row 0: 3 + 0.25 (7 - 3) = 4; row 1: 10 + 0.25 (4 - 10) = 8.5; 4 + 0.5 (8.5 - 4) = 6.25.
  // d/dx = (0.5 (7 - 3) + 0.5 (4 - 10)) / 2 m = -0.5; d/dy = (8.5 - 4) / 2 m = 2.25.
  const RiskSample s = field.evaluate({3.5, 2.0, 0.0, 0.0}, 0.0);
  EXPECT_DOUBLE_EQ(s.value, 6.25);
  EXPECT_DOUBLE_EQ(s.d_x, -0.5);
  EXPECT_DOUBLE_EQ(s.d_y, 2.25);
}

TEST(RiskMapField, CellCentresReturnTheCellsAtTheStepTimes) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> cell_value(0.0, 5.0);
  const std::vector<double> times = {0.25, 0.5, 1.5, 3.0};
  const msg::RiskMap map =
      make_map(9, 13, -20.0, -11.0, 1.7, times, [&](auto...) { return cell_value(rng); });
  const msg::Pose3 pose = moved_frame();
  const RiskMapField field(map, pose, 0.0);
  for (std::size_t k = 0; k < times.size(); ++k) {
    for (std::uint32_t r = 0; r < map.rows; ++r) {
      for (std::uint32_t c = 0; c < map.cols; ++c) {
        const double x = map.origin_x_m + (c + 0.5) * map.cell_size_m;
        const double y = map.origin_y_m + (r + 0.5) * map.cell_size_m;
        const float cell = map.cells_f32[(k * map.rows + r) * map.cols + c];
        ASSERT_NEAR(field.evaluate(world(pose, x, y), times[k]).value, cell, 1e-12)
            << k << " " << r << " " << c;
      }
    }
  }
}

// Central differences of the interpolant; away from the centre lines, where the
// interpolant is a quadratic in any direction and central differences are exact.
void expect_gradient_matches_differences(const RiskMapField& field, const msg::RiskMap& map,
                                         const msg::Pose3& pose, std::uint64_t seed) {
  constexpr double kH = 1e-4;
  std::mt19937_64 rng(seed);
  const double width = map.cols * map.cell_size_m;
  const double height = map.rows * map.cell_size_m;
  std::uniform_real_distribution<double> ux(map.origin_x_m + 0.5 * map.cell_size_m,
                                            map.origin_x_m + width - 0.5 * map.cell_size_m);
  std::uniform_real_distribution<double> uy(map.origin_y_m + 0.5 * map.cell_size_m,
                                            map.origin_y_m + height - 0.5 * map.cell_size_m);
  std::uniform_real_distribution<double> ut(map.step_times_s.front(), map.step_times_s.back());
  const auto near_centre_line = [&](double x, double origin) {
    const double f = (x - origin) / map.cell_size_m - 0.5;
    return std::abs(f - std::round(f)) * map.cell_size_m < 4.0 * kH;
  };
  int checked = 0;
  while (checked < 300) {
    const double x = ux(rng);
    const double y = uy(rng);
    const double t = ut(rng);
    if (near_centre_line(x, map.origin_x_m) || near_centre_line(y, map.origin_y_m)) continue;
    const EgoPose p = world(pose, x, y);
    const RiskSample s = field.evaluate(p, t);
    EgoPose px0 = p;
    EgoPose px1 = p;
    EgoPose py0 = p;
    EgoPose py1 = p;
    px0.x_m -= kH;
    px1.x_m += kH;
    py0.y_m -= kH;
    py1.y_m += kH;
    const double fd_x = (field.evaluate(px1, t).value - field.evaluate(px0, t).value) / (2 * kH);
    const double fd_y = (field.evaluate(py1, t).value - field.evaluate(py0, t).value) / (2 * kH);
    ASSERT_NEAR(s.d_x, fd_x, 1e-7) << x << ", " << y << " t " << t;
    ASSERT_NEAR(s.d_y, fd_y, 1e-7) << x << ", " << y << " t " << t;
    ++checked;
  }
}

TEST(RiskMapField, GradientMatchesCentralDifferencesInBothEncodings) {
  const msg::RiskMap f32 = make_map(20, 30, -15.0, -10.0, 1.0, {0.5, 1.0, 1.5}, smooth);
  const msg::RiskMap u16 = to_u16(f32);
  ASSERT_EQ(u16.encoding, msg::CellEncoding::kUint16);
  const msg::Pose3 pose = moved_frame();
  const RiskMapField float_field(f32, pose, 0.0);
  const RiskMapField u16_field(u16, pose, 0.0);
  expect_gradient_matches_differences(float_field, f32, pose, 11);
  expect_gradient_matches_differences(u16_field, u16, pose, 12);

  // The uint16 field is the float field up to the quantisation: cells within scale / 2,
  // differences of neighbours within scale (per cell size for the gradient).
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> ux(-15.0, 15.0);
  std::uniform_real_distribution<double> uy(-10.0, 10.0);
  std::uniform_real_distribution<double> ut(0.0, 2.0);
  for (int i = 0; i < 300; ++i) {
    const EgoPose p = world(pose, ux(rng), uy(rng));
    const double t = ut(rng);
    const RiskSample a = float_field.evaluate(p, t);
    const RiskSample b = u16_field.evaluate(p, t);
    ASSERT_NEAR(a.value, b.value, u16.scale / 2 + 1e-12);
    // |R g| = |g|: each world component within sqrt(2) of the map-frame bound.
    ASSERT_NEAR(a.d_x, b.d_x, std::sqrt(2.0) * u16.scale / u16.cell_size_m + 1e-12);
    ASSERT_NEAR(a.d_y, b.d_y, std::sqrt(2.0) * u16.scale / u16.cell_size_m + 1e-12);
  }
}

TEST(RiskMapField, TimeIsInterpolatedBetweenStepsAndHeldOutside) {
  const std::vector<double> times = {0.5, 1.0, 2.0};
  const msg::RiskMap map = make_map(10, 12, -6.0, -5.0, 1.0, times, smooth);
  const msg::Pose3 pose = moved_frame();
  const RiskMapField field(map, pose, 0.0);
  const RiskMapField late(map, pose, 0.4);  // the plan started 0.4 s after the map

  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> ux(-6.0, 6.0);
  std::uniform_real_distribution<double> uy(-5.0, 5.0);
  for (int i = 0; i < 100; ++i) {
    const EgoPose p = world(pose, ux(rng), uy(rng));
    const RiskSample s0 = field.evaluate(p, 0.5);
    const RiskSample s1 = field.evaluate(p, 1.0);
    const RiskSample s2 = field.evaluate(p, 2.0);
    const RiskSample mid01 = field.evaluate(p, 0.75);
    const RiskSample mid12 = field.evaluate(p, 1.5);
    ASSERT_NEAR(mid01.value, 0.5 * (s0.value + s1.value), 1e-12);
    ASSERT_NEAR(mid01.d_x, 0.5 * (s0.d_x + s1.d_x), 1e-12);
    ASSERT_NEAR(mid01.d_y, 0.5 * (s0.d_y + s1.d_y), 1e-12);
    ASSERT_NEAR(mid12.value, 0.5 * (s1.value + s2.value), 1e-12);
    ASSERT_NEAR(field.evaluate(p, 1.25).value, 0.75 * s1.value + 0.25 * s2.value, 1e-12);
    // Held before the first and after the last step (the horizon may be longer).
    ASSERT_EQ(field.evaluate(p, 0.1).value, s0.value);
    ASSERT_EQ(field.evaluate(p, -3.0).value, s0.value);
    ASSERT_EQ(field.evaluate(p, 2.5).value, s2.value);
    ASSERT_EQ(field.evaluate(p, 100.0).value, s2.value);
    // The offset shifts plan time to map time.
    ASSERT_NEAR(late.evaluate(p, 0.35).value, mid01.value, 1e-12);
    ASSERT_EQ(late.evaluate(p, 0.0).value, s0.value);  // map time 0.4: held
    ASSERT_EQ(late.evaluate(p, 1.7).value, s2.value);
  }
  // Differing steps really differ (the test above is not vacuous).
  EXPECT_NE(field.evaluate(world(pose, 1.3, 0.2), 0.5).value,
            field.evaluate(world(pose, 1.3, 0.2), 2.0).value);
}

TEST(RiskMapField, OutsideTheGridIsZeroAndTheOuterHalfCellHoldsTheEdge) {
  // 3 x 4 cells of 1 m from (-2, -1): x in [-2, 2), y in [-1, 2); centres -1.5 ... 1.5.
  msg::RiskMap map = make_map(3, 4, -2.0, -1.0, 1.0, {1.0}, [](auto...) { return 0.0; });
  map.cells_f32 = {1, 2,  3,  4,  //
                   5, 6,  7,  8,  //
                   9, 10, 11, 13};
  const RiskMapField field(map, msg::Pose3{}, 0.0);
  const auto at = [&](double x, double y) { return field.evaluate({x, y, 0.0, 0.0}, 1.0); };
  const auto expect_zero = [](const RiskSample& s) {
    EXPECT_EQ(s.value, 0.0);
    EXPECT_EQ(s.d_x, 0.0);
    EXPECT_EQ(s.d_y, 0.0);
  };
  expect_zero(at(-2.0001, 0.5));
  expect_zero(at(2.0, 0.5));  // the far edge is outside (cells are half-open)
  expect_zero(at(0.0, -1.0001));
  expect_zero(at(0.0, 2.0));
  expect_zero(at(1e6, -1e6));
  expect_zero(at(kNaN, 0.0));
  expect_zero(at(0.0, kInf));

  // Left half cell of row 1 (centre y = 0.5): the edge cell, flat in x.
  RiskSample s = at(-2.0, 0.5);
  EXPECT_DOUBLE_EQ(s.value, 5.0);
  EXPECT_EQ(s.d_x, 0.0);
  s = at(-1.75, 0.75);  // in y still between centres 0.5 and 1.5
  EXPECT_DOUBLE_EQ(s.value, 5.0 + 0.25 * (9.0 - 5.0));
  EXPECT_EQ(s.d_x, 0.0);
  EXPECT_DOUBLE_EQ(s.d_y, 4.0);
  // Right half cell of row 2, and the top-right corner quarter cell: the corner cell.
  s = at(1.9, 1.5);
  EXPECT_DOUBLE_EQ(s.value, 13.0);
  EXPECT_EQ(s.d_x, 0.0);
  s = at(1.99, 1.99);
  EXPECT_DOUBLE_EQ(s.value, 13.0);
  EXPECT_EQ(s.d_x, 0.0);
  EXPECT_EQ(s.d_y, 0.0);
  // Bottom half cell between columns 1 and 2: interpolated along x, flat in y.
  s = at(0.0, -0.9);
  EXPECT_DOUBLE_EQ(s.value, 2.5);
  EXPECT_DOUBLE_EQ(s.d_x, 1.0);
  EXPECT_EQ(s.d_y, 0.0);
  // The near edges are inside.
  EXPECT_DOUBLE_EQ(at(-2.0, -1.0).value, 1.0);
}

TEST(RiskMapField, SingleRowAndColumnGridHoldsItsCell) {
  const msg::RiskMap map =
      make_map(1, 1, 0.0, 0.0, 2.0, {0.0, 1.0},
               [](std::size_t k, double, double) { return 1.0 + static_cast<double>(k); });
  const RiskMapField field(map, msg::Pose3{}, 0.0);
  const RiskSample s = field.evaluate({0.3, 1.9, 0.0, 0.0}, 0.5);
  EXPECT_DOUBLE_EQ(s.value, 1.5);
  EXPECT_EQ(s.d_x, 0.0);
  EXPECT_EQ(s.d_y, 0.0);
}

TEST(RiskMapField, NonFiniteCellsAreMaximumRiskAndCounted) {
  msg::RiskMap map = make_map(2, 3, 0.0, 0.0, 1.0, {0.0, 1.0}, [](auto...) { return 0.0; });
  map.cells_f32 = {0,
                   1,
                   std::numeric_limits<float>::quiet_NaN(),
                   2,
                   5,
                   0,  //
                   std::numeric_limits<float>::infinity(),
                   0,
                   3,
                   0,
                   -std::numeric_limits<float>::infinity(),
                   4};
  const RiskMapField by_default(map, msg::Pose3{}, 0.0);
  EXPECT_EQ(by_default.non_finite_cells(), 3U);
  EXPECT_EQ(by_default.non_finite_value(), 5.0);
  // Centres of the NaN cell (step 0), the +inf and the -inf cell (step 1).
  EXPECT_EQ(by_default.evaluate({2.5, 0.5, 0, 0}, 0.0).value, 5.0);
  EXPECT_EQ(by_default.evaluate({0.5, 0.5, 0, 0}, 1.0).value, 5.0);
  EXPECT_EQ(by_default.evaluate({1.5, 1.5, 0, 0}, 1.0).value, 5.0);
  EXPECT_EQ(by_default.evaluate({1.5, 0.5, 0, 0}, 1.0).value, 0.0);  // a finite 0 stays 0
  // Interpolation near them stays finite.
  EXPECT_TRUE(std::isfinite(by_default.evaluate({1.9, 1.1, 0, 0}, 0.4).value));

  const RiskMapField explicit_value(map, msg::Pose3{}, 0.0, {.non_finite_value = 100.0});
  EXPECT_EQ(explicit_value.non_finite_cells(), 3U);
  EXPECT_EQ(explicit_value.non_finite_value(), 100.0);
  EXPECT_EQ(explicit_value.evaluate({2.5, 0.5, 0, 0}, 0.0).value, 100.0);
  EXPECT_EQ(explicit_value.evaluate({0.5, 1.5, 0, 0}, 0.0).value, 2.0);  // finite: unchanged

  // A map of zeros and NaN: by default the NaN would become 0, the safest value. Refused.
  msg::RiskMap zeros = make_map(2, 2, 0.0, 0.0, 1.0, {0.0}, [](auto...) { return 0.0; });
  zeros.cells_f32[3] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(RiskMapField(zeros, msg::Pose3{}, 0.0), std::invalid_argument);
  const RiskMapField zeros_explicit(zeros, msg::Pose3{}, 0.0, {.non_finite_value = 1.0});
  EXPECT_EQ(zeros_explicit.evaluate({1.5, 1.5, 0, 0}, 0.0).value, 1.0);
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

std::string construction_error(const msg::RiskMap& map, const msg::Pose3& pose = {},
                               double offset = 0.0, RiskMapFieldOptions options = {}) {
  try {
    const RiskMapField field(map, pose, offset, options);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no exception)";
}

TEST(RiskMapField, MalformedMapsThrowNamingTheField) {
  const msg::RiskMap good = make_map(4, 5, 0.0, 0.0, 1.0, {0.5, 1.0}, smooth);
  ASSERT_EQ(construction_error(good), "(no exception)");
  const auto broken = [&](const std::function<void(msg::RiskMap&)>& edit) {
    msg::RiskMap m = good;
    edit(m);
    return construction_error(m);
  };
  // Geometry of 6 steps x 80 rows x 94 cols = 45120 cells, but 1000 cells held.
  msg::RiskMap short_u16 = to_u16(good);
  short_u16.step_times_s = {0.5, 1.0, 1.5, 2.0, 2.5, 3.0};
  short_u16.rows = 80;
  short_u16.cols = 94;
  short_u16.cells_u16.assign(1000, 1);
  EXPECT_EQ(construction_error(short_u16),
            "risk_map.cells_u16: 1000 cells, geometry declares 45120");
  EXPECT_EQ(broken([](msg::RiskMap& m) { m.cells_f32.pop_back(); }),
            "risk_map.cells_f32: 39 cells, geometry declares 40");
  EXPECT_EQ(broken([](msg::RiskMap& m) { m.cell_size_m = 0.0; }),
            "risk_map.cell_size_m: must be > 0 and finite (got 0)");
  EXPECT_PRED2(contains, (broken([](msg::RiskMap& m) { m.cell_size_m = kNaN; })),
               "risk_map.cell_size_m: must be > 0 and finite");
  EXPECT_EQ(broken([](msg::RiskMap& m) { m.step_times_s.clear(); }),
            "risk_map.step_times_s: must be non-empty and strictly increasing");
  EXPECT_PRED2(contains, (broken([](msg::RiskMap& m) {
                 m.step_times_s = {0.5, 0.5};
               })),
               "risk_map.step_times_s: must be non-empty and strictly increasing");
  EXPECT_PRED2(contains, (broken([](msg::RiskMap& m) {
                 m.step_times_s = {1.0, 0.5};
               })),
               "risk_map.step_times_s: must be non-empty and strictly increasing");
  EXPECT_PRED2(contains, (broken([](msg::RiskMap& m) {
                 m.step_times_s = {0.5, kNaN};
               })),
               "risk_map.step_times_s[1]");
  EXPECT_PRED2(contains, (broken([](msg::RiskMap& m) {
                 m.rows = 0;
                 m.cells_f32.clear();
               })),
               "risk_map.rows");
  EXPECT_PRED2(contains, (broken([](msg::RiskMap& m) { m.origin_y_m = kInf; })),
               "risk_map.origin_y_m");
  EXPECT_PRED2(contains,
               (broken([](msg::RiskMap& m) { m.encoding = static_cast<msg::CellEncoding>(7); })),
               "risk_map.encoding");
  msg::RiskMap zero_scale = to_u16(good);
  zero_scale.scale = 0.0;
  EXPECT_PRED2(contains, (construction_error(zero_scale)), "risk_map.scale");

  msg::Pose3 bad_pose;
  bad_pose.yaw_rad = kNaN;
  EXPECT_EQ(construction_error(good, bad_pose), "frame_pose: non-finite");
  bad_pose = {};
  bad_pose.x_m = kInf;
  EXPECT_EQ(construction_error(good, bad_pose), "frame_pose: non-finite");
  EXPECT_PRED2(contains, (construction_error(good, {}, kNaN)), "plan_start_offset_s");
  EXPECT_PRED2(contains, (construction_error(good, {}, 0.0, {.non_finite_value = 0.0})),
               "options.non_finite_value");
  EXPECT_PRED2(contains, (construction_error(good, {}, 0.0, {.non_finite_value = kNaN})),
               "options.non_finite_value");

  msg::RiskMap all_nan = good;
  all_nan.cells_f32.assign(all_nan.cells_f32.size(), std::numeric_limits<float>::quiet_NaN());
  EXPECT_PRED2(contains, (construction_error(all_nan)), "risk_map.cells: no finite value");
  EXPECT_EQ(construction_error(all_nan, {}, 0.0, {.non_finite_value = 9.0}), "(no exception)");
}

}  // namespace
}  // namespace cooperrisk::planner
