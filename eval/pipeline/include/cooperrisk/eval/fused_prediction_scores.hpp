#pragma once
// Prediction metrics of the fused view (Table 1's minADE, minFDE, EPA, TOR): the risk
// service's PredictionSets of a planning run (planning_run.hpp) scored against the
// ground-truth futures of the run, with eval::PredictionMetricsAccumulator (its
// matching and definitions, prediction_metrics.hpp).
//
// Frames: one per CAV and tick whose PredictionSet has the fusion node's view of the same
// stamp (its tracks are the predictor's input) and whose whole horizon (future_steps x
// future_period_s) lies inside the run; the last seconds of a run are not scored.
// Ground truth of a frame: every ground-truth object at the tick but the ego itself whose
// box centre lies in the evaluation range of the view's ego frame (the PredictionSet's
// ego_pose), as GroundTruthFuture in that frame: the current box and the states at
// t + k * future_period_s, k = 1..future_steps, taken from the ticks at those times
// (1 ms tolerance); a step is invalid when the object is absent at that tick.
//
// Threading: pure functions.

#include <cstddef>
#include <string>
#include <vector>

#include "cooperrisk/eval/perception_pipeline.hpp"
#include "cooperrisk/eval/planning_run.hpp"
#include "cooperrisk/eval/prediction_metrics.hpp"
#include "cooperrisk/eval/prediction_samples.hpp"

namespace cooperrisk::eval {

struct FutureSpec {
  std::size_t future_steps = 6;
  double future_period_s = 0.5;
};

/// The ground-truth futures of tick `tick` of `truth` (ascending stamps) in the frame
/// `ego_pose`, without `ego_id`'s own object (rules above).
[[nodiscard]] std::vector<GroundTruthFuture> ground_truth_futures(
    const std::vector<msg::GroundTruth>& truth, std::size_t tick, const std::string& ego_id,
    const msg::Pose3& ego_pose, const EvaluationRange& range, const FutureSpec& spec = {});

/// Prediction samples of the fused view (training data with detector and tracker noise,
/// cooperrisk-train --histories): at every tick of `ticks` (one fusion node's records)
/// whose stamp is `history_length_s` + n x `sample_period_s` after the first tick (1 ms
/// tolerance), one sample per ego view. Its objects are the view's tracks (the tracker's
/// boxes, velocities and histories, the predictor's real input) that one optimal
/// assignment on current positions (pairs beyond `match_distance_m` forbidden, as the
/// metrics match) pairs with a ground-truth future (ground_truth_futures, range of the
/// view's ego frame) whose every step is valid; futures = those matches. Unmatched tracks
/// (false positives) and unmatched ground truth are left out; views left empty too.
[[nodiscard]] std::vector<PredictionSample> fused_samples(const std::vector<ViewRecord>& ticks,
                                                          const SampleConfig& config = {},
                                                          double match_distance_m = 2.0);

/// The metrics of every scored frame of `result` (fusion node "fusion").
[[nodiscard]] PredictionMetrics score_fused_predictions(const PlanningResult& result,
                                                        const EvaluationRange& range = {},
                                                        const PredictionMetricsConfig& config = {},
                                                        const FutureSpec& spec = {});

}  // namespace cooperrisk::eval
