#pragma once
// Trajectory-prediction metrics (REFERENCE.md section 4): minADE / minFDE (Waymo
// convention, K = 6, and K = 1 on the top-weighted mode), miss rate, EPA (ViP3D) and
// TOR (the paper's trajectory overlap rate). Exact definitions, per frame F (one ego
// view at one time) and over a dataset D (a sequence of frames):
//
//  * Matching. Predicted agents = the objects of the PredictionSet that have a mode and
//    whose track (same track_id) is given; their current position is the track's box
//    centre. Ground-truth agents = GroundTruthFuture entries, current position = their
//    box centre. One optimal assignment (Hungarian, assignment::solve: most pairs first,
//    then least total distance) on the Euclidean distance of current positions; pairs
//    farther apart than `match_distance_m` (tau = 2 m) are forbidden. Every metric below
//    uses this one matching (with ground-truth histories the ids agree and every
//    distance is 0).
//  * Displacement. Step k of a mode is compared with ground-truth step k (same index;
//    |t_s difference| <= 1 ms, else the prediction is malformed and left out). For a
//    matched pair and a mode j: ADE_j = mean over the VALID ground-truth steps of the
//    Euclidean distance between the mode mean and the ground truth; FDE_j = that
//    distance at the LAST ground-truth step, defined only when that step is valid.
//    minADE = min over the top-K modes by weight (ties: earlier mode) of ADE_j; minFDE =
//    min over the same modes of FDE_j, taken independently (possibly another mode).
//    K1 variants: ADE and FDE of the single highest-weighted mode.
//    Dataset values: mean over matched pairs (minADE: with >= 1 valid step; minFDE:
//    with a valid last step). Miss rate = fraction of matched pairs with a valid last
//    step whose minFDE > `miss_threshold_m` (2 m).
//  * EPA. Per frame: hits = matched pairs with a valid last step and minFDE <=
//    miss_threshold_m; fp = predicted agents - matched pairs; gt = ground-truth agents
//    with a valid last step. Over D the counts are summed first:
//    EPA = max(0, (sum hits - alpha * sum fp) / sum gt), alpha = 0.5 (EpaCounts).
//  * TOR. Boxes: object i in mode j at step s is the oriented box with the mode's mean
//    as centre, its heading_rad as yaw and the length/width of the object's current
//    track box. Two such trajectories OVERLAP when at ANY common future step s (index,
//    t > 0; the current boxes do not count) their footprints intersect with an area
//    > 0 (geometry::bev_intersection_area). Weights w_ij are normalised to sum 1 per
//    object (uniform when the sum is not positive); all modes count, not only the top K.
//    For an unordered pair {i, k} of distinct predicted agents:
//      marginal modes: P_ik = sum_j sum_j' w_ij * w_kj' * overlap(i j, k j'),
//      joint modes:    P_ik = sum_j w_ij * overlap(i j, k j) (scene hypothesis j of both;
//                      j up to the smaller mode count).
//    P_ik = P_ki, so ordered and unordered pairs give the same mean. TOR over D = sum of
//    P_ik over every pair of every frame / number of such pairs (frames with fewer than
//    two predicted agents add no pairs). It is a probability in [0, 1].
//
// Frames: predictions, tracks and ground truth of a frame in the same frame (the ego
// frame of the PredictionSet); metres, seconds after the prediction stamp, radians.
// Threading: pure functions; an accumulator is a plain value.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "cooperrisk/msg/fused_objects.hpp"
#include "cooperrisk/msg/prediction_set.hpp"

namespace cooperrisk::eval {

/// One future ground-truth state, `t_s` after the frame's time.
struct FuturePoint {
  double t_s = 0.0;
  double x_m = 0.0;
  double y_m = 0.0;
  double heading_rad = 0.0;
  /// False when the data have no state at this time (the step is skipped).
  bool valid = true;
};

/// The ground truth of one agent in one frame: its current box and its future.
struct GroundTruthFuture {
  std::uint32_t object_id = 0;
  msg::ObjectClass object_class = msg::ObjectClass::kUnknown;
  /// Current box (centre = current position).
  msg::Box3 box;
  /// Future steps, ascending t_s (the project's: 0.5, 1.0, ..., 3.0 s).
  std::vector<FuturePoint> steps;
};

struct PredictionMetricsConfig {
  /// K of minADE / minFDE: the K highest-weighted modes count (>= 1).
  std::size_t k_modes = 6;
  /// tau: matching gate on current positions [m] (> 0).
  double match_distance_m = 2.0;
  /// A matched agent is missed when its minFDE is above this [m] (> 0).
  double miss_threshold_m = 2.0;
  /// alpha: weight of an unmatched prediction in EPA (>= 0).
  double epa_false_positive_weight = 0.5;

