#include "cooperrisk/sim/lidar.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "ray_cast_detail.hpp"

namespace cooperrisk::sim {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kDegToRad = kPi / 180.0;
// Culling slack. Rounding in the sensor-frame spans and in the world-frame rays is
// ~1e-15; these margins are far larger, so culling never drops a ray that the
// exact test would hit. They only cost a few extra candidate tests.
constexpr double kAngleMarginRad = 1e-6;
constexpr double kTanMargin = 1e-6;

// The nearest hit so far on one ray.
struct Best {
  double t{std::numeric_limits<double>::infinity()};
  double cos_incidence{0.0};
  HitKind kind{HitKind::kGround};
  std::uint32_t index{0};  // index in the scene vector of its kind
  bool hit{false};
};

// Total order (distance, kind, scene index): the winner does not depend on the
// order in which candidates are tested, which is what makes the fast and the
// brute-force scan agree exactly.
bool beats(const RayHit& h, HitKind kind, std::uint32_t index, const Best& b) {
  if (!b.hit) return true;
  if (h.distance_m != b.t) return h.distance_m < b.t;
  if (kind != b.kind) return kind < b.kind;
  return index < b.index;
}

void take(Best& b, const RayHit& h, HitKind kind, std::uint32_t index) {
  b = {h.distance_m, h.cos_incidence, kind, index, true};
}

// Uniforms from the top 53 bits and normals by Marsaglia's polar method: unlike the
// std distributions, the same on every standard library.
class Noise {
 public:
  explicit Noise(std::mt19937_64& rng) : rng_(rng) {}
  double uniform() { return static_cast<double>(rng_() >> 11U) * 0x1.0p-53; }
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u = 0.0;
    double v = 0.0;
    double s = 0.0;
    do {
      u = 2.0 * uniform() - 1.0;
      v = 2.0 * uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double f = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * f;
    has_spare_ = true;
    return u * f;
  }

 private:
  std::mt19937_64& rng_;
  double spare_{0.0};
  bool has_spare_{false};
};

// Where an object can be hit: columns [column_start, column_start + column_count)
// modulo the column count, rings [ring_lo, ring_hi].
struct Span {
  std::uint32_t object{0};  // index into the prepared vector
  std::uint32_t column_start{0};
  std::uint32_t column_count{0};
  std::uint16_t ring_lo{0};
  std::uint16_t ring_hi{0};
};

// Candidates per column in compressed form: entries[offsets[c] .. offsets[c + 1]).
struct ColumnBuckets {
  std::vector<std::uint32_t> offsets;
  std::vector<Span> entries;

  void build(const std::vector<Span>& spans, std::uint32_t columns) {
    offsets.assign(columns + 1U, 0U);
    for (const Span& s : spans) {
      for_each_column(s, columns, [&](std::uint32_t c) { ++offsets[c + 1U]; });
    }
    for (std::uint32_t c = 0; c < columns; ++c) offsets[c + 1U] += offsets[c];
    entries.resize(offsets[columns]);
    std::vector<std::uint32_t> fill(offsets.begin(), offsets.end() - 1);
    for (const Span& s : spans) {
      for_each_column(s, columns, [&](std::uint32_t c) { entries[fill[c]++] = s; });
    }
  }

  template <class F>
  static void for_each_column(const Span& s, std::uint32_t columns, F&& f) {
    std::uint32_t c = s.column_start;
    for (std::uint32_t k = 0; k < s.column_count; ++k) {
      f(c);
      c = c + 1U == columns ? 0U : c + 1U;
    }
  }
};

// Centroid and bounds of a vertex set (sensor frame).
struct Extent {
  double cx{0.0};
  double cy{0.0};
  double cz{0.0};
  double radius{0.0};     // max distance from the centroid
  double radius_xy{0.0};  // the same, horizontally
  double z_lo{0.0};
  double z_hi{0.0};
};

Extent extent_of(const Vec3* v, std::size_t n) {
  Extent e;
  for (std::size_t i = 0; i < n; ++i) {
    e.cx += v[i].x;
    e.cy += v[i].y;
    e.cz += v[i].z;
  }
  e.cx /= static_cast<double>(n);
  e.cy /= static_cast<double>(n);
  e.cz /= static_cast<double>(n);
  e.z_lo = v[0].z;
  e.z_hi = v[0].z;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = v[i].x - e.cx;
    const double dy = v[i].y - e.cy;
    const double dz = v[i].z - e.cz;
    e.radius = std::max(e.radius, std::sqrt(dx * dx + dy * dy + dz * dz));
    e.radius_xy = std::max(e.radius_xy, std::hypot(dx, dy));
    e.z_lo = std::min(e.z_lo, v[i].z);
    e.z_hi = std::max(e.z_hi, v[i].z);
  }
  return e;
}

