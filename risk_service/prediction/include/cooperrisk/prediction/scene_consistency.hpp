#pragma once
// Scene-consistent (joint) modes: from every object's marginal modes, M scene hypotheses
// in which the predicted boxes of different objects do not overlap.
//
// Boxes: object i in mode j at future step k is the oriented box centred on the mode's
// mean, yawed by its heading, with the length and width of the object's current box
// (the TOR convention of eval/prediction_metrics.hpp). Two modes of two objects CONFLICT
// when their boxes intersect (geometry::bev_intersection_area > 0) at any common future
// step; the current boxes do not count.
//
// Selection. Hypothesis j starts from every object's j-th most likely marginal mode (its
// most likely one when it has fewer than j + 1 modes), then a local search repairs the
// conflicts: objects in conflict are revisited in id order and each takes the mode that
// minimises  -log w(mode) + overlap_penalty * (number of conflicts with the others'
// current modes), until a sweep changes nothing (at most max_sweeps). Identical
// hypotheses are merged. Hypothesis weight = the mean, over the objects with more than
// one mode, of the marginal weight of the mode it gives them (every object's modes
// carry their marginal weights; so do the hypotheses when all objects agree), normalised
// to 1; uniform when no object has a choice.
//
// Output: every object gets exactly one mode per hypothesis (mode j = hypothesis j),
// each carrying the hypothesis weight. Pure; metres, radians; any common frame.

#include <span>
#include <vector>

#include "cooperrisk/msg/prediction_set.hpp"

namespace cooperrisk::prediction {

struct SceneConfig {
  /// Choose joint modes (PredictionSet::joint_modes = true); false keeps the marginals.
  bool enabled = true;
  /// Cost of one conflict in units of -log(weight): 4 prefers a mode 55 times less likely
  /// over one conflict.
  double overlap_penalty = 4.0;
  /// Upper bound on the repair sweeps per hypothesis.
  int max_sweeps = 8;

  template <class V>
  void visit_config(V& v) {
    v("enabled", enabled, "choose scene-consistent joint modes (joint_modes = true)");
    v("overlap_penalty", overlap_penalty, "cost of one box conflict in -log(weight) units");
    v("max_sweeps", max_sweeps, "most conflict-repair sweeps per hypothesis");
  }
};

/// An object's marginal forecast and the footprint its future boxes have.
struct SceneObject {
  msg::ObjectPrediction prediction;  ///< >= 1 mode, weights summing to 1
  double length_m = 0.0;
  double width_m = 0.0;
};

/// Statistics of one selection (for tests and tuning).
struct SceneStats {
  int hypotheses = 0;
  /// Conflicting object pairs summed over the hypotheses before / after the repair.
  int conflicts_before = 0;
  int conflicts_after = 0;
};

/// Replaces every object's modes by `max_modes` (or fewer, after merging) joint modes as
/// described above. Objects are not reordered.
SceneStats select_joint_modes(std::span<SceneObject> objects, int max_modes,
                              const SceneConfig& config);

/// True when mode `a` of an object with footprint (la, wa) and mode `b` of one with
/// (lb, wb) overlap at a common future step.
[[nodiscard]] bool modes_overlap(const msg::PredictedMode& a, double la, double wa,
                                 const msg::PredictedMode& b, double lb, double wb);

}  // namespace cooperrisk::prediction