  template <class V>
  void visit_config(V& v) {
    v("k_modes", k_modes, "K of minADE/minFDE: highest-weighted modes that count");
    v("match_distance_m", match_distance_m, "EPA tau: gate on current positions [m]");
    v("miss_threshold_m", miss_threshold_m, "miss when minFDE is above this [m]");
    v("epa_false_positive_weight", epa_false_positive_weight, "EPA alpha");
  }
};

/// Displacement errors of one prediction against one ground truth [m].
struct DisplacementErrors {
  /// Over the top-K modes; nullopt when no ground-truth step is valid.
  std::optional<double> min_ade_m;
  /// Over the top-K modes; nullopt when the last ground-truth step is invalid.
  std::optional<double> min_fde_m;
  /// The top-weighted mode's ADE and FDE (K = 1).
  std::optional<double> ade_top1_m;
  std::optional<double> fde_top1_m;
};

/// The errors of `prediction` against `truth` (definitions above); nullopt when the
/// prediction has no mode or a mode's steps do not cover the ground-truth steps.
[[nodiscard]] std::optional<DisplacementErrors> displacement_errors(
    const msg::ObjectPrediction& prediction, const GroundTruthFuture& truth, std::size_t k_modes);

/// The modes' indices by descending weight (ties: lower index first), at most `k`.
[[nodiscard]] std::vector<std::size_t> top_modes(const msg::ObjectPrediction& prediction,
                                                 std::size_t k);

/// P_ik of two predicted agents (TOR above); `box_a`, `box_b` give the footprint sizes.
[[nodiscard]] double overlap_probability(const msg::ObjectPrediction& a, const msg::Box3& box_a,
                                         const msg::ObjectPrediction& b, const msg::Box3& box_b,
                                         bool joint_modes);

/// Sum of P_ik over the pairs of one frame, and the number of pairs.
struct OverlapSum {
  double probability_sum = 0.0;
  std::size_t pairs = 0;
};

/// TOR terms of one frame: every pair of predictions that have a mode and a track.
[[nodiscard]] OverlapSum trajectory_overlap(const msg::PredictionSet& predictions,
                                            std::span<const msg::TrackedObject> tracks);

/// EPA's counts, summed over frames.
struct EpaCounts {
  std::size_t hits = 0;
  std::size_t predicted = 0;
  std::size_t matched = 0;
  /// Ground-truth agents with a valid last step.
  std::size_t ground_truth = 0;
  void add(const EpaCounts& other);
  /// max(0, (hits - alpha (predicted - matched)) / ground_truth); nullopt when
  /// ground_truth = 0.
  [[nodiscard]] std::optional<double> value(double alpha) const;
};

/// The dataset's metrics (nullopt = undefined: nothing to average).
struct PredictionMetrics {
  std::size_t frames = 0;
  std::size_t predicted_agents = 0;
  std::size_t ground_truth_agents = 0;
  std::size_t matched_agents = 0;
  /// Predictions left out: no mode or no track (not predicted agents), or matched but
  /// with steps that do not cover the ground truth's (matched, never a hit).
  std::size_t malformed_predictions = 0;
  std::optional<double> min_ade_m;
  std::optional<double> min_fde_m;
  std::optional<double> min_ade_k1_m;
  std::optional<double> min_fde_k1_m;
  std::optional<double> miss_rate;
  EpaCounts epa_counts;
  std::optional<double> epa;
  std::size_t overlap_pairs = 0;
  std::optional<double> tor;
};

/// Accumulates frames; result() at any time gives the metrics so far.
class PredictionMetricsAccumulator {
 public:
  /// Throws std::invalid_argument when a config value is out of range (configuration).
  explicit PredictionMetricsAccumulator(const PredictionMetricsConfig& config = {});

  /// One frame: the predictor's output, its input tracks and the ground truth.
  void add(const msg::PredictionSet& predictions, std::span<const msg::TrackedObject> tracks,
           std::span<const GroundTruthFuture> truth);
  /// Adds another accumulator's frames (same config assumed).
  void merge(const PredictionMetricsAccumulator& other);
  [[nodiscard]] PredictionMetrics result() const;

 private:
  struct Sums {
    double ade = 0.0, fde = 0.0, ade_k1 = 0.0, fde_k1 = 0.0;
    std::size_t ade_n = 0, fde_n = 0, misses = 0;
  };
  PredictionMetricsConfig config_;
  PredictionMetrics counts_;
  Sums sums_;
  double overlap_sum_ = 0.0;
};

}  // namespace cooperrisk::eval
