#include "cooperrisk/sim/lidar_visibility.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "ray_cast_detail.hpp"

namespace cooperrisk::sim {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDegToRad = kPi / 180.0;
// Footprint inset and the two sample heights (fractions of the half extents).
constexpr double kInset = 0.8;
constexpr double kHeightFraction = 0.5;
// Culling slack on the wedge half-widths and distances: far above rounding, so the
// culled test never drops a blocker the exact kernels would hit.
constexpr double kAngleMarginRad = 1e-6;
constexpr double kDistanceMarginM = 1e-6;

// A blocker's horizontal bounding circle as seen from the sensor.
struct Wedge {
  double azimuth{0.0};     // of the circle's centre [rad]
  double half_width{kPi};  // half the angle the circle subtends; pi when it holds the sensor
  double near_m{0.0};      // nearest horizontal distance of the circle
  double far_m{0.0};       // farthest
};

Wedge wedge_of(double cx, double cy, double radius, const Vec3& o) {
  Wedge w;
  const double dx = cx - o.x;
  const double dy = cy - o.y;
  const double rho = std::hypot(dx, dy);
  w.azimuth = std::atan2(dy, dx);
  w.half_width = rho > radius ? std::asin(radius / rho) + kAngleMarginRad : kPi;
  w.near_m = std::max(0.0, rho - radius) - kDistanceMarginM;
  w.far_m = rho + radius + kDistanceMarginM;
  return w;
}

// Can anything in `b` lie between the sensor and a point of `a`? Necessary condition:
// the wedges overlap and `b` starts nearer than `a` ends (horizontal distance grows
// monotonically along a ray, and a hit before a sample is horizontally nearer).
bool may_block(const Wedge& b, const Wedge& a) {
  if (b.near_m >= a.far_m) return false;
  if (a.half_width >= kPi || b.half_width >= kPi) return true;
  double d = a.azimuth - b.azimuth;  // both in [-pi, pi]: one wrap suffices
  if (d > kPi) d -= 2.0 * kPi;
  if (d < -kPi) d += 2.0 * kPi;
  return std::abs(d) <= a.half_width + b.half_width;
}

// The scene prepared for rays from one sensor origin.
class VisibilityCaster {
 public:
  VisibilityCaster(const LidarScene& scene, const Rigid3& world_from_sensor,
                   const LidarConfig& lidar, std::optional<ParticipantId> ignore_id)
      : scene_(scene), pose_(world_from_sensor), ignore_id_(ignore_id) {
    const Vec3& o = pose_.translation;
    min_range_ = lidar.min_range_m;
    max_range_ = lidar.max_range_m;
    sin_lo_ = std::sin(lidar.lower_elevation_deg * kDegToRad);
    sin_hi_ = std::sin(lidar.upper_elevation_deg * kDegToRad);
    boxes_.reserve(scene.participants.size());
    box_wedges_.reserve(scene.participants.size());
    for (const ParticipantBox& b : scene.participants) {
      boxes_.push_back(detail::prepare_box(b, o));
      box_wedges_.push_back(wedge_of(b.x_m, b.y_m, 0.5 * std::hypot(b.length_m, b.width_m), o));
    }
    occluders_.reserve(scene.occluders.size());
    occluder_wedges_.reserve(scene.occluders.size());
    for (const map::Occluder& occ : scene.occluders) {
      occluders_.push_back(detail::prepare_occluder(occ, o));
      occluder_wedges_.push_back(occluder_wedge(occ, o));
    }
  }

  [[nodiscard]] bool ignored(std::size_t i) const {
    return ignore_id_ && scene_.participants[i].id == *ignore_id_;
  }

  // The samples of participant i, each tested against the blockers `candidates`
  // (indices: boxes as is, occluders offset by the participant count).
  ParticipantVisibility visibility(std::size_t i, const std::vector<std::size_t>& candidates) {
    ParticipantVisibility v;
    if (ignored(i)) return v;
    const Vec3& o = pose_.translation;
    for (const Vec3& p : visibility_samples(scene_.participants[i])) {
      const Vec3 w{p.x - o.x, p.y - o.y, p.z - o.z};
      const double d = std::sqrt(w.x * w.x + w.y * w.y + w.z * w.z);
      if (!(d >= min_range_ && d <= max_range_) || d == 0.0) continue;
      // Elevation in the sensor frame: the z component of the sensor-frame direction.
      const double sin_elevation = pose_.rotate_inverse(w).z / d;
      if (sin_elevation < sin_lo_ || sin_elevation > sin_hi_) continue;
      ++v.samples_in_view;
      const Vec3 dir{w.x / d, w.y / d, w.z / d};
      if (blocked(i, dir, d, candidates)) ++v.samples_blocked;
    }
    return v;
  }

