#pragma once
// Calibration of the detector error model against the PCL detector on the shipped
// generated scenarios (agents/perception_model/README.md, "Calibration"): the scans,
// the matching of PCL detections to ground truth, the samples for the estimators of
// cooperrisk/agents/detector_model_fit.hpp, and the fitted config. Shared by the
// calibration program (detector_calibration_main.cpp), its test and the AP test.
//
// Per scan (one agent, one tick), as in agents_perception_ap_test: the agent's LiDAR
// (perception_test_world.hpp) scans world->objects() + the map's occluders; the PCL
// detector (default config, with the static map) detects; participant_visibility()
// gives each object's occlusion flag. Ground truth = every world object within
// kTruthRangeM of the sensor (the PCL detector's crop), the CAV itself left out.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "cooperrisk/agents/detector_model.hpp"
#include "cooperrisk/agents/detector_model_fit.hpp"
#include "cooperrisk/agents/lidar_detector.hpp"
#include "cooperrisk/eval/average_precision.hpp"
#include "cooperrisk/geometry/transform.hpp"
#include "cooperrisk/msg/agent_info.hpp"

namespace cooperrisk::agents::calibration {

/// Ground truth considered: the PCL detector's default max_range_m [m].
inline constexpr double kTruthRangeM = 80.0;
/// AP evaluation (as agents_perception_ap_test): ground truth within this horizontal
/// distance of the sensor [m], and the point count below which it is "don't care".
inline constexpr double kEvalRangeM = 50.0;
inline constexpr std::uint32_t kEvalMinPoints = 5;
/// The box-error fits use the matches at or above this BEV IoU (the AP threshold): the
/// PCL detector's errors are heavy-tailed (a partial view completed the wrong way), and
/// the gross ones would inflate Gaussian sigmas fitted to their second moments.
inline constexpr double kCoreIou = 0.5;
/// Matching gates (either suffices): BEV IoU and horizontal centre distance [m].
inline constexpr double kMatchIou = 0.1;
inline constexpr double kMatchDistanceM = 1.0;

/// The generated-world scenarios in `dir` (sorted), skipping files that are not
/// scenarios.
[[nodiscard]] std::vector<std::filesystem::path> generated_scenarios(
    const std::filesystem::path& dir);

/// Greedy one-to-one matching: the pairs (detection, truth) with BEV IoU >= kMatchIou
/// or centre distance <= kMatchDistanceM, taken in descending IoU, then ascending
/// distance, skipping pairs whose detection or truth is already taken. Returns, per
/// detection, the index of its truth or -1. Boxes in one common frame.
[[nodiscard]] std::vector<std::int64_t> match(const std::vector<msg::Box3>& detections,
                                              const std::vector<msg::Box3>& truth);

/// One scan with everything both detectors need and the AP scoring uses.
struct ScanRecord {
  std::string scenario;
  double time_s = 0.0;
  bool roadside = false;
  /// Sensor position in the world (horizontal) [m].
  double sensor_x_m = 0.0;
  double sensor_y_m = 0.0;
  geometry::Transform3 world_from_sensor;
  /// PCL detections (with the static map), world frame.
  std::vector<msg::Detection> pcl_world;
  /// PCL detections without the static map (collect(..., with_no_map = true)).
  std::vector<msg::Detection> pcl_no_map_world;
  /// Ground truth within kTruthRangeM, the CAV itself left out: the model's input
  /// (sensor frame, points on target, occlusion flag) and the same boxes in the world.
  std::vector<VisibleObject> truth;
  std::vector<msg::Box3> truth_world;
  /// Parked cars within range (map occluders, "don't care"), world frame.
  std::vector<msg::Box3> parked_world;
  double detect_ms = 0.0;
};

/// One ground-truth object of one scan and its PCL match, if any.
struct TruthRecord {
  bool roadside = false;
  msg::ObjectClass object_class = msg::ObjectClass::kCar;
  std::uint32_t points = 0;
  double range_m = 0.0;  ///< sensor frame, horizontal
  bool occluded = false;
  bool detected = false;
  /// Of the match, in the sensor frame: centre errors [m], heading error wrapped to
  /// (-pi, pi] [rad], relative size errors (detected / true - 1), class, score.
  double ex = 0.0, ey = 0.0, ez = 0.0;
  double dyaw_rad = 0.0;
  double rel_length = 0.0, rel_width = 0.0, rel_height = 0.0;
  bool class_differs = false;
  double score = 0.0;
  /// BEV IoU of the match with the truth.
  double iou = 0.0;
  /// True footprint (the heading fit uses elongated objects only).
  double length_m = 0.0, width_m = 0.0;
};

/// A PCL detection matched to neither ground truth nor a parked car.
struct FalsePositiveRecord {
  bool roadside = false;
  double range_m = 0.0;
  msg::ObjectClass object_class = msg::ObjectClass::kUnknown;
  double score = 0.0;
  double length_m = 0.0, width_m = 0.0, height_m = 0.0;
};

struct CalibrationData {
  std::vector<ScanRecord> scans;
  std::vector<TruthRecord> truth;
  std::vector<FalsePositiveRecord> false_positives;
};

/// Scans every agent of every scenario at each of `times_s` and records it (order:
/// scenario, time, agent).
[[nodiscard]] CalibrationData collect(const std::vector<std::filesystem::path>& scenarios,
                                      const std::vector<double>& times_s,
                                      const LidarDetectorConfig& pcl = {},
                                      bool with_no_map = false);

/// Which ground truth an AP frame counts (agents/perception/README.md):
/// kWithPoints: within kEvalRangeM with >= kEvalMinPoints points (fewer: "don't care");
/// kAllInRange: every object within kEvalRangeM; kVehicles: cars, trucks and buses with
/// points, against vehicle and unknown-class detections. Parked cars are "don't care"
/// in all three; detections beyond kEvalRangeM are left out.
enum class GroundTruthSet { kWithPoints, kAllInRange, kVehicles };

/// One scan's AP frame for `detections_world` (world frame).
[[nodiscard]] eval::ApFrame ap_frame(const ScanRecord& scan,
                                     const std::vector<msg::Detection>& detections_world,
                                     GroundTruthSet set);

/// The fitted model of one agent kind and the statistics behind it.
struct KindFit {
  std::size_t frames = 0;
  fit::DetectionFit detection;
  fit::QuadratureFit center;   ///< per-axis squared x/y errors [m^2]
  fit::QuadratureFit heading;  ///< squared heading errors, flips removed [deg^2]
  fit::QuadratureFit size;     ///< squared relative size errors
  double vertical_ratio = 0.0;
  /// Share of the PCL's matches below kCoreIou (the box errors are fitted on the rest).
  double share_below_core = 0.0;
  double flip_rate = 0.0;
  std::size_t heading_samples = 0;
  double class_confusion = 0.0;
  std::size_t matches = 0;
  std::size_t matches_below_min_points = 0;
  ModelScoreConfig score;
  /// False positives: per-frame rate (and its Poisson standard error), range
  /// quantiles, class shares and sizes, score moments.
  double fp_rate = 0.0;
  double fp_rate_se = 0.0;
  std::size_t fp_count = 0;
  FalsePositiveConfig false_positives;
};

/// Fits the model to the records of one kind (roadside or not); min_points of the
/// detection curve = the PCL cluster minimum.
[[nodiscard]] KindFit fit_kind(const CalibrationData& data, bool roadside,
                               std::uint32_t min_points);

/// `base` with the fitted values of `f` written in, as fitted.
[[nodiscard]] DetectorModelConfig apply(const KindFit& f, DetectorModelConfig base);

/// apply(f, base), then the share of the model's true detections below kCoreIou on the same scans (of
/// this kind) is matched to the PCL's (share_below_core): independent Gaussians break
/// the IoU more often than the PCL's correlated centre and size errors of the same
/// variance, so every centre, heading and size sigma is scaled by one factor in (0, 1]
/// found by bisection (vertical_ratio divided by it, so the z error stays as measured).
/// If the model's share is already at most the PCL's, the sigmas stay as fitted.
[[nodiscard]] DetectorModelConfig apply(const KindFit& f, DetectorModelConfig base,
                                        const CalibrationData& data, bool roadside);

/// Share of the model's true detections whose BEV IoU with their truth is < kCoreIou,
/// over the scans of one kind.
[[nodiscard]] double model_share_below_core(const DetectorModelConfig& config,
                                            const CalibrationData& data, bool roadside);

/// The samples of one kind for the estimators.
[[nodiscard]] std::vector<fit::DetectionSample> detection_samples(const CalibrationData& data,
                                                                  bool roadside);

/// The model's detections of one scan, world frame (repeat calls continue the
/// model's random streams).
[[nodiscard]] std::vector<msg::Detection> model_detections(DetectorErrorModel& model,
                                                           const ScanRecord& scan);

}  // namespace cooperrisk::agents::calibration
