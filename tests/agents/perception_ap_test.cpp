// Single-agent AP@0.5 of the LiDAR detector and of the calibrated detector error model
// on every shipped generated scenario: each V2X agent (2 CAVs, 2 roadside units) scans
// the world with sim/lidar at t = 0, 5, ..., 30 s; the PCL detector detects (with and
// without the static map), and the error model (DetectorModelConfig{} for CAVs,
// DetectorModelConfig::roadside() for RSUs) detects from the same ground truth, points
// on target and occlusion flags (sim::participant_visibility). Both are scored against
// the ground truth within 50 m of the sensor (REFERENCE.md section 4, global score
// sort, BEV IoU in the world frame). Prints the numbers (agents/perception/README.md,
// agents/perception_model/README.md and docs/performance.md quote them), asserts sane
// bounds for the PCL detector, the model's AP within a tolerance of the PCL's per agent
// kind, and that the shipped model defaults are consistent with a fit on these scans.
//
// Ground truth, three variants (calibration::GroundTruthSet): objects within range with
// >= 5 LiDAR points (fewer: "don't care"), every object within range, and vehicles with
// points. Parked cars are map occluders, not world objects: "don't care" everywhere.
// The agent's own vehicle is left out.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "cooperrisk/agents/detector_model.hpp"
#include "cooperrisk/agents/detector_model_fit.hpp"
#include "cooperrisk/eval/average_precision.hpp"
#include "detector_calibration.hpp"

namespace cooperrisk::agents {
namespace {

namespace fs = std::filesystem;
using calibration::CalibrationData;
using calibration::GroundTruthSet;

// The ticks: every 5 s over the calibration's 30 s (the traffic fills up over the first
// 10 s, so earlier ticks alone under-represent dense scenes).
const std::vector<double> kTimes{0.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0};
// Model runs per scan: the model's AP is then a mean over 4 noise draws, so the
// comparison is dominated by the PCL's sample, not the model's.
constexpr int kModelRepetitions = 4;
// |AP(model) - AP(PCL)| allowed per agent kind, pooled over the scenarios, on the
// "GT with >= 5 points" set. Measured (README, "Calibration"): CAV -0.02 over 31
// ticks; RSU -0.10, because the model's boxes that miss IoU 0.5 keep high scores while
// the PCL's (partial views) come with low ones.
constexpr double kCavApTolerance = 0.05;
constexpr double kRsuApTolerance = 0.12;

struct Tally {
  std::vector<eval::ApFrame> with_points;
  std::vector<eval::ApFrame> all_in_range;
  std::vector<eval::ApFrame> vehicles;
  double detect_ms = 0.0;
  int scans = 0;

