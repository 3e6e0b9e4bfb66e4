#pragma once
// One experiment run in this process and its outputs, shared by `cooperrisk run` and
// `cooperrisk eval` (run_command.cpp).
#include <nlohmann/json.hpp>
#include <string>

#include "cooperrisk/eval/planning_run.hpp"
#include "cooperrisk/eval/run_config.hpp"

namespace cooperrisk::tools {

struct RunOutcome {
  eval::PlanningSettings settings;
  eval::PlanningResult result;
  nlohmann::json metrics;  ///< metrics.json: {"runs": [row], "config": {...}}
};

/// The run config's facts for metrics.json's config.run and the recording's metadata.
[[nodiscard]] nlohmann::json run_config_summary(const eval::RunConfig& config,
                                                const std::string& scenario_name);

/// What a run of `config` is before it runs: its planning settings (scenario loaded, or
/// the embedded default when config.scenario is empty; the seed applied; a DDS bus on
/// `dds_domain`), its labels and the summary of its config. Shared by `cooperrisk run`
/// and `cooperrisk deploy`, so that a deployment runs exactly the nodes a run runs.
struct RunSetup {
  eval::PlanningSettings settings;
  eval::RunLabels labels;
  nlohmann::json summary;  ///< run_config_summary()
};
[[nodiscard]] RunSetup prepare_run(const eval::RunConfig& config, std::uint32_t dds_domain);

/// Runs `config` (its scenario file, or the embedded default when empty); records every
/// topic into `record_path` when not empty (required over DDS: the run is scored from
/// it); a progress bar on stderr when `progress`; a DDS bus uses `dds_domain`.
/// Throws config::ConfigError for a bad scenario file, std::runtime_error when the run
/// or the recording fails.
[[nodiscard]] RunOutcome execute_run(const eval::RunConfig& config, const std::string& record_path,
                                     bool overwrite_recording, bool progress,
                                     std::uint32_t dds_domain = 0);

/// DIR/metrics.json, run_config.yaml, report.md and (when `figures` and the run kept risk
/// maps) figure3_<cav>.png.
void write_run_outputs(const std::string& dir, const eval::RunConfig& config, const RunOutcome& run,
                       bool figures);

}  // namespace cooperrisk::tools
