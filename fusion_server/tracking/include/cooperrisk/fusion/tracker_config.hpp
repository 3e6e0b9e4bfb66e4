#pragma once
// Configuration of the roadside fusion server's multi-object tracker (Tracker,
// tracker.hpp): motion model, noise, gating, track life cycle, class handling and the
// history handed to the predictor (REFERENCE.md section 1: 2 s of history at 2 Hz).
//
// Config protocol: core/config.hpp (member initializers are the only defaults; the app
// layer loads YAML into this struct, this library never reads YAML). Angles are degrees
// in the config because people write them in YAML; the tracker converts once.
// The equations behind every key: fusion_server/tracking/README.md.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

namespace cooperrisk::fusion {

/// State and motion model of a track's Kalman filter.
enum class MotionModel : std::uint8_t {
  /// Constant velocity, linear KF on (x, y, vx, vy); yaw and yaw rate in a second
  /// linear KF of their own (white yaw acceleration).
  kCv,
  /// Constant turn rate and velocity, extended KF on (x, y, v, yaw, yaw_rate).
  kCtrv,
};
constexpr auto enum_names(MotionModel /*unused*/) {
  return std::array{std::pair{MotionModel::kCv, std::string_view("cv")},
                    std::pair{MotionModel::kCtrv, std::string_view("ctrv")}};
}

/// Which tests a (track, detection) pair must pass besides the centre distance.
enum class TrackGateMode : std::uint8_t {
  kMahalanobis,  ///< squared Mahalanobis distance of the centre <= mahalanobis_chi2
  kIou,          ///< BEV IoU with the predicted box >= min_iou
  kBoth,         ///< both of the above
  kEither,       ///< at least one of the above
};
constexpr auto enum_names(TrackGateMode /*unused*/) {
  return std::array{std::pair{TrackGateMode::kMahalanobis, std::string_view("mahalanobis")},
                    std::pair{TrackGateMode::kIou, std::string_view("iou")},
                    std::pair{TrackGateMode::kBoth, std::string_view("both")},
                    std::pair{TrackGateMode::kEither, std::string_view("either")}};
}

/// Which detection classes may update a track of a given class. kUnknown on either
/// side is compatible with everything under every rule.
enum class TrackClassRule : std::uint8_t {
  kAny,  ///< no restriction (a mismatch only costs classes.mismatch_cost)
  /// Within a group: vehicles {car, truck, bus}; vulnerable road users {pedestrian,
  /// cyclist, motorcycle} (the confusions a detector makes, detector_model.hpp).
  kCompatible,
  kSame,  ///< the same class only
};
constexpr auto enum_names(TrackClassRule /*unused*/) {
  return std::array{std::pair{TrackClassRule::kAny, std::string_view("any")},
                    std::pair{TrackClassRule::kCompatible, std::string_view("compatible")},
                    std::pair{TrackClassRule::kSame, std::string_view("same")}};
}

/// Continuous white-noise process model (spectral densities).
struct TrackProcessNoiseConfig {
  /// Acceleration spectral density q_a [m^2/s^3]: the velocity variance grows by
  /// q_a * dt per axis (CV) or along the heading (CTRV; also across it for position).
  double accel_psd_m2ps3 = 2.0;
  /// Yaw acceleration spectral density q_w [rad^2/s^3]: the yaw-rate variance grows by
  /// q_w * dt.
  double yaw_accel_psd_rad2ps3 = 0.2;

  template <class V>
  void visit_config(V& v) {
    v("accel_psd_m2ps3", accel_psd_m2ps3, "acceleration spectral density [m^2/s^3]");
    v("yaw_accel_psd_rad2ps3", yaw_accel_psd_rad2ps3,
      "yaw acceleration spectral density [rad^2/s^3]");
  }
};

/// Standard deviations of the fused detections the tracker is fed.
struct TrackMeasurementNoiseConfig {
  /// Box centre, per axis [m].
  double position_m = 0.5;
  /// Box heading after the flip to the track's direction [deg].
  double heading_deg = 5.0;
  /// Velocity per axis, for detections with has_velocity [m/s].
  double velocity_mps = 1.0;

  template <class V>
  void visit_config(V& v) {
    v("position_m", position_m, "std dev of a detection's centre, per axis [m]");
    v("heading_deg", heading_deg, "std dev of a detection's heading [deg]");
    v("velocity_mps", velocity_mps, "std dev of a detection's velocity, per axis [m/s]");
  }
};

/// Which (track, detection) pairs may be associated at all.
struct TrackGatingConfig {
  TrackGateMode mode = TrackGateMode::kMahalanobis;
  /// Gate on the squared Mahalanobis distance of the centre (2 dof): 13.8 = 99.9 %.
  double mahalanobis_chi2 = 13.8;
  /// Minimum BEV IoU with the predicted box, for modes iou, both and either.
  double min_iou = 0.1;
  /// Centre distance above which a pair is never associated, whatever the mode [m].
  double max_distance_m = 5.0;

