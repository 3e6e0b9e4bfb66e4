#pragma once
// The Kalman filter of one track in the world's ground plane (BEV), for the motion
// model the tracker is configured with (TrackerConfig::motion_model):
//
//   cv   : linear KF on s = (x, y, vx, vy) with white-noise acceleration, plus a second
//          linear KF on (yaw, yaw_rate) with white-noise yaw acceleration;
//   ctrv : extended KF on s = (x, y, v, yaw, yaw_rate), constant turn rate and speed.
//
// Measurements are a detection's centre (x, y), its heading and, when the detection
// has one, its velocity (vx, vy). Box fitting cannot tell front from back, so a
// measured heading more than 90 deg from the track's is turned by 180 deg before the
// update; and when the track moves faster than heading_from_velocity_min_speed_mps its
// heading is kept within 90 deg of its velocity (ctrv: a clearly negative speed flips
// yaw and speed), so that a track born backwards is corrected by its own motion.
// Equations: fusion_server/tracking/README.md.
//
// Frame: world (level, ENU), metres, radians, seconds; stamps int64 ns.
// Threading: a plain value; not synchronised.

#include <array>
#include <cstdint>

#include "cooperrisk/fusion/tracker_config.hpp"
#include "cooperrisk/msg/geometry.hpp"

namespace cooperrisk::fusion {

/// One fused detection as the tracker takes it, in the world frame.
struct TrackInput {
  msg::ObjectClass object_class = msg::ObjectClass::kUnknown;
  float score = 0.0F;         ///< confidence in [0, 1]
  msg::Box3 box;              ///< world frame
  bool has_velocity = false;  ///< vx/vy are meaningful only when set
  double vx_mps = 0.0;        ///< world frame
  double vy_mps = 0.0;
  bool operator==(const TrackInput&) const = default;
};

/// How well a measured centre fits the predicted one.
struct PositionFit {
  double mahalanobis2 = 0.0;  ///< r^T S^-1 r with S = H P H^T + R (2 dof)
  double log_det_s = 0.0;     ///< ln det S: d^2 + ln det S is the Gaussian NLL up to a constant
};

class MotionFilter {
 public:
  /// A filter at `first`'s centre and heading at `stamp_ns`. The velocity starts from
  /// the detection's when it has one (with measurement_noise.velocity_mps), else at
  /// zero with initial_speed_stddev_mps; the yaw rate at zero. `config` should pass
  /// validate(); the filter copies what it needs.
  MotionFilter(const TrackerConfig& config, const TrackInput& first, std::int64_t stamp_ns);

  /// Moves the state and its covariance to `stamp_ns`; a stamp not after the current
  /// one changes nothing.
  void predict(std::int64_t stamp_ns);

  /// Updates with a measurement taken at the current stamp (call predict() first).
  /// Returns true when the measured heading was flipped by 180 deg.
  bool update(const TrackInput& measurement);

  /// The fit of a measured centre to the current (predicted) centre.
  [[nodiscard]] PositionFit position_fit(double x_m, double y_m) const;

  [[nodiscard]] std::int64_t stamp_ns() const { return stamp_ns_; }
  [[nodiscard]] double x_m() const { return s_[0]; }
  [[nodiscard]] double y_m() const { return s_[1]; }
  [[nodiscard]] double vx_mps() const;
  [[nodiscard]] double vy_mps() const;
  [[nodiscard]] double yaw_rad() const;
  [[nodiscard]] double yaw_rate_radps() const;
  /// Covariance of (x, y, vx, vy), 4x4 row-major (ctrv: mapped through the Jacobian of
  /// (v cos yaw, v sin yaw)).
  [[nodiscard]] std::array<double, 16> covariance() const;
  [[nodiscard]] MotionModel model() const { return model_; }

 private:
  struct Noise {
    double accel_psd = 0.0;
    double yaw_accel_psd = 0.0;
    double position_var = 0.0;
    double heading_var = 0.0;
    double velocity_var = 0.0;
    double flip_speed = 0.0;
  };

  void predict_cv(double dt);
  void predict_ctrv(double dt);
  void update_cv(const TrackInput& m, double measured_yaw);
  void update_ctrv(const TrackInput& m, double measured_yaw);
  void align_heading_with_velocity();

  MotionModel model_;
  Noise noise_;
  std::int64_t stamp_ns_;
  /// cv: (x, y, vx, vy, unused); ctrv: (x, y, v, yaw, yaw_rate).
  std::array<double, 5> s_{};
  /// Row-major; cv uses the leading 4x4 (16 values), ctrv all 5x5.
  std::array<double, 25> p_{};
  /// cv only: (yaw, yaw_rate) and its 2x2 covariance.
  std::array<double, 2> yaw_s_{};
  std::array<double, 4> yaw_p_{};
};

}  // namespace cooperrisk::fusion