// Columns whose azimuth can meet the hull of `v`; false when none can. The
// vertices' angles are taken relative to the first one: if they fit in an arc
// shorter than pi the hull lies in that wedge; otherwise it may surround the
// sensor's z axis and every column is a candidate.
bool column_range(const Vec3* v, std::size_t n, std::uint32_t columns, Span& s) {
  s.column_start = 0;
  s.column_count = columns;
  const double ref = std::atan2(v[0].y, v[0].x);
  double lo = 0.0;
  double hi = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (std::hypot(v[i].x, v[i].y) < 1e-9) return true;  // on the z axis
    double d = std::atan2(v[i].y, v[i].x) - ref;
    if (d > kPi) d -= kTwoPi;
    if (d <= -kPi) d += kTwoPi;
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  if (hi - lo >= kPi - kAngleMarginRad) return true;
  const double step = kTwoPi / columns;
  const auto first = static_cast<std::int64_t>(std::ceil((ref + lo - kAngleMarginRad) / step));
  const auto last = static_cast<std::int64_t>(std::floor((ref + hi + kAngleMarginRad) / step));
  if (last < first) return false;  // falls between two columns
  const auto count = static_cast<std::uint64_t>(last - first + 1);
  if (count < columns) {
    const auto m = static_cast<std::int64_t>(columns);
    s.column_start = static_cast<std::uint32_t>(((first % m) + m) % m);
    s.column_count = static_cast<std::uint32_t>(count);
  }
  return true;
}

// Rings whose elevation can meet the object; false when none can. tan(elevation) =
// z / rho with z in [z_lo, z_hi] and the horizontal distance rho bounded by the
// disc around the centroid that holds every vertex.
bool ring_range(const Extent& e, const std::vector<double>& tans, Span& s) {
  const double rho_c = std::hypot(e.cx, e.cy);
  const double rho_lo = std::max(0.0, rho_c - e.radius_xy);
  const double rho_hi = rho_c + e.radius_xy;
  const double inf = std::numeric_limits<double>::infinity();
  double tan_hi = 0.0;
  double tan_lo = 0.0;
  if (e.z_hi >= 0.0) {
    tan_hi = rho_lo > 0.0 ? e.z_hi / rho_lo : inf;
  } else {
    tan_hi = e.z_hi / rho_hi;
  }
  if (e.z_lo <= 0.0) {
    tan_lo = rho_lo > 0.0 ? e.z_lo / rho_lo : -inf;
  } else {
    tan_lo = e.z_lo / rho_hi;
  }
  tan_lo -= kTanMargin * (1.0 + std::abs(tan_lo));
  tan_hi += kTanMargin * (1.0 + std::abs(tan_hi));
  const auto first = std::lower_bound(tans.begin(), tans.end(), tan_lo) - tans.begin();
  const auto end = std::upper_bound(tans.begin(), tans.end(), tan_hi) - tans.begin();
  if (end <= first) return false;
  s.ring_lo = static_cast<std::uint16_t>(first);
  s.ring_hi = static_cast<std::uint16_t>(end - 1);
  return true;
}

}  // namespace

