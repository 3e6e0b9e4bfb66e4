// Risk maps (Eq. 10): empty and degenerate inputs, rejected predictions, the truncation
// bound, the uint16 round trip and a golden two-participant map against a per-cell Monte
// Carlo computed here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "cooperrisk/risk/risk_map_builder.hpp"
#include "risk_test_support.hpp"

namespace cooperrisk::risk {
namespace {

// One object moving at constant velocity, `modes` modes that fan out by `spread_rad`,
// sigma growing 0.3 m per second; steps 0.5 ... 3.0 s.
msg::ObjectPrediction moving_object(std::uint32_t id, double x, double y, double heading,
                                    double speed, int modes, double spread_rad = 0.15) {
  msg::ObjectPrediction object;
  object.track_id = id;
  object.object_class = msg::ObjectClass::kCar;
  for (int j = 0; j < modes; ++j) {
    msg::PredictedMode mode;
    mode.weight = 1.0 / modes;
    const double h = heading + spread_rad * (j - 0.5 * (modes - 1));
    for (int k = 1; k <= 6; ++k) {
      const double t = 0.5 * k;
      mode.steps.push_back({t, x + speed * t * std::cos(h), y + speed * t * std::sin(h),
                            0.3 + 0.3 * t, 0.2 + 0.15 * t, 0.1, h, speed});
    }
    object.modes.push_back(mode);
  }
  return object;
}

msg::PredictionSet random_scene(int objects, int modes, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> x(-60.0, 60.0);
  std::uniform_real_distribution<double> y(-35.0, 35.0);
  std::uniform_real_distribution<double> heading(-3.1, 3.1);
  std::uniform_real_distribution<double> speed(0.0, 12.0);
  msg::PredictionSet set;
  set.ego_id = "cav1";
  for (int i = 0; i < objects; ++i) {
    set.objects.push_back(moving_object(static_cast<std::uint32_t>(i), x(rng), y(rng), heading(rng),
                                        speed(rng), modes));
  }
  return set;
}

RiskMapConfig coarse_grid(double truncation) {
  RiskMapConfig m;
  m.origin_x_m = -60.0;
  m.origin_y_m = -36.0;
  m.cell_size_m = 2.0;
  m.cols = 60;
  m.rows = 36;
  m.truncation_fraction = truncation;
  return m;
}

const EgoState kEgo{0.0, 0.0, 0.0, 8.0};

TEST(RiskMapTest, ZeroParticipantsGiveAZeroMapWithTheGridOfTheConfig) {
  RiskMapBuilder builder(RiskFieldConfig{}, RiskMapConfig{});
  msg::PredictionSet empty;
  empty.ego_id = "cav1";
  empty.stamp_ns = 42;
  empty.capture_stamp_ns = 40;
  const RiskMapResult r = builder.build(empty, kEgo);
  EXPECT_TRUE(r.rejected.empty());
  EXPECT_EQ(r.map.ego_id, "cav1");
  EXPECT_EQ(r.map.stamp_ns, 42);
  EXPECT_EQ(r.map.capture_stamp_ns, 40);
  EXPECT_EQ(r.map.cols, 282U);
  EXPECT_EQ(r.map.rows, 160U);
  EXPECT_EQ(r.map.step_times_s, (std::vector<double>{0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0}));
  ASSERT_EQ(r.map.cells_f32.size(), r.map.declared_cells());
  EXPECT_TRUE(std::all_of(r.map.cells_f32.begin(), r.map.cells_f32.end(),
                          [](float v) { return v == 0.0F; }));
}

TEST(RiskMapTest, AWeightZeroModeContributesNothing) {
  RiskMapBuilder builder(RiskFieldConfig{}, coarse_grid(1e-3));
  msg::PredictionSet set = random_scene(3, 2, 5);
  const std::vector<double> before = decode_cells(builder.build(set, kEgo).map);
  msg::ObjectPrediction& object = set.objects[1];
  object.modes.push_back(moving_object(99, 0.0, 0.0, 0.0, 3.0, 1).modes[0]);
  object.modes.back().weight = 0.0;
  const RiskMapResult after = builder.build(set, kEgo);
  EXPECT_TRUE(after.rejected.empty());
  EXPECT_EQ(decode_cells(after.map), before);
}

TEST(RiskMapTest, NonFinitePredictionsAreRejectedNamingObjectModeStepAndField) {
  struct Bad {
    const char* message;
    void (*spoil)(msg::ObjectPrediction&);
  };
  const Bad bad[] = {
      {"object 1 (index 1) mode 1 step 2: x_m = nan, expected a finite number",
       [](msg::ObjectPrediction& o) { o.modes[1].steps[2].x_m = std::nan(""); }},
      {"object 1 (index 1) mode 0 step 5: speed_mps = inf, expected a finite number",
       [](msg::ObjectPrediction& o) {
         o.modes[0].steps[5].speed_mps = std::numeric_limits<double>::infinity();
       }},
      {"object 1 (index 1) mode 1 step 0: sigma_y_m = 0, expected finite and > 0",
       [](msg::ObjectPrediction& o) { o.modes[1].steps[0].sigma_y_m = 0.0; }},
      {"object 1 (index 1) mode 0 step 3: rho = 1, expected in (-1, 1)",
       [](msg::ObjectPrediction& o) { o.modes[0].steps[3].rho = 1.0; }},
      {"object 1 (index 1) mode 1: weight = 1.5, expected in [0, 1]",
       [](msg::ObjectPrediction& o) { o.modes[1].weight = 1.5; }},
      {"object 1 (index 1) mode 0 step 1: t_s = 0.5, expected finite, >= 0 and above the "
       "previous step",
       [](msg::ObjectPrediction& o) { o.modes[0].steps[1].t_s = 0.5; }},
  };
  RiskMapBuilder builder(RiskFieldConfig{}, coarse_grid(1e-3));
  msg::PredictionSet good = random_scene(3, 2, 9);
  msg::PredictionSet without = good;
  without.objects.erase(without.objects.begin() + 1);
  const std::vector<double> expected = decode_cells(builder.build(without, kEgo).map);
  for (const Bad& b : bad) {
    msg::PredictionSet set = good;
    b.spoil(set.objects[1]);
    const RiskMapResult r = builder.build(set, kEgo);
    ASSERT_EQ(r.rejected.size(), 1U) << b.message;
    EXPECT_EQ(r.rejected[0], b.message);
    // The object is left out, nothing non-finite reaches the map.
    EXPECT_EQ(decode_cells(r.map), expected) << b.message;
  }
}

TEST(RiskMapTest, UntruncatedMapMatchesTheStraightforwardOneOnAnyThreadCount) {
  const RiskFieldConfig field_config;
  const msg::PredictionSet set = random_scene(12, 3, 21);
  const ModeTracks tracks = make_mode_tracks(set, field_config);
  RiskMapConfig one = coarse_grid(0.0);
  one.threads = 1;
  RiskMapConfig two = one;
  two.threads = 2;
  RiskMapBuilder single(field_config, one);
  RiskMapBuilder dual(field_config, two);
  const std::vector<float> a = single.fill(tracks, kEgo);
  EXPECT_EQ(dual.fill(tracks, kEgo), a);  // bit-identical: same summation order per cell
  const std::vector<double> reference = reference_risk_grid(single.field(), one, tracks, kEgo);
  ASSERT_EQ(reference.size(), a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a[i], reference[i], 1e-5 * reference[i]) << "cell " << i;
  }
}

// The largest |truncated - straightforward| over the map as a fraction of its step's
// truncation_error_bound; fails the test on the first cell beyond the bound.
double worst_fraction_of_bound(const RiskFieldConfig& field_config, const RiskMapConfig& grid,
                               const ModeTracks& tracks) {
  RiskMapBuilder builder(field_config, grid);
  const std::vector<float> truncated = builder.fill(tracks, kEgo);
  const std::vector<double> full = reference_risk_grid(builder.field(), grid, tracks, kEgo);
  const std::size_t per_step = std::size_t{grid.rows} * grid.cols;
  double worst = 0.0;
  for (std::size_t step = 0; step < grid.step_times_s.size(); ++step) {
    const double bound = truncation_error_bound(builder.field(), grid, tracks, kEgo, step);
    for (std::size_t i = step * per_step; i < (step + 1) * per_step; ++i) {
      const double error = std::abs(truncated[i] - full[i]);
      // Float cells: 1e-5 relative on top of the truncation bound.
      EXPECT_LE(error, bound + 1e-5 * full[i])
          << "tau " << grid.truncation_fraction << " step " << step << " cell " << i;
      if (error > bound + 1e-5 * full[i]) return error / bound;
      worst = std::max(worst, error / bound);
    }
  }
  return worst;
}

// The bound holds whatever decides it: the Taylor model (fast) or V at the mean (exact)
// beyond the direct zone, and the bilinear interpolation of the coarse lattice on top.
TEST(RiskMapTest, TruncationErrorStaysWithinItsBound) {
  const RiskFieldConfig fast;
  RiskFieldConfig exact;
  exact.expectation = ExpectationMethod::kExact;
  const ModeTracks tracks = make_mode_tracks(random_scene(20, 3, 33), fast);
  for (const double tau : {1e-3, 2e-2, 1e-1}) {
    // The truncation really acted (the bound is not vacuous).
    EXPECT_GT(worst_fraction_of_bound(fast, coarse_grid(tau), tracks), 1e-3) << "tau " << tau;
  }
  const ModeTracks few = make_mode_tracks(random_scene(8, 3, 34), exact);
  for (const double tau : {3e-3, 1e-1}) {
    EXPECT_GT(worst_fraction_of_bound(exact, coarse_grid(tau), few), 1e-4) << "exact, tau " << tau;
  }
}

// The default 0.5 m grid, where the lattice spacing is 4 cells and most cells of most
// modes come from the interpolation, at the default tau and at a large one.
TEST(RiskMapTest, TruncationErrorStaysWithinItsBoundOnTheDefaultGrid) {
  const RiskFieldConfig fast;
  const ModeTracks tracks = make_mode_tracks(random_scene(16, 3, 35), fast);
  for (const double tau : {3e-3, 5e-2}) {
    RiskMapConfig grid;
    grid.truncation_fraction = tau;
    grid.step_times_s = {0.0, 1.5, 3.0};
    EXPECT_GT(worst_fraction_of_bound(fast, grid, tracks), 1e-4) << "tau " << tau;
  }
}

TEST(RiskMapTest, TruncatedMapIsBitIdenticalOnOneAndTwoThreads) {
  const RiskFieldConfig field_config;
  const ModeTracks tracks = make_mode_tracks(random_scene(30, 4, 36), field_config);
  RiskMapConfig one;
  one.threads = 1;
  RiskMapConfig two = one;
  two.threads = 2;
  RiskMapBuilder single(field_config, one);
  RiskMapBuilder dual(field_config, two);
  const std::vector<float> a = single.fill(tracks, kEgo);
  EXPECT_EQ(dual.fill(tracks, kEgo), a);
  EXPECT_EQ(single.fill(tracks, kEgo), a);  // the reused scratch leaves no trace
}

TEST(RiskMapTest, Uint16RoundTripErrorIsAtMostHalfTheScale) {
  RiskMapConfig grid = coarse_grid(1e-3);
  RiskMapBuilder as_float(RiskFieldConfig{}, grid);
  grid.encoding = MapEncoding::kUint16;
  RiskMapBuilder as_u16(RiskFieldConfig{}, grid);
  const msg::PredictionSet set = random_scene(10, 3, 44);
  const msg::RiskMap f = as_float.build(set, kEgo).map;
  const msg::RiskMap q = as_u16.build(set, kEgo).map;
  ASSERT_EQ(q.encoding, msg::CellEncoding::kUint16);
  ASSERT_EQ(q.cells_u16.size(), f.cells_f32.size());
  EXPECT_TRUE(q.cells_f32.empty());
  const float max_value = *std::max_element(f.cells_f32.begin(), f.cells_f32.end());
  EXPECT_DOUBLE_EQ(q.scale, max_value / 65535.0);
  const std::vector<double> decoded = decode_cells(q);
  for (std::size_t i = 0; i < decoded.size(); ++i) {
    EXPECT_LE(std::abs(decoded[i] - f.cells_f32[i]), 0.5 * q.scale * (1 + 1e-12)) << i;
  }
  EXPECT_EQ(*std::max_element(q.cells_u16.begin(), q.cells_u16.end()), 65535);
  // An all-zero map keeps scale 1 (no division by zero).
  EXPECT_EQ(as_u16.build(msg::PredictionSet{}, kEgo).map.scale, 1.0);
}

// Golden scene: a car crossing ahead from the right and a pedestrian on the left kerb,
// one and two modes, exact expectation (the golden values must hold at the centres).
msg::PredictionSet golden_scene() {
  msg::PredictionSet set;
  set.ego_id = "cav1";
  set.objects.push_back(moving_object(1, 12.0, -8.0, 1.5708, 6.0, 1));
  msg::ObjectPrediction pedestrian = moving_object(2, 6.0, 5.0, 3.1416, 1.2, 2, 0.6);
  pedestrian.object_class = msg::ObjectClass::kPedestrian;
  pedestrian.modes[0].weight = 0.75;
  pedestrian.modes[1].weight = 0.25;
  set.objects.push_back(pedestrian);
  return set;
}

TEST(RiskMapTest, GoldenMapMatchesAPerCellMonteCarlo) {
  RiskFieldConfig field_config;
  field_config.expectation = ExpectationMethod::kExact;
  RiskMapConfig grid;
  grid.origin_x_m = -4.0;
  grid.origin_y_m = -12.0;
  grid.cell_size_m = 2.0;
  grid.cols = 12;
  grid.rows = 12;
  grid.step_times_s = {0.0, 1.5, 3.0};
  grid.truncation_fraction = 0.0;  // the truncation has its own test
  RiskMapBuilder builder(field_config, grid);
  const msg::PredictionSet set = golden_scene();
  const msg::RiskMap map = builder.build(set, kEgo).map;
  const ModeTracks tracks = make_mode_tracks(set, field_config);
  ASSERT_EQ(tracks.modes.size(), 3U);
  const RiskField& field = builder.field();
  std::uint64_t seed = 1000;
  for (std::size_t s = 0; s < grid.step_times_s.size(); ++s) {
    for (std::uint32_t r = 0; r < grid.rows; ++r) {
      for (std::uint32_t c = 0; c < grid.cols; ++c) {
        const EgoState at{grid.origin_x_m + (c + 0.5) * 2.0, grid.origin_y_m + (r + 0.5) * 2.0,
                          kEgo.heading_rad, kEgo.speed_mps};
        double mc = 0.0;
        double variance = 0.0;
        for (const ModeTrack& m : tracks.modes) {
          const test::MonteCarlo one =
              test::monte_carlo(field, at, m.at(grid.step_times_s[s]), 4000, seed++);
          mc += m.weight * one.mean;
          variance += m.weight * m.weight * one.standard_error * one.standard_error;
        }
        const double value = map.cells_f32[(s * grid.rows + r) * grid.cols + c];
        // 4 standard errors of the oracle plus the quadrature and the float cells.
        EXPECT_NEAR(value, mc, 4.0 * std::sqrt(variance) + 2e-4 * mc)
            << "step " << s << " row " << r << " col " << c;
      }
    }
  }
}

}  // namespace
}  // namespace cooperrisk::risk
