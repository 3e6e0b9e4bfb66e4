#pragma once
// Spinning multi-channel LiDAR simulator: casts channels x azimuth_columns rays from
// the sensor pose into a LidarScene and returns the points in the sensor frame,
// what each point hit, and the points per participant ("points on target" for the
// detector error model). Range noise and dropout come from a caller-owned
// std::mt19937_64: the same scene, pose, config and generator state give a
// bit-identical scan.
//
// Two implementations with identical output:
//  * scan()             culls per azimuth column (each object's azimuth and
//                       elevation span as seen from the sensor, bucketed by column)
//                       and tests only those rays: a few ms for 64 x 1024 rays.
//  * scan_brute_force() tests every ray against every object; the reference the
//                       tests compare scan() with, and the benchmark baseline.
//
// Threading: a LidarSimulator is immutable after construction; scans are const and
// may run concurrently, each with its own generator and output.

#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "cooperrisk/sim/lidar_config.hpp"
#include "cooperrisk/sim/lidar_geometry.hpp"
#include "cooperrisk/sim/lidar_scene.hpp"

namespace cooperrisk::sim {

/// What a ray hit. The order is the tie-break when two surfaces are hit at exactly
/// the same distance (lower first, then the lower index in the scene).
enum class HitKind : std::uint8_t { kGround, kOccluder, kParticipant };

/// One return.
struct LidarPoint {
  /// Position in the SENSOR frame [m] (x forward, y left, z up), on the ray of
  /// (ring, column) at the noisy range.
  float x_m{0.0F};
  float y_m{0.0F};
  float z_m{0.0F};
  /// Reflectivity of the surface kind x |cos incidence|, in [0, 1].
  float intensity{0.0F};
  /// Channel, 0 = lowest elevation.
  std::uint16_t ring{0};
  /// Azimuth column, 0 = sensor +x, increasing counter-clockwise.
  std::uint16_t column{0};
  HitKind kind{HitKind::kGround};
  /// Participant id or occluder id; -1 for the ground.
  std::int64_t target_id{-1};
  bool operator==(const LidarPoint&) const = default;
};

/// The result of one revolution.
struct LidarScan {
  /// Ordered by column, then ring (the firing order).
  std::vector<LidarPoint> points;
  /// Points on each participant, index-aligned with LidarScene::participants.
  std::vector<std::uint32_t> participant_points;
  /// Points on each occluder, index-aligned with LidarScene::occluders.
  std::vector<std::uint32_t> occluder_points;
  std::uint32_t ground_points{0};
  /// Returns removed by dropout (they are not in `points` or the counts).
  std::uint32_t dropped_returns{0};
  bool operator==(const LidarScan&) const = default;
};

class LidarScanRunner;

class LidarSimulator {
 public:
  /// Throws std::invalid_argument with check_lidar_config()'s message when the
  /// config is unusable (start-up only). Precomputes the ray directions.
  explicit LidarSimulator(const LidarConfig& config);

  [[nodiscard]] const LidarConfig& config() const { return config_; }
  /// Elevation of ring `ring` [rad], `ring` < channels.
  [[nodiscard]] double elevation_rad(std::uint32_t ring) const { return elevation_rad_[ring]; }
  /// Azimuth of column `column` [rad], in [0, 2 pi), `column` < azimuth_columns.
  [[nodiscard]] double azimuth_rad(std::uint32_t column) const;
  /// When column `column` fires after the start of a revolution [s] (column /
  /// columns / rate). Informational: the simulated scan is instantaneous.
  [[nodiscard]] double column_time_offset_s(std::uint32_t column) const;
  /// Unit direction of the ray (ring, column) in the sensor frame.
  [[nodiscard]] Vec3 ray_direction(std::uint32_t ring, std::uint32_t column) const;

  /// One revolution from `world_from_sensor` (sensor_in_world(carrier, mount)).
  /// `out` is overwritten; its capacity is reused, so keep one per sensor. The
  /// participant with id `ignore_id`, if any, is invisible (the carrier itself).
  /// For each hit at or beyond min_range, in firing order, it draws from `rng`: a
  /// uniform for dropout if dropout_probability > 0, then, if the return is kept
  /// and the noise is > 0, a normal (polar method: two uniforms per pair of normals,
  /// with rejection). So how far `rng` advances depends on the scene. A noisy range
  /// outside [min_range, max_range] is discarded.
  void scan(const LidarScene& scene, const Rigid3& world_from_sensor, std::mt19937_64& rng,
            LidarScan& out, std::optional<ParticipantId> ignore_id = std::nullopt) const;

  /// scan() into a fresh LidarScan.
  [[nodiscard]] LidarScan scan(const LidarScene& scene, const Rigid3& world_from_sensor,
                               std::mt19937_64& rng,
                               std::optional<ParticipantId> ignore_id = std::nullopt) const;

  /// Same contract and output as scan(), every ray against every object.
  void scan_brute_force(const LidarScene& scene, const Rigid3& world_from_sensor,
                        std::mt19937_64& rng, LidarScan& out,
                        std::optional<ParticipantId> ignore_id = std::nullopt) const;

 private:
  friend class LidarScanRunner;  // the scan loops, lidar.cpp

  LidarConfig config_;
  std::vector<double> elevation_rad_;  // per ring, ascending
  std::vector<double> cos_elevation_;
  std::vector<double> sin_elevation_;
  std::vector<double> tan_elevation_;
  std::vector<double> cos_azimuth_;  // per column
  std::vector<double> sin_azimuth_;
};

}  // namespace cooperrisk::sim