// The scan loops; a friend of LidarSimulator for its ray tables.
class LidarScanRunner {
 public:
  LidarScanRunner(const LidarSimulator& sim, const LidarScene& scene,
                  const Rigid3& world_from_sensor, std::mt19937_64& rng, LidarScan& out)
      : sim_(sim),
        cfg_(sim.config_),
        scene_(scene),
        pose_(world_from_sensor),
        noise_(rng),
        out_(out) {
    out_.points.clear();
    const std::size_t rays = std::size_t{cfg_.channels} * cfg_.azimuth_columns;
    if (out_.points.capacity() < rays) out_.points.reserve(rays);
    out_.participant_points.assign(scene.participants.size(), 0U);
    out_.occluder_points.assign(scene.occluders.size(), 0U);
    out_.ground_points = 0;
    out_.dropped_returns = 0;
    best_.resize(cfg_.channels);
    dirs_.resize(cfg_.channels);
  }

  void run_brute_force(std::optional<ParticipantId> ignore_id) {
    prepare(ignore_id);
    for (std::uint32_t col = 0; col < cfg_.azimuth_columns; ++col) {
      start_column(col);
      for (std::uint32_t ring = 0; ring < cfg_.channels; ++ring) {
        for (std::size_t i = 0; i < occluders_.size(); ++i) test_occluder(i, ring);
        for (std::size_t i = 0; i < boxes_.size(); ++i) test_box(i, ring);
      }
      finish_column(col);
    }
  }

  void run_fast(std::optional<ParticipantId> ignore_id) {
    prepare(ignore_id);
    build_buckets();
    for (std::uint32_t col = 0; col < cfg_.azimuth_columns; ++col) {
      start_column(col);
      for (std::uint32_t e = occluder_buckets_.offsets[col];
           e < occluder_buckets_.offsets[col + 1U]; ++e) {
        const Span& s = occluder_buckets_.entries[e];
        for (std::uint32_t ring = s.ring_lo; ring <= s.ring_hi; ++ring)
          test_occluder(s.object, ring);
      }
      for (std::uint32_t e = box_buckets_.offsets[col]; e < box_buckets_.offsets[col + 1U]; ++e) {
        const Span& s = box_buckets_.entries[e];
        for (std::uint32_t ring = s.ring_lo; ring <= s.ring_hi; ++ring) test_box(s.object, ring);
      }
      finish_column(col);
    }
  }

 private:
  void prepare(std::optional<ParticipantId> ignore_id) {
    const Vec3& o = pose_.translation;
    boxes_.clear();
    box_index_.clear();
    for (std::size_t i = 0; i < scene_.participants.size(); ++i) {
      if (ignore_id && scene_.participants[i].id == *ignore_id) continue;
      boxes_.push_back(detail::prepare_box(scene_.participants[i], o));
      box_index_.push_back(static_cast<std::uint32_t>(i));
    }
    occluders_.clear();
    for (const map::Occluder& occ : scene_.occluders) {
      occluders_.push_back(detail::prepare_occluder(occ, o));
    }
  }

  // World directions of this column's rays, and the ground as the first candidate.
  void start_column(std::uint32_t col) {
    const Vec3& o = pose_.translation;
    for (std::uint32_t ring = 0; ring < cfg_.channels; ++ring) {
      dirs_[ring] = pose_.rotate(sim_.ray_direction(ring, col));
      best_[ring] = Best{};
      RayHit h;
      if (scene_.has_ground && detail::hit_ground(o, dirs_[ring], cfg_.max_range_m, h)) {
        take(best_[ring], h, HitKind::kGround, 0);
      }
    }
  }

  [[nodiscard]] double limit(std::uint32_t ring) const { return std::min(best_[ring].t, cfg_.max_range_m); }

  void test_occluder(std::size_t i, std::uint32_t ring) {
    RayHit h;
    const auto index = static_cast<std::uint32_t>(i);
    if (detail::hit_occluder(occluders_[i], dirs_[ring], limit(ring), h) &&
        beats(h, HitKind::kOccluder, index, best_[ring])) {
      take(best_[ring], h, HitKind::kOccluder, index);
    }
  }