  template <class V>
  void visit_config(V& v) {
    v("mode", mode, "mahalanobis, iou, both or either");
    v("mahalanobis_chi2", mahalanobis_chi2, "gate on the squared Mahalanobis distance (2 dof)");
    v("min_iou", min_iou, "minimum BEV IoU with the predicted box (iou, both, either)");
    v("max_distance_m", max_distance_m,
      "centre distance above which pairs are never associated [m]");
  }
};

struct TrackClassConfig {
  TrackClassRule rule = TrackClassRule::kCompatible;
  /// Added to the association cost of an allowed pair whose classes differ.
  double mismatch_cost = 4.0;

  template <class V>
  void visit_config(V& v) {
    v("rule", rule, "any, compatible (vehicles / vulnerable road users) or same");
    v("mismatch_cost", mismatch_cost, "cost added to an allowed pair of different classes");
  }
};

/// Everything the tracker of one ego view needs.
struct TrackerConfig {
  MotionModel motion_model = MotionModel::kCv;
  TrackProcessNoiseConfig process_noise;
  TrackMeasurementNoiseConfig measurement_noise;
  /// Prior std dev of a new track's velocity per axis (CV) or speed (CTRV), when the
  /// first detection carries none [m/s].
  double initial_speed_stddev_mps = 8.0;
  /// Prior std dev of a new track's yaw rate [deg/s].
  double initial_yaw_rate_stddev_degps = 30.0;
  TrackGatingConfig gating;
  TrackClassConfig classes;
  /// Hits (associated detections, the first included) that confirm a track, >= 1.
  std::uint32_t birth_hits = 3;
  /// Consecutive misses that delete a confirmed track, >= 1 (a tentative track dies at
  /// its first miss). 12 at 10 Hz coasts through a 1 s occlusion (10 missed ticks).
  std::uint32_t death_misses = 12;
  /// Detections below this score update tracks but start none.
  double birth_min_score = 0.0;
  /// An unassociated detection overlapping an existing track's box by more than this
  /// BEV IoU starts no track (a duplicate, not a new object).
  double birth_max_iou = 0.3;
  /// Weight of a new detection in the exponential smoothing of the box sizes and z.
  double size_alpha = 0.2;
  /// Weight of a new detection's score in the track score's exponential smoothing.
  double score_alpha = 0.3;
  /// Factor on the track score per missed update.
  double coast_score_decay = 0.9;
  /// Above this speed the track heading is kept within 90 deg of the velocity
  /// direction (CTRV: a negative speed below minus this flips the state) [m/s].
  double heading_from_velocity_min_speed_mps = 1.5;
  /// Window of the finite difference of the filtered velocity giving ax, ay [s].
  double accel_window_s = 0.5;
  /// History sampling period and length (REFERENCE section 1: 0.5 s and 2 s) [s].
  double history_period_s = 0.5;
  double history_length_s = 2.0;
  /// A history sample up to this far outside the recorded span takes the end state
  /// (half a 10 Hz tick) [s].
  double history_tolerance_s = 0.05;
  /// velocity_at(): centre distance within which a confirmed track is returned [m].
  double velocity_lookup_gate_m = 3.0;

  template <class V>
  void visit_config(V& v) {
    v("motion_model", motion_model, "cv (constant velocity) or ctrv (constant turn rate)");
    v("process_noise", process_noise, "white-noise process model");
    v("measurement_noise", measurement_noise, "std devs of the fused detections");
    v("initial_speed_stddev_mps", initial_speed_stddev_mps,
      "prior std dev of a new track's velocity per axis / speed [m/s]");
    v("initial_yaw_rate_stddev_degps", initial_yaw_rate_stddev_degps,
      "prior std dev of a new track's yaw rate [deg/s]");
    v("gating", gating, "which track-detection pairs may be associated");
    v("classes", classes, "class compatibility of associations");
    v("birth_hits", birth_hits, "hits that confirm a track");
    v("death_misses", death_misses, "consecutive misses that delete a confirmed track");
    v("birth_min_score", birth_min_score, "minimum detection score to start a track");
    v("birth_max_iou", birth_max_iou, "no birth over an existing track with a larger BEV IoU");
    v("size_alpha", size_alpha, "weight of a new detection in the box size smoothing");
    v("score_alpha", score_alpha, "weight of a new detection in the score smoothing");
    v("coast_score_decay", coast_score_decay, "factor on the track score per missed update");
    v("heading_from_velocity_min_speed_mps", heading_from_velocity_min_speed_mps,
      "speed above which the heading follows the velocity direction [m/s]");
    v("accel_window_s", accel_window_s, "finite-difference window of the acceleration [s]");
    v("history_period_s", history_period_s, "history sampling period [s]");
    v("history_length_s", history_length_s, "history length [s]");
    v("history_tolerance_s", history_tolerance_s,
      "how far outside the recorded span a sample takes the end state [s]");
    v("velocity_lookup_gate_m", velocity_lookup_gate_m,
      "velocity_at(): centre distance within which a track is returned [m]");
  }
};

/// The first problem with `config` as "tracker.<key> = <value>, expected <range>", or
/// nullopt when the config is usable.
[[nodiscard]] std::optional<std::string> validate(const TrackerConfig& config);

}  // namespace cooperrisk::fusion