  // Blockers that may hide participant i (the culled list).
  void candidates_for(std::size_t i, std::vector<std::size_t>& out) const {
    out.clear();
    const Wedge& target = box_wedges_[i];
    for (std::size_t j = 0; j < boxes_.size(); ++j) {
      if (j != i && may_block(box_wedges_[j], target)) out.push_back(j);
    }
    for (std::size_t k = 0; k < occluders_.size(); ++k) {
      if (may_block(occluder_wedges_[k], target)) out.push_back(boxes_.size() + k);
    }
  }

  // Every blocker but i itself.
  void all_but(std::size_t i, std::vector<std::size_t>& out) const {
    out.clear();
    for (std::size_t j = 0; j < boxes_.size() + occluders_.size(); ++j) {
      if (j != i) out.push_back(j);
    }
  }

 private:
  bool blocked(std::size_t i, const Vec3& dir, double d,
               const std::vector<std::size_t>& candidates) const {
    RayHit hit;
    for (const std::size_t j : candidates) {
      if (j < boxes_.size()) {
        if (j == i || ignored(j)) continue;
        if (detail::hit_box(boxes_[j], dir, d, hit)) return true;
      } else if (detail::hit_occluder(occluders_[j - boxes_.size()], dir, d, hit)) {
        return true;
      }
    }
    return false;
  }

  static Wedge occluder_wedge(const map::Occluder& occ, const Vec3& o) {
    if (occ.polygon.empty()) return Wedge{0.0, 0.0, 1e300, 1e300};  // never hit
    double cx = 0.0;
    double cy = 0.0;
    for (const map::Point2& p : occ.polygon) {
      cx += p.x_m;
      cy += p.y_m;
    }
    cx /= static_cast<double>(occ.polygon.size());
    cy /= static_cast<double>(occ.polygon.size());
    double radius = 0.0;
    for (const map::Point2& p : occ.polygon) {
      radius = std::max(radius, std::hypot(p.x_m - cx, p.y_m - cy));
    }
    return wedge_of(cx, cy, radius, o);
  }

  const LidarScene& scene_;
  const Rigid3& pose_;
  std::optional<ParticipantId> ignore_id_;
  double min_range_{0.0};
  double max_range_{0.0};
  double sin_lo_{0.0};
  double sin_hi_{0.0};
  std::vector<detail::PreparedBox> boxes_;
  std::vector<Wedge> box_wedges_;
  std::vector<detail::PreparedOccluder> occluders_;
  std::vector<Wedge> occluder_wedges_;
};

}  // namespace

std::array<Vec3, kVisibilitySamples> visibility_samples(const ParticipantBox& b) {
  const double c = std::cos(b.yaw_rad);
  const double s = std::sin(b.yaw_rad);
  const double hl = kInset * 0.5 * b.length_m;
  const double hw = kInset * 0.5 * b.width_m;
  const double dz = kHeightFraction * 0.5 * b.height_m;
  std::array<Vec3, kVisibilitySamples> out;
  out[0] = {b.x_m, b.y_m, b.z_m};
  std::size_t k = 1;
  for (const double z : {b.z_m - dz, b.z_m + dz}) {
    for (const auto& [sx, sy] : {std::pair{hl, hw}, std::pair{-hl, hw}, std::pair{-hl, -hw},
                                 std::pair{hl, -hw}}) {
      out[k++] = {b.x_m + c * sx - s * sy, b.y_m + s * sx + c * sy, z};
    }
  }
  return out;
}

void participant_visibility(const LidarScene& scene, const Rigid3& world_from_sensor,
                            const LidarConfig& lidar, std::vector<ParticipantVisibility>& out,
                            std::optional<ParticipantId> ignore_id) {
  VisibilityCaster caster(scene, world_from_sensor, lidar, ignore_id);
  out.assign(scene.participants.size(), ParticipantVisibility{});
  std::vector<std::size_t> candidates;
  for (std::size_t i = 0; i < scene.participants.size(); ++i) {
    if (caster.ignored(i)) continue;
    caster.candidates_for(i, candidates);
    out[i] = caster.visibility(i, candidates);
  }
}

std::vector<ParticipantVisibility> participant_visibility(const LidarScene& scene,
                                                          const Rigid3& world_from_sensor,
                                                          const LidarConfig& lidar,
                                                          std::optional<ParticipantId> ignore_id) {
  std::vector<ParticipantVisibility> out;
  participant_visibility(scene, world_from_sensor, lidar, out, ignore_id);
  return out;
}

void participant_visibility_brute_force(const LidarScene& scene, const Rigid3& world_from_sensor,
                                        const LidarConfig& lidar,
                                        std::vector<ParticipantVisibility>& out,
                                        std::optional<ParticipantId> ignore_id) {
  VisibilityCaster caster(scene, world_from_sensor, lidar, ignore_id);
  out.assign(scene.participants.size(), ParticipantVisibility{});
  std::vector<std::size_t> all;
  for (std::size_t i = 0; i < scene.participants.size(); ++i) {
    caster.all_but(i, all);
    out[i] = caster.visibility(i, all);
  }
}

}  // namespace cooperrisk::sim
