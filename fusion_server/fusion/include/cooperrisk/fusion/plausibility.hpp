#pragma once
// A simple misbehaviour check of shared detections (application level, beyond the
// input gate's per-field checks): an object one agent claims at a place that another
// agent sees clearly, while that agent reports nothing there, is implausible. Such a
// detection is flagged and its score scaled down before fusion, so a ghost injected by
// one agent cannot outvote what the others see; counted per agent on v2x/status.
//
// A witness W contradicts a detection d of agent A when
//   1. W is another agent whose frame was captured within max_stamp_gap_s of A's;
//   2. d's centre lies between min_witness_distance_m and clear_range_fraction x W's
//      sensor range from W's sensor (horizontal distance);
//   3. nothing known blocks the sight line from W's sensor to d's centre: no static
//      blocker (the scenario's buildings) and no box detected by any agent, other than
//      boxes within match_radius_m of d (d itself and its duplicates), comes within
//      sight_margin_m of the line;
//   4. W reports no detection whose centre is within match_radius_m of d's.
// d is flagged when at least min_contradictions witnesses contradict it and no witness
// with a clear view confirms it (condition 4 false). Positions are the agents' shared
// world poses (with their link's pose noise): match_radius_m absorbs that and the
// motion within max_stamp_gap_s.
//
// Frames: world ENU, metres, seconds, nanosecond stamps; the check is in the BEV.
// Threading: pure functions.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "cooperrisk/fusion/source_frame.hpp"
#include "cooperrisk/geometry/polygon.hpp"

namespace cooperrisk::fusion {

struct PlausibilityConfig {
  bool enabled = true;
  /// A witness judges only places within this fraction of its sensor range (its
  /// detector's recall falls with range).
  double clear_range_fraction = 0.5;
  /// ... and not closer than this to its sensor (a mast's or roof's blind spot) [m].
  double min_witness_distance_m = 4.0;
  /// A witness detection this close to the claim (centres, BEV) confirms it; boxes this
  /// close are the claimed object itself and do not block the view [m].
  double match_radius_m = 3.0;
  /// A box or blocker this close to the sight line hides the place [m].
  double sight_margin_m = 0.5;
  /// Frames captured further apart than this are not compared [s].
  double max_stamp_gap_s = 0.15;
  /// Contradicting witnesses that flag a detection.
  std::uint32_t min_contradictions = 1;
  /// Score multiplier of a flagged detection (in [0, 1]).
  double flagged_score_factor = 0.2;

  template <class V>
  void visit_config(V& v) {
    v("enabled", enabled, "misbehaviour check of shared detections");
    v("clear_range_fraction", clear_range_fraction,
      "a witness judges places within this fraction of its sensor range");
    v("min_witness_distance_m", min_witness_distance_m, "nor closer than this to its sensor [m]");
    v("match_radius_m", match_radius_m, "a witness detection this close confirms the claim [m]");
    v("sight_margin_m", sight_margin_m, "a box this close to the sight line hides the place [m]");
    v("max_stamp_gap_s", max_stamp_gap_s, "frames further apart in capture time are not compared [s]");
    v("min_contradictions", min_contradictions, "contradicting witnesses that flag a detection");
    v("flagged_score_factor", flagged_score_factor, "score multiplier of a flagged detection");
  }
};

/// nullopt if fine, else a message naming the key.
[[nodiscard]] std::optional<std::string> validate(const PlausibilityConfig& config);

/// One agent's shared frame and its sensor's range (from its AgentInfo).
struct PlausibilitySource {
  const SourceFrame* frame = nullptr;
  double sensor_range_m = 0.0;
};

struct PlausibilityVerdict {
  /// [source][detection]: flagged as implausible.
  std::vector<std::vector<bool>> flagged;
  /// Detections that at least one witness could judge (clear view), and of those the
  /// flagged ones.
  std::size_t witnessed = 0;
  std::size_t flagged_count = 0;
};

/// Checks every detection of every source against the other sources. `blockers` are
/// static view blockers (building footprints) in the world frame.
[[nodiscard]] PlausibilityVerdict check_plausibility(const PlausibilityConfig& config,
                                                     std::span<const PlausibilitySource> sources,
                                                     std::span<const geometry::Polygon> blockers);

/// Distance [m] between the segments a-b and c-d (0 when they cross).
[[nodiscard]] double segment_distance(const geometry::Vec2& a, const geometry::Vec2& b,
                                      const geometry::Vec2& c, const geometry::Vec2& d);

}  // namespace cooperrisk::fusion
