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

#include "cooperrisk/eval/planning_run.hpp"
#include "cooperrisk/eval/prediction_metrics.hpp"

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

/// The metrics of every scored frame of `result` (fusion node "fusion").
[[nodiscard]] PredictionMetrics score_fused_predictions(const PlanningResult& result,
                                                        const EvaluationRange& range = {},
                                                        const PredictionMetricsConfig& config = {},
                                                        const FutureSpec& spec = {});

}  // namespace cooperrisk::eval
