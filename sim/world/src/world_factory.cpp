// make_world: the world source a scenario names.
#include <filesystem>

#include "cooperrisk/io/commonroad.hpp"
#include "cooperrisk/io/opv2v.hpp"
#include "cooperrisk/io/tracks_csv.hpp"
#include "cooperrisk/sim/scenario.hpp"

namespace cooperrisk::sim {
namespace {

std::unique_ptr<WorldSource> failed(std::string* error, std::string message) {
  if (error != nullptr) *error = std::move(message);
  return nullptr;
}

std::unique_ptr<WorldSource> from(ReplayResult result, std::string* error,
                                  ReplayLoadReport* report) {
  if (report != nullptr) *report = result.report;
  if (!result.ok()) return failed(error, result.error);
  return std::move(result.source);
}

std::unique_ptr<WorldSource> make_replay(const ScenarioConfig& config,
                                         const std::string& scenario_path, std::string* error,
                                         ReplayLoadReport* report) {
  const ReplayConfig& r = config.replay;
  if (r.path.empty()) return failed(error, "replay.path: the recording to replay is missing");
  std::filesystem::path data(r.path);
  if (data.is_relative()) data = std::filesystem::path(scenario_path).parent_path() / data;
  switch (config.world) {
    case WorldKind::kCommonRoad: {
      auto scenario = io::read_commonroad_file(data.string());
      if (!scenario.ok()) return failed(error, "replay.path: " + scenario.error);
      auto graph = io::to_lane_graph(*scenario.value);
      if (!graph.ok())
        return failed(error, "replay.path: " + data.filename().string() + ": " + graph.error);
      return from(make_commonroad_replay(*scenario.value, std::move(*graph.graph), {r.agents}),
                  error, report);
    }
    case WorldKind::kTracksCsv: {
      auto rows = io::read_tracks_csv_file(data.string());
      if (!rows.ok()) return failed(error, "replay.path: " + rows.error);
      return from(make_tracks_csv_replay(rows.value->rows, std::nullopt,
                                         {r.scene, r.time_origin_s, r.agents}),
                  error, report);
    }
    case WorldKind::kDataset: {
      auto dataset = io::index_opv2v_dataset(data.string());
      if (!dataset.ok()) return failed(error, "replay.path: " + dataset.error);
      std::string names;
      for (const io::Opv2vScenario& s : dataset.value->scenarios) {
        if (r.scene.empty() || s.name == r.scene)
          return from(make_opv2v_replay(s, r.dataset), error, report);
        names += (names.empty() ? "" : ", ") + s.name;
      }
      return failed(error, "replay.scene: no scenario \"" + r.scene + "\" in " + data.string() +
                               " (it has " + names + ")");
    }
    case WorldKind::kGenerated:
      break;
  }
  return failed(error, "world: not a replay");
}

}  // namespace

std::unique_ptr<WorldSource> make_world(const ScenarioConfig& config,
                                        const std::string& scenario_path, std::string* error,
                                        ReplayLoadReport* report) {
  if (config.world == WorldKind::kGenerated) return make_generated_world(config, error);
  return make_replay(config, scenario_path, error, report);
}

}  // namespace cooperrisk::sim