  void test_box(std::size_t i, std::uint32_t ring) {
    RayHit h;
    const std::uint32_t index = box_index_[i];
    if (detail::hit_box(boxes_[i], dirs_[ring], limit(ring), h) &&
        beats(h, HitKind::kParticipant, index, best_[ring])) {
      take(best_[ring], h, HitKind::kParticipant, index);
    }
  }

  // Noise, dropout and output, in ring order: the random stream is consumed in the
  // firing order whatever the candidate order was.
  void finish_column(std::uint32_t col) {
    for (std::uint32_t ring = 0; ring < cfg_.channels; ++ring) {
      const Best& b = best_[ring];
      if (!b.hit || b.t < cfg_.min_range_m) continue;
      if (cfg_.dropout_probability > 0.0 && noise_.uniform() < cfg_.dropout_probability) {
        ++out_.dropped_returns;
        continue;
      }
      double range = b.t;
      if (cfg_.range_noise_stddev_m > 0.0) range += cfg_.range_noise_stddev_m * noise_.normal();
      if (range < cfg_.min_range_m || range > cfg_.max_range_m) continue;
      const Vec3 d = sim_.ray_direction(ring, col);
      LidarPoint p;
      p.x_m = static_cast<float>(range * d.x);
      p.y_m = static_cast<float>(range * d.y);
      p.z_m = static_cast<float>(range * d.z);
      p.ring = static_cast<std::uint16_t>(ring);
      p.column = static_cast<std::uint16_t>(col);
      p.kind = b.kind;
      double reflectivity = 0.0;
      switch (b.kind) {
        case HitKind::kGround:
          reflectivity = cfg_.ground_reflectivity;
          p.target_id = -1;
          ++out_.ground_points;
          break;
        case HitKind::kOccluder:
          reflectivity = cfg_.occluder_reflectivity;
          p.target_id = scene_.occluders[b.index].id;
          ++out_.occluder_points[b.index];
          break;
        case HitKind::kParticipant:
          reflectivity = cfg_.participant_reflectivity;
          p.target_id = scene_.participants[b.index].id;
          ++out_.participant_points[b.index];
          break;
      }
      p.intensity = static_cast<float>(reflectivity * b.cos_incidence);
      out_.points.push_back(p);
    }
  }

  void build_buckets();
  std::optional<Span> span_of(const Vec3* v, std::size_t n) const;

  const LidarSimulator& sim_;
  const LidarConfig& cfg_;
  const LidarScene& scene_;
  const Rigid3& pose_;
  Noise noise_;
  LidarScan& out_;
  std::vector<Best> best_;
  std::vector<Vec3> dirs_;
  std::vector<detail::PreparedBox> boxes_;
  std::vector<std::uint32_t> box_index_;  // scene index of each prepared box
  std::vector<detail::PreparedOccluder> occluders_;
  ColumnBuckets box_buckets_;
  ColumnBuckets occluder_buckets_;
};

// Conservative azimuth and elevation span of the convex hull of `v` (sensor frame),
// or nullopt when no ray can reach it. Each object is inside the hull of its
// vertices, so culling by the hull never misses a hit.
std::optional<Span> LidarScanRunner::span_of(const Vec3* v, std::size_t n) const {
  const Extent e = extent_of(v, n);
  if (std::sqrt(e.cx * e.cx + e.cy * e.cy + e.cz * e.cz) - e.radius > cfg_.max_range_m) {
    return std::nullopt;
  }
  Span s;
  if (!column_range(v, n, cfg_.azimuth_columns, s)) return std::nullopt;
  if (!ring_range(e, sim_.tan_elevation_, s)) return std::nullopt;
  return s;
}

