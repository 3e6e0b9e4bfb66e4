#include "cooperrisk/fusion/tracker.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <stdexcept>
#include <utility>

#include "cooperrisk/assignment/assignment.hpp"
#include "cooperrisk/geometry/bev_iou.hpp"

namespace cooperrisk::fusion {
namespace {

constexpr double kNsPerS = 1e9;
// A detection with score 0 still names its class: its vote weighs this much.
constexpr double kMinVote = 1e-3;

bool all_finite(std::initializer_list<double> values) {
  return std::all_of(values.begin(), values.end(), [](double x) { return std::isfinite(x); });
}

bool is_usable(const TrackInput& d) {
  const msg::Box3& b = d.box;
  if (!all_finite({b.x_m, b.y_m, b.z_m, b.length_m, b.width_m, b.height_m, b.yaw_rad,
                   static_cast<double>(d.score)})) {
    return false;
  }
  if (b.length_m < 0.0 || b.width_m < 0.0 || b.height_m < 0.0) return false;
  if (d.has_velocity && !all_finite({d.vx_mps, d.vy_mps})) return false;
  return static_cast<std::uint32_t>(d.object_class) < msg::kObjectClassCount;
}

enum class ClassGroup : std::uint8_t { kAny, kVehicle, kVulnerable };

ClassGroup group_of(msg::ObjectClass c) {
  switch (c) {
    case msg::ObjectClass::kCar:
    case msg::ObjectClass::kTruck:
    case msg::ObjectClass::kBus:
      return ClassGroup::kVehicle;
    case msg::ObjectClass::kPedestrian:
    case msg::ObjectClass::kCyclist:
    case msg::ObjectClass::kMotorcycle:
      return ClassGroup::kVulnerable;
    case msg::ObjectClass::kUnknown:
      break;
  }
  return ClassGroup::kAny;
}

double seconds_between(std::int64_t from_ns, std::int64_t to_ns) {
  return static_cast<double>(to_ns - from_ns) / kNsPerS;
}

double smooth(double old_value, double new_value, double alpha) {
  return old_value + alpha * (new_value - old_value);
}

}  // namespace

bool classes_compatible(TrackClassRule rule, msg::ObjectClass track, msg::ObjectClass detection) {
  if (rule == TrackClassRule::kAny) return true;
  if (track == msg::ObjectClass::kUnknown || detection == msg::ObjectClass::kUnknown) return true;
  if (rule == TrackClassRule::kSame) return track == detection;
  return group_of(track) == group_of(detection);
}

// One live track: its filter and history plus what is smoothed outside the filter.
struct Tracker::Record {
  Record(std::uint32_t track_id, const TrackerConfig& config, const TrackInput& first,
         std::int64_t stamp_ns)
      : id(track_id),
        filter(config, first, stamp_ns),
        history(config.history_period_s, config.history_length_s, config.history_tolerance_s),
        score(first.score),
        confirmed(config.birth_hits <= 1),
        birth_ns(stamp_ns),
        z_m(first.box.z_m),
        length_m(first.box.length_m),
        width_m(first.box.width_m),
        height_m(first.box.height_m) {
    vote(first);
  }

  void vote(const TrackInput& d) {
    class_votes[static_cast<std::size_t>(d.object_class)] +=
        std::max(static_cast<double>(d.score), kMinVote);
  }

  // Score-weighted majority over the named classes; ties go to the lower enum value.
  [[nodiscard]] msg::ObjectClass object_class() const {
    std::size_t best = 0;
    for (std::size_t c = 1; c < class_votes.size(); ++c) {
      if (class_votes[c] > 0.0 && (best == 0 || class_votes[c] > class_votes[best])) best = c;
    }
    return static_cast<msg::ObjectClass>(best);
  }

  [[nodiscard]] msg::Box3 box() const {
    return msg::Box3{filter.x_m(), filter.y_m(),    z_m, length_m, width_m,
                     height_m,     filter.yaw_rad()};
  }