  void add(const calibration::ScanRecord& scan, const std::vector<msg::Detection>& dets) {
    with_points.push_back(calibration::ap_frame(scan, dets, GroundTruthSet::kWithPoints));
    all_in_range.push_back(calibration::ap_frame(scan, dets, GroundTruthSet::kAllInRange));
    vehicles.push_back(calibration::ap_frame(scan, dets, GroundTruthSet::kVehicles));
  }
};

void print(const std::string& name, const Tally& t) {
  const auto line = [&](const char* gt, const std::vector<eval::ApFrame>& frames) {
    const eval::ApResult r = eval::average_precision(frames);
    eval::ApConfig per_frame;
    per_frame.score_order = eval::ScoreOrder::kPerFrame;
    const eval::ApResult p = eval::average_precision(frames, per_frame);
    std::printf(
        "%-16s %-22s frames %3zu  GT %4zu  TP %4zu  FP %4zu  AP@0.5 %.3f (per-frame order "
        "%.3f)\n",
        name.c_str(), gt, frames.size(), r.ground_truth, r.true_positives, r.false_positives,
        r.ap.value_or(0.0), p.ap.value_or(0.0));
  };
  line("GT with >= 5 points", t.with_points);
  line("GT all within 50 m", t.all_in_range);
  line("vehicles, >= 5 points", t.vehicles);
  if (t.scans > 0) {
    std::printf("%-16s detect %.1f ms per scan (mean of %d, wall clock, this test's build)\n",
                name.c_str(), t.detect_ms / t.scans, t.scans);
  }
}

double ap(const std::vector<eval::ApFrame>& frames) {
  return eval::average_precision(frames).ap.value_or(0.0);
}

// The scans of the test, made once for all tests of this file.
const CalibrationData& data() {
  static const CalibrationData d = calibration::collect(
      calibration::generated_scenarios(COOPERRISK_SCENARIO_DIR), kTimes, {}, true);
  return d;
}

DetectorModelConfig shipped(bool roadside) {
  return roadside ? DetectorModelConfig::roadside() : DetectorModelConfig{};
}

TEST(PerceptionApTest, SingleAgentApOnTheShippedScenarios) {
  const auto scenarios = calibration::generated_scenarios(COOPERRISK_SCENARIO_DIR);
  ASSERT_GE(scenarios.size(), 6U);
  const CalibrationData& d = data();
  // "cav", "rsu": PCL with the static map; "... no map": without; "... model": the
  // calibrated error model. Per scenario: "<scenario> cav|rsu [model]".
  std::map<std::string, Tally> tallies;
  DetectorErrorModel cav_model(shipped(false));
  DetectorErrorModel rsu_model(shipped(true));
  for (const calibration::ScanRecord& scan : d.scans) {
    const std::string kind = scan.roadside ? "rsu" : "cav";
    for (const std::string& key : {kind, scan.scenario + " " + kind}) {
      Tally& pcl = tallies[key];
      pcl.add(scan, scan.pcl_world);
      pcl.detect_ms += scan.detect_ms;
      ++pcl.scans;
    }
    tallies[kind + " no map"].add(scan, scan.pcl_no_map_world);
    for (int r = 0; r < kModelRepetitions; ++r) {
      const auto dets =
          calibration::model_detections(scan.roadside ? rsu_model : cav_model, scan);
      tallies[kind + " model"].add(scan, dets);
      tallies[scan.scenario + " " + kind + " model"].add(scan, dets);
    }
  }
  for (const char* name : {"cav", "cav model", "rsu", "rsu model", "cav no map", "rsu no map"}) {
    print(name, tallies[name]);
  }
  std::printf("\nAP@0.5 per scenario, GT with >= 5 points: PCL / model\n");
  for (const fs::path& p : scenarios) {
    const std::string sc = p.stem().string();
    std::printf("%-24s cav %.3f / %.3f   rsu %.3f / %.3f\n", sc.c_str(),
                ap(tallies[sc + " cav"].with_points), ap(tallies[sc + " cav model"].with_points),
                ap(tallies[sc + " rsu"].with_points), ap(tallies[sc + " rsu model"].with_points));
  }
  EXPECT_EQ(tallies["cav"].scans + tallies["rsu"].scans,
            static_cast<int>(scenarios.size() * kTimes.size()) * 4);
  EXPECT_GT(ap(tallies["cav"].with_points), 0.3);
  EXPECT_GT(ap(tallies["rsu"].with_points), 0.3);
  EXPECT_GT(ap(tallies["cav no map"].with_points), 0.3);
  EXPECT_GT(ap(tallies["rsu no map"].with_points), 0.3);
  // Sanity: more ground truth counts without the point filter, so AP cannot rise.
  EXPECT_LE(ap(tallies["cav"].all_in_range), ap(tallies["cav"].with_points));
  // The calibrated model stands in for the PCL detector: same AP within the tolerance.
  EXPECT_NEAR(ap(tallies["cav model"].with_points), ap(tallies["cav"].with_points),
              kCavApTolerance);
  EXPECT_NEAR(ap(tallies["rsu model"].with_points), ap(tallies["rsu"].with_points),
              kRsuApTolerance);
}

// The shipped defaults against a fit on these 196 scans (a subset of the calibration's
// 868): the detection curve by a likelihood-ratio test, the false-positive rate and the
// box sigmas within 4 standard errors of this sample.
TEST(PerceptionApTest, ShippedModelDefaultsAreConsistentWithAFitOnTheseScans) {
  const CalibrationData& d = data();
  const std::uint32_t min_points = LidarDetectorConfig{}.cluster.min_points;
  for (const bool roadside : {false, true}) {
    SCOPED_TRACE(roadside ? "rsu" : "cav");
    const DetectorModelConfig c = shipped(roadside);
    EXPECT_EQ(c.detection.min_points, min_points);
    const calibration::KindFit f = calibration::fit_kind(d, roadside, min_points);
    ASSERT_TRUE(f.detection.converged);
    // 2 (ll_fit - ll_shipped) ~ chi-square with 5 degrees of freedom if the shipped curve
    // is the truth; 20.5 is its 0.999 quantile.
    const auto samples = calibration::detection_samples(d, roadside);
    const double lr = 2.0 * (f.detection.log_likelihood -
                             fit::detection_log_likelihood(c.detection, samples));
    EXPECT_LT(lr, 20.5) << "detection curve";
    EXPECT_NEAR(c.false_positives.rate_per_frame, f.fp_rate, 4.0 * f.fp_rate_se + 1e-9);
    // The fitted core sigmas of this sample, before the scale that matches the share of
    // boxes below IoU 0.5 (at most 1): shipped <= fitted + 4 se.
    const double shipped_center = center_stddev_m(c.box, 100, 30.0, false);
    const double fitted_center = std::sqrt(fit::quadrature_variance(f.center, 100, 30.0, false));
    EXPECT_LE(shipped_center, fitted_center + 4.0 * (f.center.base_se + 30.0 * f.center.per_m_se));
    EXPECT_GT(shipped_center, 0.5 * fitted_center);
    EXPECT_NEAR(c.box.heading_flip_probability, f.flip_rate,
                4.0 * std::sqrt(0.25 / static_cast<double>(f.heading_samples)));
  }
}

}  // namespace
}  // namespace cooperrisk::agents