void LidarScanRunner::build_buckets() {
  std::vector<Span> spans;
  std::vector<Vec3> v;
  for (std::size_t i = 0; i < occluders_.size(); ++i) {
    const detail::PreparedOccluder& p = occluders_[i];
    if (p.origin_inside || p.count < 2) continue;  // never hit
    v.clear();
    for (std::size_t k = 0; k < p.count; ++k) {
      const map::Point2& q = p.vertices[k];
      v.push_back(pose_.apply_inverse({q.x_m, q.y_m, 0.0}));
      v.push_back(pose_.apply_inverse({q.x_m, q.y_m, p.height}));
    }
    if (auto s = span_of(v.data(), v.size())) {
      s->object = static_cast<std::uint32_t>(i);
      spans.push_back(*s);
    }
  }
  occluder_buckets_.build(spans, cfg_.azimuth_columns);

  spans.clear();
  for (std::size_t i = 0; i < boxes_.size(); ++i) {
    if (boxes_[i].origin_inside) continue;  // never hit
    const ParticipantBox& b = scene_.participants[box_index_[i]];
    const double c = std::cos(b.yaw_rad);
    const double sn = std::sin(b.yaw_rad);
    const double hl = 0.5 * b.length_m;
    const double hw = 0.5 * b.width_m;
    std::array<Vec3, 8> corners;
    std::size_t k = 0;
    for (const double sx : {-hl, hl}) {
      for (const double sy : {-hw, hw}) {
        for (const double z : {b.z_m - 0.5 * b.height_m, b.z_m + 0.5 * b.height_m}) {
          corners[k++] =
              pose_.apply_inverse({b.x_m + c * sx - sn * sy, b.y_m + sn * sx + c * sy, z});
        }
      }
    }
    if (auto s = span_of(corners.data(), corners.size())) {
      s->object = static_cast<std::uint32_t>(i);
      spans.push_back(*s);
    }
  }
  box_buckets_.build(spans, cfg_.azimuth_columns);
}

LidarSimulator::LidarSimulator(const LidarConfig& config) : config_(config) {
  if (auto problem = check_lidar_config(config_)) throw std::invalid_argument(*problem);
  const std::uint32_t n = config_.channels;
  for (std::uint32_t i = 0; i < n; ++i) {
    const double deg =
        n == 1 ? 0.5 * (config_.upper_elevation_deg + config_.lower_elevation_deg)
               : config_.lower_elevation_deg +
                     (config_.upper_elevation_deg - config_.lower_elevation_deg) * i / (n - 1);
    const double rad = deg * kDegToRad;
    elevation_rad_.push_back(rad);
    cos_elevation_.push_back(std::cos(rad));
    sin_elevation_.push_back(std::sin(rad));
    tan_elevation_.push_back(std::tan(rad));
  }
  for (std::uint32_t j = 0; j < config_.azimuth_columns; ++j) {
    cos_azimuth_.push_back(std::cos(azimuth_rad(j)));
    sin_azimuth_.push_back(std::sin(azimuth_rad(j)));
  }
}

double LidarSimulator::azimuth_rad(std::uint32_t column) const {
  return kTwoPi * column / config_.azimuth_columns;
}

double LidarSimulator::column_time_offset_s(std::uint32_t column) const {
  return static_cast<double>(column) / config_.azimuth_columns / config_.rate_hz;
}

Vec3 LidarSimulator::ray_direction(std::uint32_t ring, std::uint32_t column) const {
  return {cos_elevation_[ring] * cos_azimuth_[column], cos_elevation_[ring] * sin_azimuth_[column],
          sin_elevation_[ring]};
}

void LidarSimulator::scan(const LidarScene& scene, const Rigid3& world_from_sensor,
                          std::mt19937_64& rng, LidarScan& out,
                          std::optional<ParticipantId> ignore_id) const {
  LidarScanRunner(*this, scene, world_from_sensor, rng, out).run_fast(ignore_id);
}

LidarScan LidarSimulator::scan(const LidarScene& scene, const Rigid3& world_from_sensor,
                               std::mt19937_64& rng, std::optional<ParticipantId> ignore_id) const {
  LidarScan out;
  scan(scene, world_from_sensor, rng, out, ignore_id);
  return out;
}

void LidarSimulator::scan_brute_force(const LidarScene& scene, const Rigid3& world_from_sensor,
                                      std::mt19937_64& rng, LidarScan& out,
                                      std::optional<ParticipantId> ignore_id) const {
  LidarScanRunner(*this, scene, world_from_sensor, rng, out).run_brute_force(ignore_id);
}

}  // namespace cooperrisk::sim