  std::uint32_t id;
  MotionFilter filter;
  StateHistory history;
  std::array<double, msg::kObjectClassCount> class_votes{};
  double score;
  std::uint32_t hits = 1;
  std::uint32_t misses = 0;
  bool confirmed;
  std::int64_t birth_ns;
  double z_m;
  double length_m;
  double width_m;
  double height_m;
};

Tracker::Tracker(const TrackerConfig& config) : config_(config) {
  if (auto problem = validate(config_)) throw std::invalid_argument(*problem);
}

Tracker::~Tracker() = default;
Tracker::Tracker(Tracker&&) noexcept = default;
Tracker& Tracker::operator=(Tracker&&) noexcept = default;

std::size_t Tracker::size() const { return tracks_.size(); }

TrackerStats Tracker::update(std::int64_t stamp_ns, std::span<const TrackInput> detections) {
  TrackerStats stats;
  stats.detections = detections.size();
  if (last_stamp_ns_ && stamp_ns <= *last_stamp_ns_) {
    stats.stale_stamp = true;
    stats.tracks = tracks_.size();
    return stats;
  }
  valid_.clear();
  for (const TrackInput& d : detections) {
    if (is_usable(d)) {
      valid_.push_back(d);
    } else {
      ++stats.rejected_detections;
    }
  }

  predict_all(stamp_ns);
  build_costs(valid_);
  const assignment::Assignment match = assignment::solve(costs_, tracks_.size(), valid_.size());
  for (std::size_t r = 0; r < tracks_.size(); ++r) {
    const int c = match.row_to_col[r];
    if (c >= 0) update_matched(tracks_[r], valid_[static_cast<std::size_t>(c)], stats);
  }
  stats.associated = match.pairs;
  count_misses(match.row_to_col, stats);
  give_birth(valid_, match.col_to_row, stamp_ns, stats);
  record_histories(stamp_ns);
  last_stamp_ns_ = stamp_ns;
  stats.tracks = tracks_.size();
  return stats;
}

void Tracker::predict_all(std::int64_t stamp_ns) {
  for (Record& t : tracks_) t.filter.predict(stamp_ns);
}

// Pairs outside the centre distance or of incompatible classes are rejected before any
// arithmetic; the IoU (the costly test) is computed only when the gate mode needs it.
void Tracker::build_costs(std::span<const TrackInput> detections) {
  const TrackerConfig& c = config_;
  const double max_d2 = c.gating.max_distance_m * c.gating.max_distance_m;
  const std::size_t cols = detections.size();
  costs_.assign(tracks_.size() * cols, assignment::kForbidden);
  for (std::size_t r = 0; r < tracks_.size(); ++r) {
    const Record& t = tracks_[r];
    const msg::ObjectClass track_class = t.object_class();
    const msg::Box3 track_box = t.box();
    for (std::size_t k = 0; k < cols; ++k) {
      const TrackInput& d = detections[k];
      const double dx = d.box.x_m - track_box.x_m;
      const double dy = d.box.y_m - track_box.y_m;
      if (dx * dx + dy * dy > max_d2) continue;
      if (!classes_compatible(c.classes.rule, track_class, d.object_class)) continue;
      const PositionFit fit = t.filter.position_fit(d.box.x_m, d.box.y_m);
      const bool close = fit.mahalanobis2 <= c.gating.mahalanobis_chi2;
      const auto overlaps = [&] { return geometry::bev_iou(track_box, d.box) >= c.gating.min_iou; };
      bool pass = false;
      switch (c.gating.mode) {
        case TrackGateMode::kMahalanobis:
          pass = close;
          break;
        case TrackGateMode::kIou:
          pass = overlaps();
          break;
        case TrackGateMode::kBoth:
          pass = close && overlaps();
          break;
        case TrackGateMode::kEither:
          pass = close || overlaps();
          break;
      }
      if (!pass) continue;
      const bool class_differs = track_class != msg::ObjectClass::kUnknown &&
                                 d.object_class != msg::ObjectClass::kUnknown &&
                                 track_class != d.object_class;
      costs_[r * cols + k] =
          fit.mahalanobis2 + fit.log_det_s + (class_differs ? c.classes.mismatch_cost : 0.0);
    }
  }
}

void Tracker::update_matched(Record& t, const TrackInput& d, TrackerStats& stats) {
  if (t.filter.update(d)) ++stats.heading_flips;
  ++t.hits;
  t.misses = 0;
  t.vote(d);
  t.score = smooth(t.score, d.score, config_.score_alpha);
  const double a = config_.size_alpha;
  t.z_m = smooth(t.z_m, d.box.z_m, a);
  t.length_m = smooth(t.length_m, d.box.length_m, a);
  t.width_m = smooth(t.width_m, d.box.width_m, a);
  t.height_m = smooth(t.height_m, d.box.height_m, a);
  if (!t.confirmed && t.hits >= config_.birth_hits) {
    t.confirmed = true;
    ++stats.confirmed;
  }
}

// A tentative track dies at its first miss: it has not yet shown that it is an object.
void Tracker::count_misses(const std::vector<int>& track_to_detection, TrackerStats& stats) {
  for (std::size_t r = 0; r < tracks_.size(); ++r) {
    if (track_to_detection[r] >= 0) continue;
    Record& t = tracks_[r];
    ++t.misses;
    t.score *= config_.coast_score_decay;
  }
  const auto dead = [this](const Record& t) {
    return t.misses > 0 && (!t.confirmed || t.misses >= config_.death_misses);
  };
  const auto first_dead = std::remove_if(tracks_.begin(), tracks_.end(), dead);
  stats.deleted = static_cast<std::size_t>(tracks_.end() - first_dead);
  tracks_.erase(first_dead, tracks_.end());
}

// Tracks born earlier in the loop count as existing, so two overlapping detections
// start one track.
void Tracker::give_birth(std::span<const TrackInput> detections,
                         const std::vector<int>& detection_to_track, std::int64_t stamp_ns,
                         TrackerStats& stats) {
  for (std::size_t k = 0; k < detections.size(); ++k) {
    if (detection_to_track[k] >= 0) continue;
    const TrackInput& d = detections[k];
    const bool duplicate = std::any_of(tracks_.begin(), tracks_.end(), [&](const Record& t) {
      return geometry::bev_iou(t.box(), d.box) > config_.birth_max_iou;
    });
    if (d.score < config_.birth_min_score || duplicate) {
      ++stats.not_born;
      continue;
    }
    tracks_.emplace_back(next_id_++, config_, d, stamp_ns);
    ++stats.born;
    if (tracks_.back().confirmed) ++stats.confirmed;
  }
}

void Tracker::record_histories(std::int64_t stamp_ns) {
  for (Record& t : tracks_) {
    const MotionFilter& f = t.filter;
    (void)t.history.record(
        msg::TrackState{stamp_ns, f.x_m(), f.y_m(), f.yaw_rad(), f.vx_mps(), f.vy_mps()});
  }
}

std::vector<Track> Tracker::tracks() const {
  std::vector<Track> out;
  out.reserve(tracks_.size());
  for (const Record& t : tracks_) out.push_back(snapshot(t));
  return out;
}

std::vector<Track> Tracker::confirmed_tracks() const {
  std::vector<Track> out;
  for (const Record& t : tracks_) {
    if (t.confirmed) out.push_back(snapshot(t));
  }
  return out;
}

Track Tracker::snapshot(const Record& t) const {
  const MotionFilter& f = t.filter;
  Track out;
  out.id = t.id;
  out.object_class = t.object_class();
  out.score = static_cast<float>(std::clamp(t.score, 0.0, 1.0));
  out.confirmed = t.confirmed;
  out.hits = t.hits;
  out.misses = t.misses;
  out.stamp_ns = f.stamp_ns();
  out.age_s = seconds_between(t.birth_ns, out.stamp_ns);
  out.box = t.box();
  out.vx_mps = f.vx_mps();
  out.vy_mps = f.vy_mps();
  out.yaw_rate_radps = f.yaw_rate_radps();
  out.covariance = f.covariance();
  t.history.sample(out.stamp_ns, out.history);
  // Finite difference of the filtered velocity: model-free, so cv and ctrv tracks
  // report it alike, and smoothed by the window (a per-tick difference is mostly noise).
  if (const msg::TrackState* oldest = t.history.oldest()) {
    const std::int64_t window_ns = std::llround(config_.accel_window_s * kNsPerS);
    const std::int64_t then_ns = std::max(out.stamp_ns - window_ns, oldest->stamp_ns);
    const std::optional<msg::TrackState> then = t.history.at(then_ns);
    if (then && then_ns < out.stamp_ns) {
      const double dt = seconds_between(then_ns, out.stamp_ns);
      out.ax_mps2 = (out.vx_mps - then->vx_mps) / dt;
      out.ay_mps2 = (out.vy_mps - then->vy_mps) / dt;
    }
  }
  return out;
}

std::optional<TrackVelocity> Tracker::velocity_at(const msg::Box3& world_box,
                                                  std::int64_t stamp_ns) const {
  std::optional<TrackVelocity> best;
  for (const Record& t : tracks_) {
    if (!t.confirmed) continue;
    const std::optional<msg::TrackState> s = t.history.extrapolated(stamp_ns);
    if (!s) continue;
    const double d = std::hypot(s->x_m - world_box.x_m, s->y_m - world_box.y_m);
    if (d > config_.velocity_lookup_gate_m || (best && d >= best->distance_m)) continue;
    best = TrackVelocity{t.id, s->vx_mps, s->vy_mps, d};
  }
  return best;
}

}  // namespace cooperrisk::fusion
