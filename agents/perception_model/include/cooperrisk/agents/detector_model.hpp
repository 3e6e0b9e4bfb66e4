#pragma once
// Detector error model: turns the ground truth an agent's sensor could see into the
// detections a LiDAR detector would report (misses, box errors growing with range and
// sparsity, heading flips, class confusion, scores, false positives). It stands in for
// the PCL detector (agents/perception) in large sweeps; both fill the same
// msg::DetectionFrame::detections, in the sensor frame. The formulas and defaults are
// in detector_model_config.hpp; the curves are exposed below for calibration.
//
// Input: per object, its true class and box in the SENSOR frame and its visibility:
// points on target (sim::LidarScan::participant_points of a scan of the same scene),
// an occlusion flag from the caller; the range is the box centre's horizontal distance.
//
// Random draws: two std::mt19937_64 streams seeded from DetectorModelConfig::seed
// through splitmix64 (objects = stream 0, false positives = stream 1). Per accepted
// object, in input order, the object stream makes exactly 12 draws whether or not it
// is detected: u_detect, n_x, n_y, n_z, n_yaw, u_flip, n_length, n_width, n_height,
// u_confuse, u_pick, n_score (u = one engine output, n = a Box-Muller normal from
// two). Per frame the false-positive stream draws the Poisson count (Knuth's product of
// uniforms: count + 1 outputs), then per false positive u_shape, u_range, u_azimuth,
// u_yaw, n_length, n_width, n_height, n_score. So which objects are detected does not
// shift the noise of others, and changing the false-positive rate leaves the true
// detections untouched. Rejected objects draw nothing.
//
// Threading: not thread-safe (detect() advances the generators); one per agent.

#include <cstdint>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "cooperrisk/agents/detector_model_config.hpp"
#include "cooperrisk/msg/agent_info.hpp"

namespace cooperrisk::agents {

/// One ground-truth road user as this agent's sensor sees it.
struct VisibleObject {
  msg::ObjectClass object_class = msg::ObjectClass::kCar;
  /// True box in the sensor frame (x forward, y left, z up) [m, rad]; sizes >= 0.
  msg::Box3 box;
  /// LiDAR returns on the object in this sweep.
  std::uint32_t points_on_target = 0;
  /// Partly hidden behind another object or an occluder (the caller decides).
  bool occluded = false;
};

/// Detections of one frame with where each came from.
struct ModelDetections {
  /// True detections in input order, then the false positives.
  std::vector<msg::Detection> detections;
  /// Per detection: the index of its object in the input, or -1 for a false positive.
  std::vector<std::int64_t> truth_index;
};

/// Counts since construction (objects_missed includes those below min_points).
struct DetectorModelCounters {
  std::uint64_t frames = 0;
  std::uint64_t objects = 0;
  std::uint64_t objects_detected = 0;
  std::uint64_t objects_missed = 0;
  std::uint64_t objects_rejected = 0;
  std::uint64_t false_positives = 0;
  std::uint64_t class_confusions = 0;
  bool operator==(const DetectorModelCounters&) const = default;
};

/// Detection probability of an object with `points` points at horizontal range
/// `range_m` (formula: DetectionProbabilityConfig).
[[nodiscard]] double detection_probability(const DetectionProbabilityConfig& config,
                                           std::uint32_t points, double range_m, bool occluded);

/// Standard deviation of each of the x and y centre errors [m] (BoxNoiseConfig).
[[nodiscard]] double center_stddev_m(const BoxNoiseConfig& config, std::uint32_t points,
                                     double range_m, bool occluded);

/// Standard deviation of the heading error, flips aside [rad] (BoxNoiseConfig).
[[nodiscard]] double heading_stddev_rad(const BoxNoiseConfig& config, std::uint32_t points,
                                        bool occluded);

/// Relative standard deviation of each size (BoxNoiseConfig).
[[nodiscard]] double size_rel_stddev(const BoxNoiseConfig& config, std::uint32_t points,
                                     bool occluded);

/// Score before its noise and clamping (ModelScoreConfig).
[[nodiscard]] double mean_score(const ModelScoreConfig& config, std::uint32_t points);

/// The similar class a confusion turns `c` into, given a uniform `u` in [0, 1):
/// car -> truck; truck -> car or bus; bus -> truck; pedestrian -> cyclist; cyclist ->
/// pedestrian or motorcycle; motorcycle -> cyclist; unknown stays unknown.
[[nodiscard]] msg::ObjectClass confused_class(msg::ObjectClass c, double u);

class DetectorErrorModel {
 public:
  /// Throws std::invalid_argument with validate()'s message when the config is unusable
  /// (start-up only).
  explicit DetectorErrorModel(const DetectorModelConfig& config);

  /// The detections of one frame. `out` is overwritten (its capacity reused). An object
  /// with a non-finite box or a negative size is skipped and counted; `error`, if
  /// given, receives a message naming the first one ("" when there is none).
  void detect(std::span<const VisibleObject> truth, ModelDetections& out,
              std::string* error = nullptr);

  /// detect() without provenance.
  [[nodiscard]] std::vector<msg::Detection> detect(std::span<const VisibleObject> truth);

  [[nodiscard]] const DetectorModelConfig& config() const { return config_; }
  [[nodiscard]] const DetectorModelCounters& counters() const { return counters_; }

 private:
  void add_false_positives(ModelDetections& out);

  DetectorModelConfig config_;
  std::mt19937_64 object_rng_;
  std::mt19937_64 fp_rng_;
  DetectorModelCounters counters_;
};

}  // namespace cooperrisk::agents
