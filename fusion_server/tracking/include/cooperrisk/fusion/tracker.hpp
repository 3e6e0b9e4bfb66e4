#pragma once
// Multi-object tracker of one ego view on the roadside fusion server. At every fusion
// tick (10 Hz in sim time) it takes that tick's fused detections in the WORLD frame and
//   1. predicts every track to the tick (MotionFilter),
//   2. gates (track, detection) pairs: centre distance, class rule, and a Mahalanobis
//      and/or BEV-IoU test (TrackerConfig::gating),
//   3. associates optimally (cooperrisk_assignment) on the cost
//      d^2 + ln det S (+ classes.mismatch_cost when the classes differ), the Gaussian
//      negative log-likelihood of the centre, so that an uncertain (coasting) track
//      does not win every detection just because its d^2 is small,
//   4. updates associated tracks, counts a miss on the others (a tentative track dies at
//      its first miss, a confirmed one after death_misses consecutive misses and coasts
//      on its prediction until then), starts a tentative track from every associated-
//      nothing detection that is not a duplicate, confirms a track at birth_hits hits,
//   5. records every surviving track's state in its StateHistory.
// Track ids are uint32, start at 1, increase, and are never reused by one Tracker.
// Equations, defaults and measured cost: fusion_server/tracking/README.md.
//
// Frame: world (level, ENU), metres, radians, seconds; stamps int64 ns.
// Threading: a plain object; not synchronised (the fusion node calls it from its tick).

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "cooperrisk/fusion/motion_filter.hpp"
#include "cooperrisk/fusion/state_history.hpp"
#include "cooperrisk/fusion/tracker_config.hpp"
#include "cooperrisk/msg/fused_objects.hpp"
#include "cooperrisk/msg/geometry.hpp"

namespace cooperrisk::fusion {

/// One track as the tracker reports it, at its latest stamp.
struct Track {
  std::uint32_t id = 0;
  /// Score-weighted majority of the associated detections' classes (kUnknown only when
  /// no detection named a class).
  msg::ObjectClass object_class = msg::ObjectClass::kUnknown;
  /// Exponentially smoothed detection score, decayed on misses, in [0, 1].
  float score = 0.0F;
  bool confirmed = false;
  /// Associated detections over the track's life (the first included).
  std::uint32_t hits = 0;
  /// Consecutive misses up to the latest stamp (0 = updated at it; > 0 = coasting).
  std::uint32_t misses = 0;
  /// Time since the track's first detection [s].
  double age_s = 0.0;
  std::int64_t stamp_ns = 0;
  /// Filtered centre and heading, smoothed sizes and z; world frame.
  msg::Box3 box;
  double vx_mps = 0.0;
  double vy_mps = 0.0;
  /// Finite difference of the filtered velocity over accel_window_s (or the track's
  /// age when younger; 0 for a track with one record) [m/s^2].
  double ax_mps2 = 0.0;
  double ay_mps2 = 0.0;
  double yaw_rate_radps = 0.0;
  /// Covariance of (x, y, vx, vy), 4x4 row-major.
  std::array<double, 16> covariance{};
  /// Samples at stamp_ns - k * history_period_s, oldest first, ending with the state at
  /// stamp_ns (StateHistory::sample): 5 for a track at least 2 s old with the defaults.
  std::vector<msg::TrackState> history;
  bool operator==(const Track&) const = default;
};

/// What one update() did.
struct TrackerStats {
  /// The stamp was not after the previous update's: nothing was changed.
  bool stale_stamp = false;
  std::size_t detections = 0;
  /// Detections with a non-finite field or a negative size: ignored.
  std::size_t rejected_detections = 0;
  std::size_t associated = 0;
  std::size_t born = 0;
  /// Unassociated detections that started no track (low score or a duplicate).
  std::size_t not_born = 0;
  std::size_t confirmed = 0;  ///< tracks confirmed at this update
  std::size_t deleted = 0;
  std::size_t heading_flips = 0;  ///< measured headings turned by 180 deg
  std::size_t tracks = 0;         ///< after the update
  bool operator==(const TrackerStats&) const = default;
};

/// The answer of Tracker::velocity_at().
struct TrackVelocity {
  std::uint32_t track_id = 0;
  double vx_mps = 0.0;  ///< world frame, at the asked stamp
  double vy_mps = 0.0;
  double distance_m = 0.0;  ///< from the asked box's centre to the track's at that stamp
  bool operator==(const TrackVelocity&) const = default;
};

/// Whether a detection of class `detection` may update a track of class `track`.
[[nodiscard]] bool classes_compatible(TrackClassRule rule, msg::ObjectClass track,
                                      msg::ObjectClass detection);

class Tracker {
 public:
  /// Throws std::invalid_argument with validate()'s message when `config` is unusable
  /// (start-up only).
  explicit Tracker(const TrackerConfig& config);
  ~Tracker();
  Tracker(Tracker&&) noexcept;
  Tracker& operator=(Tracker&&) noexcept;
  Tracker(const Tracker&) = delete;
  Tracker& operator=(const Tracker&) = delete;

  /// One tick: `detections` (world frame) observed at `stamp_ns`, which must be after the
  /// previous update's stamp (else nothing changes and stats.stale_stamp is set).
  TrackerStats update(std::int64_t stamp_ns, std::span<const TrackInput> detections);

  /// Every live track (tentative ones included, see Track::confirmed), in id order.
  [[nodiscard]] std::vector<Track> tracks() const;
  /// The confirmed tracks only, in id order.
  [[nodiscard]] std::vector<Track> confirmed_tracks() const;

  /// Latency compensation for late fusion: the velocity, at `stamp_ns` (a past capture
  /// stamp, typically before this tick's update), of the confirmed track whose centre
  /// at that stamp (its history, interpolated; extrapolated at its velocity outside the
  /// recorded span) is nearest `world_box`'s centre, if within velocity_lookup_gate_m.
  [[nodiscard]] std::optional<TrackVelocity> velocity_at(const msg::Box3& world_box,
                                                         std::int64_t stamp_ns) const;

  [[nodiscard]] std::size_t size() const;
  /// The id the next new track will get.
  [[nodiscard]] std::uint32_t next_id() const { return next_id_; }
  [[nodiscard]] const TrackerConfig& config() const { return config_; }

 private:
  struct Record;

  void predict_all(std::int64_t stamp_ns);
  void build_costs(std::span<const TrackInput> detections);
  void update_matched(Record& track, const TrackInput& detection, TrackerStats& stats);
  void count_misses(const std::vector<int>& track_to_detection, TrackerStats& stats);
  void give_birth(std::span<const TrackInput> detections,
                  const std::vector<int>& detection_to_track, std::int64_t stamp_ns,
                  TrackerStats& stats);
  void record_histories(std::int64_t stamp_ns);
  [[nodiscard]] Track snapshot(const Record& track) const;

  TrackerConfig config_;
  std::vector<Record> tracks_;
  std::uint32_t next_id_ = 1;
  std::optional<std::int64_t> last_stamp_ns_;
  /// Reused per update: the valid detections and the tracks x detections costs.
  std::vector<TrackInput> valid_;
  std::vector<double> costs_;
};

}  // namespace cooperrisk::fusion
