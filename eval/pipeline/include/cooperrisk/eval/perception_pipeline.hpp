#pragma once
// The perception pipeline in one process, for measurements and the demo: the world node,
// the scenario's agents (LiDAR + detector + V2X link) and one or more fusion nodes on the
// in-process bus, in lock-step (each fusion node waits for every agent's report, the world
// for every node's). The same real nodes run across processes over DDS in the system
// tests; here a run is deterministic and needs no network.
//
// Measurements per fusion node and ego, at every tick (GT = the world's ground truth at
// the tick, all objects inside the ego's evaluation range but the ego, REFERENCE.md §4):
// AP@0.5 of the fused detections (before tracking), and the mean centre error of the
// fused detections matched to GT (greedy by score, BEV IoU >= 0.5 or, for the position
// error, centre distance <= 2 m).

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "cooperrisk/agents/agent_node.hpp"
#include "cooperrisk/bus/bus_factory.hpp"
#include "cooperrisk/eval/average_precision.hpp"
#include "cooperrisk/fusion/fusion_node.hpp"
#include "cooperrisk/sim/world_node.hpp"

namespace cooperrisk::eval {

using fusion::EvaluationRange;
using fusion::FusionNodeConfig;
using fusion::FusionNodeCounters;
using fusion::PerceptionMode;

/// Nodes a caller adds to a run (e.g. the risk service), see PipelineSettings::add_nodes.
struct AddedNodes {
  std::vector<std::string> lock_step_names;  // the world waits for these too
  std::shared_ptr<void> owner;               // released at the end of the run, before the bus
};

struct PipelineSettings {
  /// The scenario file (deploy/scenarios/<name>.yaml), or empty to use `scenario`.
  std::string scenario_file;
  sim::ScenarioConfig scenario;
  double duration_s = 10.0;
  agents::DetectorKind detector = agents::DetectorKind::kModel;
  agents::LinkConfig link;  // every agent's
  std::vector<FusionNodeConfig> fusions;
  /// CAVs follow their v2x/plan (the world's closed loop); otherwise the traffic model
  /// drives them.
  bool closed_loop = false;
  /// The bus every node of the run shares. In-process (default): deterministic, and the
  /// per-tick records of PipelineResult::ticks / own_frames / shared_frames are kept.
  /// Fast DDS or Cyclone: one participant in this process on `dds`, the nodes talk through
  /// DDS (lock-step by the world's protocol, ticks resent while a report is missing); DDS
  /// orders samples per instance only, so the per-tick records are left empty — score
  /// such a run from its recording (observe it with a Recorder; recorded_run.hpp), which
  /// groups by stamp. After the last tick the run waits for every node's report and
  /// then delivers what is still in flight for `dds_drain_s`.
  bus::BusKind bus = bus::BusKind::kInProcess;
  bus::DdsConfig dds = bus::loopback_dds_config(0);
  double dds_drain_s = 0.3;
  /// Optional: builds more nodes on the run's bus once the fusion nodes exist; the run
  /// keeps them (AddedNodes::owner) while the bus and the world source live.
  std::function<AddedNodes(bus::Bus&, const sim::WorldSource&)> add_nodes;
};

struct ViewRecord {
  msg::GroundTruth truth;                                 // the tick's ground truth
  std::map<std::string, msg::DetectionFrame> detections;  // per ego, ego frame
  std::map<std::string, msg::FusedObjects> objects;       // per ego
};

struct PipelineResult {
  /// Per fusion node (by node_name): one record per tick.
  std::map<std::string, std::vector<ViewRecord>> ticks;
  /// Agents' shared frames and CAVs' own frames as they were published, by tick stamp.
  std::map<std::int64_t, std::vector<msg::DetectionFrame>> own_frames;
  std::map<std::int64_t, std::vector<msg::DetectionFrame>> shared_frames;
  std::vector<std::string> agent_ids;
  std::map<std::string, FusionNodeCounters> fusion_counters;
  double wall_s = 0.0;
};

struct ViewScore {
  eval::ApResult ap;
  double mean_position_error_m = 0.0;  // fused detections within 2 m of a GT box
  std::size_t position_matches = 0;
  std::size_t views = 0;
};

[[nodiscard]] std::vector<msg::Box3> ground_truth_in_view(const msg::GroundTruth& truth,
                                                          const std::string& ego_id,
                                                          const msg::Pose3& ego_pose,
                                                          const EvaluationRange& range);

/// The configs of the nodes run_pipeline() runs (and `cooperrisk deploy` writes for one
/// process each): an agent per agent of the scenario's site (detector and link of the
/// settings), the fusion nodes waiting for every agent, and the world in lock-step with
/// all of them (closed_loop of the settings). Throws std::runtime_error for a scenario
/// whose site cannot be built.
struct PipelineNodeConfigs {
  std::vector<agents::AgentNodeConfig> agents;
  std::vector<FusionNodeConfig> fusions;
  sim::WorldNodeConfig world;
};
[[nodiscard]] PipelineNodeConfigs pipeline_node_configs(const PipelineSettings& settings,
                                                        const sim::ScenarioConfig& scenario);

[[nodiscard]] PipelineResult run_pipeline(const PipelineSettings& settings);

[[nodiscard]] ViewScore score_detections(const std::vector<ViewRecord>& ticks,
                                         const EvaluationRange& range, std::size_t skip_ticks = 0);

/// A fusion node named `name` whose outputs go to `<name>/fused_objects` and
/// `<name>/fused_detections` (several side by side on the same agents).
[[nodiscard]] FusionNodeConfig fusion_named(const std::string& name, PerceptionMode mode);

}  // namespace cooperrisk::eval
