#pragma once
// The recent states of one object and their resampling onto the predictor's grid
// (REFERENCE.md section 1: 2 s of history at 2 Hz). Used by the tracker for its tracks
// and by the fusion node for ground-truth tracks (gt perception mode: ids from the
// ground truth, no filter), so it knows nothing about filters.
//
// Sampling rule (the one choice to know): sample(now) returns the states at exactly
// now - k * period for k = K, ..., 1, 0 with K = floor(length / period), oldest first.
// Each is the LINEAR INTERPOLATION of the two records around that time (yaw along the
// shorter arc), so the 10 Hz update stamps need not fall on the 2 Hz grid and a sample
// never jumps by a tick. A time up to `tolerance` outside the recorded span takes the
// end record's state; a time further out has no sample, so a young object has fewer
// samples (those it has are still the newest ones, oldest first). Every sample carries
// its exact grid stamp, not the stamp of a record.
//
// Frame: whatever the caller records (the tracker: world). Units: ns, m, rad, m/s.
// Threading: a plain value; not synchronised.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "cooperrisk/msg/fused_objects.hpp"

namespace cooperrisk::fusion {

class StateHistory {
 public:
  /// period_s > 0, length_s >= 0, tolerance_s >= 0 (all finite); throws
  /// std::invalid_argument otherwise (a configuration error, caught at start-up).
  StateHistory(double period_s, double length_s, double tolerance_s);

  /// Appends a state. Stamps must increase: a state at the newest stamp replaces the
  /// newest record, an older one is ignored (returns false). Records older than the
  /// history needs (length + period before the newest, plus the one record before that
  /// for interpolation) are dropped.
  bool record(const msg::TrackState& state);

  /// The state at `stamp_ns` by the sampling rule above; nullopt outside the recorded
  /// span by more than the tolerance, or when empty.
  [[nodiscard]] std::optional<msg::TrackState> at(std::int64_t stamp_ns) const;

  /// Like at() but outside the recorded span the nearest end record is moved at its
  /// own velocity (constant-velocity extrapolation); nullopt only when empty.
  [[nodiscard]] std::optional<msg::TrackState> extrapolated(std::int64_t stamp_ns) const;

  /// The samples at now_ns - k * period, oldest first (see the sampling rule). `out`
  /// is overwritten; its capacity is reused.
  void sample(std::int64_t now_ns, std::vector<msg::TrackState>& out) const;
  [[nodiscard]] std::vector<msg::TrackState> sample(std::int64_t now_ns) const;

  /// The newest / oldest kept record, or nullptr when empty.
  [[nodiscard]] const msg::TrackState* latest() const;
  [[nodiscard]] const msg::TrackState* oldest() const;
  [[nodiscard]] bool empty() const { return records_.empty(); }
  [[nodiscard]] std::size_t size() const { return records_.size(); }
  void clear() { records_.clear(); }

  [[nodiscard]] std::int64_t period_ns() const { return period_ns_; }
  /// K + 1: the number of samples of an object at least `length` old.
  [[nodiscard]] std::size_t max_samples() const { return max_samples_; }

 private:
  std::int64_t period_ns_;
  std::int64_t tolerance_ns_;
  std::int64_t retention_ns_;
  std::size_t max_samples_;
  std::deque<msg::TrackState> records_;
};

/// The state a fraction `w` in [0, 1] of the way from `a` to `b` (yaw along the
/// shorter arc, wrapped to (-pi, pi]); the stamp is interpolated too.
[[nodiscard]] msg::TrackState interpolate(const msg::TrackState& a, const msg::TrackState& b,
                                          double w);

/// `angle` wrapped to (-pi, pi].
[[nodiscard]] double wrap_angle(double angle);

}  // namespace cooperrisk::fusion
