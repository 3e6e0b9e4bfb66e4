#pragma once
// A run rebuilt from its recording (`cooperrisk eval RECORDING`): the messages the live
// run scored, regrouped as run_planning() groups them, so run_metrics_row() gives the
// live run's metrics from the recording alone.
//
// What is read (topics as the default nodes publish them; others are ignored):
//  * v2x/ground_truth: the truth, one frame per world frame (ascending, duplicates
//    dropped: a replayed and a live copy of a frame are the same frame).
//  * v2x/fused_detections and v2x/fused_objects: the fusion server's view per ego, filed
//    under the truth frame of the same stamp (capture_stamp_ns / stamp_ns); a view
//    whose stamp has no truth frame is counted in `unmatched_views` and not scored.
//  * v2x/predictions: per ego, in stamp order.
//  * v2x/plan and <name>/plan: one plan variant per topic. Names and order come from
//    the run_metadata key `plan_variants` ("risk_aware,risk_blind": the first is on
//    v2x/plan), else v2x/plan is "primary" and <name>/plan is <name>.
//  * v2x/status: stage latencies (mean and max per stage over every report).
//  * v2x/ego_detections and v2x/detections: the agents' frames, filed under the latest
//    truth frame received before them (figures only).
//  * CAVs: the egos of the fused views.
// Messages are taken in receive order, and regrouped by stamp: a replay whose topics
// arrive interleaved differently still gives the same groups.
//
// Threading: pure functions.

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "cooperrisk/eval/planning_run.hpp"
#include "cooperrisk/eval/recording.hpp"
#include "cooperrisk/eval/run_metrics.hpp"

namespace cooperrisk::eval {

struct RecordedRun {
  PlanningResult result;
  RunLabels labels;  ///< scenario, perception, predictor from metadata
  std::map<std::string, std::string> metadata;
  /// The CAVs drove their plans (run_metadata closed_loop = true): the row's closed-loop
  /// keys are of this run.
  bool closed_loop = false;
  std::size_t messages = 0;
  std::size_t unmatched_views = 0;  ///< fused views without a truth frame of their stamp
  std::size_t duplicate_truth_frames = 0;
};

/// Rebuilds the run from `messages` (any order; sorted by receive time here) and the
/// recording's metadata; plans are scored with `collision`.
[[nodiscard]] RecordedRun rebuild_run(std::vector<RecordedMessage> messages,
                                      const std::map<std::string, std::string>& metadata,
                                      const PlanCollisionConfig& collision = {});

/// Opens `path` and rebuilds its run; the reader's error (naming the file) when it
/// cannot be read, or "<path>: no ground truth (v2x/ground_truth) in the recording".
[[nodiscard]] Result<RecordedRun> load_recorded_run(const std::string& path,
                                                    const PlanCollisionConfig& collision = {});

/// run_metadata keys a live run stores so that its recording can be labelled:
/// scenario, perception, predictor, plan_variants, closed_loop and run_config (the run
/// config, JSON).
[[nodiscard]] std::map<std::string, std::string> run_metadata_of(const RunLabels& labels,
                                                                 bool closed_loop,
                                                                 const nlohmann::json& run_config);

}  // namespace cooperrisk::eval
