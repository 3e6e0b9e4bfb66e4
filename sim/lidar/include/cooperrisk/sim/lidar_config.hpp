#pragma once
// Configuration of the spinning-LiDAR simulator (LidarSimulator, lidar.hpp) and the
// two presets: an HDL-64-like roof sensor on a CAV (the defaults) and a roadside unit.
//
// Config protocol: core/config.hpp (member initializers are the only defaults; the
// app layer loads YAML into these structs, this library never reads YAML).
// Angles are degrees here because people write them in YAML; the code converts once.

#include <cstdint>
#include <optional>
#include <string>

#include "cooperrisk/sim/lidar_geometry.hpp"

namespace cooperrisk::sim {

/// Where the sensor sits on its carrier (vehicle or pole): the sensor frame's pose
/// in the carrier frame (x forward, y left, z up from the carrier origin, which for
/// a vehicle is the centre of its footprint on the ground). Angles follow Pose3
/// (R = Rz(yaw) Ry(pitch) Rx(roll)); positive pitch tilts the sensor's +x down.
struct LidarMount {
  double x_m = 0.0;
  double y_m = 0.0;
  /// Roof mount of a passenger car: optical centre 1.9 m above the ground.
  double z_m = 1.9;
  double roll_deg = 0.0;
  double pitch_deg = 0.0;
  double yaw_deg = 0.0;

  template <class V>
  void visit_config(V& v) {
    v("x_m", x_m, "sensor position in the carrier frame, forward [m]");
    v("y_m", y_m, "sensor position in the carrier frame, left [m]");
    v("z_m", z_m, "sensor height above the carrier origin (ground) [m]");
    v("roll_deg", roll_deg, "roll about the sensor x axis [deg]");
    v("pitch_deg", pitch_deg, "pitch about y [deg]; positive tilts +x down");
    v("yaw_deg", yaw_deg, "yaw about z [deg], counter-clockwise from the carrier's +x");
  }
};

/// A spinning multi-channel LiDAR. The defaults describe a Velodyne HDL-64E-like
/// sensor on a car roof: 64 channels uniformly spaced from +2 deg to -24.8 deg
/// (0.425 deg apart), 1024 azimuth columns (0.35 deg), 1-120 m, 10 Hz.
struct LidarConfig {
  /// Number of lasers (rings), 1-65535. Ring 0 is the lowest elevation.
  std::uint32_t channels = 64;
  /// Elevation of the highest ring above the sensor's xy plane [deg], in (-90, 90).
  double upper_elevation_deg = 2.0;
  /// Elevation of the lowest ring [deg], <= upper. With one channel the ring sits
  /// halfway between the two.
  double lower_elevation_deg = -24.8;
  /// Firings per revolution, 1-65535. Column j points at azimuth 2 pi j / columns,
  /// counter-clockwise from the sensor's +x.
  std::uint32_t azimuth_columns = 1024;
  /// Returns closer than this are not reported (the object still blocks the ray).
  double min_range_m = 1.0;
  /// Rays that hit nothing within this range produce no point.
  double max_range_m = 120.0;
  LidarMount mount;
  /// Revolutions per second; the scan period is 1 / rate. Scans are instantaneous
  /// (no motion distortion); column_time_offset_s() tells when a column would fire.
  double rate_hz = 10.0;
  /// Standard deviation of the Gaussian noise added to each range, along the ray [m].
  double range_noise_stddev_m = 0.02;
  /// Probability that a return is lost (dark or specular surface, absorption), 0-1.
  double dropout_probability = 0.01;
  /// Seed of the std::mt19937_64 the owner creates for this sensor and passes to
  /// every scan (LidarSimulator never seeds anything itself). Give every sensor of a
  /// run its own seed, e.g. run seed + agent index, so their noise is independent.
  std::uint64_t seed = 1;
  /// Reflectivity in [0, 1] per surface kind; intensity = reflectivity x |cos| of the
  /// angle between the ray and the surface normal (Lambertian, no range falloff).
  double ground_reflectivity = 0.2;
  double participant_reflectivity = 0.6;
  double occluder_reflectivity = 0.4;

  template <class V>
  void visit_config(V& v) {
    v("channels", channels, "number of lasers (rings), 1-65535; ring 0 is the lowest");
    v("upper_elevation_deg", upper_elevation_deg, "elevation of the highest ring [deg]");
    v("lower_elevation_deg", lower_elevation_deg,
      "elevation of the lowest ring [deg]; rings uniformly spaced in between");
    v("azimuth_columns", azimuth_columns, "firings per revolution, 1-65535");
    v("min_range_m", min_range_m, "closer returns are not reported (still occlude) [m]");
    v("max_range_m", max_range_m, "rays hitting nothing within this range give no point [m]");
    v("mount", mount, "sensor pose in the carrier frame");
    v("rate_hz", rate_hz, "revolutions per second");
    v("range_noise_stddev_m", range_noise_stddev_m, "Gaussian range noise along the ray [m]");
    v("dropout_probability", dropout_probability, "probability that a return is lost, 0-1");
    v("seed", seed, "seed of this sensor's random generator (noise, dropout)");
    v("ground_reflectivity", ground_reflectivity, "reflectivity of the road, 0-1");
    v("participant_reflectivity", participant_reflectivity, "reflectivity of road users, 0-1");
    v("occluder_reflectivity", occluder_reflectivity, "reflectivity of buildings, 0-1");
  }
};

/// Roadside unit on a pole: the default 64-channel sensor mounted 5 m above the
/// ground and pitched 6 deg down towards +x (point the pole's yaw at the centre of
/// the intersection). In front its rings span -4 to -30.8 deg, so the ground is seen
/// from 8.4 m out and a 1.5 m tall car stays in view up to 50 m; behind the pole
/// they span +8 to -18.8 deg (ground from 14.7 m). Everything else as LidarConfig{}.
[[nodiscard]] LidarConfig roadside_lidar_config();

/// The first problem with `config` as a message naming the key and the allowed
/// range, or std::nullopt when the config is usable.
[[nodiscard]] std::optional<std::string> check_lidar_config(const LidarConfig& config);

/// carrier <- sensor for a mount (degrees converted to radians).
[[nodiscard]] Rigid3 mount_transform(const LidarMount& mount);

/// world <- sensor: the carrier's pose in the world composed with the mount.
[[nodiscard]] Rigid3 sensor_in_world(const Pose3& carrier_in_world, const LidarMount& mount);

}  // namespace cooperrisk::sim
