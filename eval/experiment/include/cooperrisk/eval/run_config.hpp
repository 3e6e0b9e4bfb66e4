#pragma once
// One experiment as a YAML file (`cooperrisk run CONFIG`, the runs of `cooperrisk sweep`):
// which scenario, how long, which perception mode, predictor, detector and V2X link, and
// whether the planners run, open or closed loop. Every key is optional; the defaults are
// the member initializers below and those of the nested component configs (the link's,
// the risk field's, the MPC's), so a run config says only what differs. Reference YAML:
// `cooperrisk config defaults run`; ready ones in deploy/experiments/.
//
//   name: noisy_link
//   scenario: ../scenarios/t_junction.yaml   # relative to this file; "" = embedded default
//   duration_s: 20
//   perception: v2x                          # v2x | single | gt
//   predictor: cooperrisk
//   link: {latency_fixed_s: 0.3, position_noise_m: 0.5}
//
// Threading: plain values.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "cooperrisk/eval/planning_run.hpp"

namespace cooperrisk::eval {

struct RunConfig {
  /// Label of the run in metrics.json and reports; "" = the scenario's name.
  std::string name;
  /// Scenario file (deploy/scenarios/*.yaml); a relative path is taken from the config
  /// file's directory. "" = the caller's default (the CLI: the embedded crossroad_signal).
  std::string scenario;
  /// Replaces the scenario's seed (layout and traffic); null = the file's.
  std::optional<std::uint64_t> seed;
  double duration_s = 20.0;
  PerceptionMode perception = PerceptionMode::kV2x;
  /// Registry name of the risk service's predictor (`cooperrisk predict-eval --help`).
  std::string predictor = "map";
  agents::DetectorKind detector = agents::DetectorKind::kModel;
  /// Every agent's V2X link (latency, jitter, loss, pose noise).
  agents::LinkConfig link;
  /// The planners (per CAV the risk-aware MPC and its risk-blind baseline) run: CR.
  /// false: perception and prediction only (faster; CR is null).
  bool planning = true;
  /// The CAVs drive the risk-aware plans (closed-loop collisions and progress).
  bool closed_loop = false;
  /// The bus the run's nodes share: inproc (deterministic, default), or fastdds / cyclone
  /// (one DDS participant on loopback; the run is scored from its recording).
  bus::BusKind bus = bus::BusKind::kInProcess;
  /// World time of the risk map kept per CAV for the figures [s].
  double snapshot_time_s = 8.0;
  risk::RiskFieldConfig risk;
  planner::MpcConfig mpc;
  PlanCollisionConfig collision;
  /// Fusion's misbehaviour check of shared detections (v2x perception).
  fusion::PlausibilityConfig plausibility;

  template <class V>
  void visit_config(V& v) {
    v("name", name, "label of the run in metrics.json; empty = the scenario's name");
    v("scenario", scenario,
      "scenario file, relative to this config file; empty = the embedded default");
    v("seed", seed, "replaces the scenario's seed; null = the file's");
    v("duration_s", duration_s, "simulated seconds at 10 Hz");
    v("perception", perception, "v2x (late fusion), single (the ego alone) or gt");
    v("predictor", predictor, "the risk service's predictor (registry name)");
    v("detector", detector, "model (calibrated error model) or pcl (LiDAR + PCL)");
    v("link", link, "every agent's V2X link");
    v("planning", planning, "run the planners (risk-aware and risk-blind): CR");
    v("closed_loop", closed_loop, "the CAVs drive the risk-aware plans");
    v("bus", bus, "inproc, or fastdds / cyclone (the nodes talk over DDS on loopback)");
    v("snapshot_time_s", snapshot_time_s, "world time of the risk map kept for figures [s]");
    v("risk", risk, "risk field of the risk service and the planners");
    v("mpc", mpc, "the planners' MPC (risk_weight is the risk-aware variant's)");
    v("collision", collision, "CR: ego box margin and truth lookup");
    v("plausibility", plausibility, "fusion's misbehaviour check of shared detections (v2x)");
  }
};

/// Checks the values a YAML type check cannot: duration_s in (0, 3600], a known
/// predictor, snapshot_time_s >= 0. Throws std::invalid_argument naming the key.
void validate(const RunConfig& config);

/// A run config loaded from `file` (config::ConfigError naming the file, key and line on
/// a bad key or value; std::invalid_argument from validate()), its scenario path made
/// absolute from the file's directory.
[[nodiscard]] RunConfig load_run_config(const std::filesystem::path& file);

/// The planning settings of `config` on `scenario` (the loaded scenario file or the
/// caller's default), with the seed override applied; a DDS bus uses `dds_domain` on
/// loopback.
[[nodiscard]] PlanningSettings planning_settings(const RunConfig& config,
                                                 sim::ScenarioConfig scenario,
                                                 std::uint32_t dds_domain = 0);

}  // namespace cooperrisk::eval
