#pragma once
// Scenes for the LiDAR tests and benchmark: a four-way urban intersection with
// buildings at the corners, random scenes for the brute-force comparison, and a
// bitwise comparison of scans.

#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <sstream>
#include <string>

#include "cooperrisk/sim/lidar.hpp"

namespace cooperrisk::sim::test {

inline double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

/// The id of the ego car in make_intersection_scene (carries the sensor).
inline constexpr ParticipantId kEgoId = 0;
/// The ego car's pose: westbound approach lane, 20 m before the centre, heading east.
inline constexpr Pose3 kEgoPose{-20.0, -1.75, 0.0, 0.0, 0.0, 0.0};

/// Two 20 m wide roads crossing at the origin; in each corner an L-shaped building
/// (12-24 m high) and a rectangular one behind it (8 polygons in all). Participant 0
/// is the ego car at kEgoPose; the others are 70 % cars, 10 % trucks on the lanes
/// within 80 m of the centre, 20 % pedestrians on the sidewalks.
inline LidarScene make_intersection_scene(std::size_t participants, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  LidarScene scene;
  map::OccluderId next_occluder = 100;
  for (const double sx : {-1.0, 1.0}) {
    for (const double sy : {-1.0, 1.0}) {
      map::Occluder l_shape{next_occluder++, {}, uniform(rng, 12.0, 24.0)};
      for (const auto& [x, y] :
           {std::pair{14.0, 14.0}, std::pair{50.0, 14.0}, std::pair{50.0, 28.0},
            std::pair{28.0, 28.0}, std::pair{28.0, 50.0}, std::pair{14.0, 50.0}}) {
        l_shape.polygon.push_back({sx * x, sy * y});
      }
      scene.occluders.push_back(l_shape);
      map::Occluder block{next_occluder++, {}, 8.0};
      for (const auto& [x, y] : {std::pair{34.0, 34.0}, std::pair{55.0, 34.0},
                                 std::pair{55.0, 55.0}, std::pair{34.0, 55.0}}) {
        block.polygon.push_back({sx * x, sy * y});
      }
      scene.occluders.push_back(block);
    }
  }
  scene.participants.push_back({kEgoId, kEgoPose.x_m, kEgoPose.y_m, 0.75, 4.6, 1.9, 1.5, 0.0});
  constexpr double kPi = std::numbers::pi;
  const double lanes[] = {-5.25, -1.75, 1.75, 5.25};
  for (std::size_t i = 1; i < participants; ++i) {
    const double kind = uniform(rng, 0.0, 1.0);
    const bool along_x = uniform(rng, 0.0, 1.0) < 0.5;
    const double s = uniform(rng, -80.0, 80.0);
    ParticipantBox b;
    b.id = static_cast<ParticipantId>(i);
    double across = 0.0;
    if (kind < 0.8) {
      const double lane = lanes[static_cast<std::size_t>(uniform(rng, 0.0, 3.999))];
      across = lane;
      const bool truck = kind > 0.7;
      b.length_m = truck ? 10.0 : uniform(rng, 4.0, 5.0);
      b.width_m = truck ? 2.5 : uniform(rng, 1.7, 2.0);
      b.height_m = truck ? 3.5 : uniform(rng, 1.4, 1.7);
      b.yaw_rad = (lane > 0.0 ? kPi : 0.0) + (along_x ? 0.0 : kPi / 2.0);
    } else {
      across = (uniform(rng, 0.0, 1.0) < 0.5 ? -1.0 : 1.0) * uniform(rng, 10.5, 13.0);
      b.length_m = 0.6;
      b.width_m = 0.6;
      b.height_m = 1.8;
      b.yaw_rad = uniform(rng, -kPi, kPi);
    }
    b.x_m = along_x ? s : across;
    b.y_m = along_x ? across : s;
    b.z_m = 0.5 * b.height_m;
    scene.participants.push_back(b);
  }
  return scene;
}

/// A star-shaped (so simple, often non-convex) polygon around (cx, cy).
inline map::Occluder random_occluder(std::mt19937_64& rng, map::OccluderId id, double cx,
                                     double cy) {
  map::Occluder o{id, {}, uniform(rng, 1.0, 25.0)};
  const int n = static_cast<int>(uniform(rng, 3.0, 9.999));
  const double radius = uniform(rng, 3.0, 15.0);
  const double phase = uniform(rng, 0.0, 2.0 * std::numbers::pi);
  for (int k = 0; k < n; ++k) {
    const double a = phase + 2.0 * std::numbers::pi * (k + uniform(rng, 0.1, 0.9)) / n;
    const double r = radius * uniform(rng, 0.3, 1.0);
    o.polygon.push_back({cx + r * std::cos(a), cy + r * std::sin(a)});
  }
  return o;
}

/// A random sensor pose (level, or tilted by up to 25 deg) and a cluttered scene
/// around it: boxes of all sizes, some floating above the sensor, some within the
/// min range, sometimes one containing the sensor, and star-shaped occluders.
struct RandomCase {
  LidarScene scene;
  Rigid3 world_from_sensor;
};

inline RandomCase make_random_case(std::mt19937_64& rng) {
  constexpr double kPi = std::numbers::pi;
  const bool level = uniform(rng, 0.0, 1.0) < 0.4;
  const double tilt = level ? 0.0 : 25.0 * kPi / 180.0;
  const Pose3 pose{uniform(rng, -15.0, 15.0), uniform(rng, -15.0, 15.0), uniform(rng, 0.3, 8.0),
                   uniform(rng, -tilt, tilt), uniform(rng, -tilt, tilt), uniform(rng, -kPi, kPi)};
  RandomCase c;
  c.world_from_sensor = to_rigid(pose);
  for (int i = 0; i < 60; ++i) {
    ParticipantBox b;
    b.id = 1000 + i;
    const double near = uniform(rng, 0.0, 1.0);
    const double spread = near < 0.2 ? 4.0 : 50.0;
    b.x_m = pose.x_m + uniform(rng, -spread, spread);
    b.y_m = pose.y_m + uniform(rng, -spread, spread);
    b.length_m = uniform(rng, 0.3, 12.0);
    b.width_m = uniform(rng, 0.3, 4.0);
    b.height_m = uniform(rng, 0.3, 5.0);
    b.z_m = uniform(rng, 0.0, 1.0) < 0.25 ? uniform(rng, -1.0, 12.0) : 0.5 * b.height_m;
    b.yaw_rad = uniform(rng, -kPi, kPi);
    c.scene.participants.push_back(b);
  }
  if (uniform(rng, 0.0, 1.0) < 0.3) {  // a box around the sensor (a carrier body)
    c.scene.participants.push_back(
        {2000, pose.x_m + 0.3, pose.y_m - 0.2, pose.z_m, 4.0, 2.0, 2.0, uniform(rng, -kPi, kPi)});
  }
  for (int i = 0; i < 6; ++i) {
    const double spread = i == 0 ? 6.0 : 45.0;
    c.scene.occluders.push_back(random_occluder(rng, 500 + i,
                                                pose.x_m + uniform(rng, -spread, spread),
                                                pose.y_m + uniform(rng, -spread, spread)));
  }
  return c;
}

/// Empty when `a` and `b` are bit for bit the same, else the first difference.
inline std::string scan_difference(const LidarScan& a, const LidarScan& b) {
  std::ostringstream s;
  if (a.points.size() != b.points.size()) {
    s << "point count " << a.points.size() << " vs " << b.points.size() << "; ";
  }
  const auto bits = [](float f) { return std::bit_cast<std::uint32_t>(f); };
  for (std::size_t i = 0; i < std::min(a.points.size(), b.points.size()); ++i) {
    const LidarPoint& p = a.points[i];
    const LidarPoint& q = b.points[i];
    if (bits(p.x_m) != bits(q.x_m) || bits(p.y_m) != bits(q.y_m) || bits(p.z_m) != bits(q.z_m) ||
        bits(p.intensity) != bits(q.intensity) || p.ring != q.ring || p.column != q.column ||
        p.kind != q.kind || p.target_id != q.target_id) {
      s << "point " << i << ": ring " << p.ring << " column " << p.column << " target "
        << p.target_id << " (" << p.x_m << ", " << p.y_m << ", " << p.z_m << ") vs ring " << q.ring
        << " column " << q.column << " target " << q.target_id << " (" << q.x_m << ", " << q.y_m
        << ", " << q.z_m << ")";
      return s.str();
    }
  }
  if (a.participant_points != b.participant_points) s << "participant counts differ; ";
  if (a.occluder_points != b.occluder_points) s << "occluder counts differ; ";
  if (a.ground_points != b.ground_points) s << "ground count differs; ";
  if (a.dropped_returns != b.dropped_returns) s << "dropout count differs; ";
  return s.str();
}

}  // namespace cooperrisk::sim::test
