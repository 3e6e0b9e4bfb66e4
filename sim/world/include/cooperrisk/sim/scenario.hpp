#pragma once
// A scenario file: which world, how long, which seed, which V2X agents.
//
//   name: crossroad_signal_dense
//   world: generated            # generated | commonroad | tracks_csv | dataset
//   seed: 11
//   duration_s: 60
//   layout: {kind: crossroad, control: signal}
//   traffic: {target_participants: 80, arrival_rate_per_arm_hz: 0.4}
//   agents:
//     - {id: cav1, kind: cav, from_arm: south, to_arm: north, distance_to_stop_line_m: 60}
//     - {id: rsu1, kind: rsu, corner: ne}
//
// Determinism: the same file and seed give bit-identical ground truth on every run.
// Errors: make_generated_world() names the offending key (e.g. "agents[1].corner").

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cooperrisk/sim/layout.hpp"
#include "cooperrisk/sim/replay_source.hpp"
#include "cooperrisk/sim/traffic_sim.hpp"
#include "cooperrisk/sim/world_source.hpp"

namespace cooperrisk::sim {

enum class WorldKind { kGenerated, kCommonRoad, kTracksCsv, kDataset };
constexpr auto enum_names(WorldKind) {
  return std::array{std::pair{WorldKind::kGenerated, std::string_view("generated")},
                    std::pair{WorldKind::kCommonRoad, std::string_view("commonroad")},
                    std::pair{WorldKind::kTracksCsv, std::string_view("tracks_csv")},
                    std::pair{WorldKind::kDataset, std::string_view("dataset")}};
}

/// A V2X agent of a generated world.
struct GeneratedAgentConfig {
  std::string id;
  AgentKind kind = AgentKind::kCav;
  /// CAV: the route, by arm name ("north", "east", "south", "west").
  std::string from_arm;
  std::string to_arm;
  /// CAV: where it starts, front bumper to its approach's stop line [m].
  double distance_to_stop_line_m = 60.0;
  /// CAV: initial speed [m/s]; empty = its driver's desired speed (capped by traffic).
  std::optional<double> speed_mps;
  /// RSU: the junction corner it stands at ("ne", "nw", "sw", "se"; T-junction "sw",
  /// "se", "n").
  std::string corner;
  /// RSU: mast height of its sensor [m] (the issue asks for >= 4 m).
  double mast_height_m = 5.0;

  template <class V>
  void visit_config(V& v) {
    v.required("id", id, "agent id (e.g. cav1, rsu1), unique");
    v("kind", kind, "cav or rsu");
    v("from_arm", from_arm, "cav: arm it comes from");
    v("to_arm", to_arm, "cav: arm it leaves by");
    v("distance_to_stop_line_m", distance_to_stop_line_m, "cav: start, front to stop line [m]");
    v("speed_mps", speed_mps, "cav: initial speed [m/s]; null = desired speed");
    v("corner", corner, "rsu: junction corner (ne, nw, sw, se; T-junction: sw, se, n)");
    v("mast_height_m", mast_height_m, "rsu: sensor mast height [m]");
  }
};

/// Recorded worlds (world: commonroad | tracks_csv | dataset).
struct ReplayConfig {
  /// The data: a CommonRoad XML file, a tracks CSV file, or a dataset folder (one split
  /// of OPV2V / V2X-Real / V2XPnP); relative paths are relative to the scenario file.
  std::string path;
  /// tracks_csv: the scene_id to replay (required); dataset: the scenario folder (empty =
  /// the first one).
  std::string scene;
  /// tracks_csv: timestamp_s of t = 0; empty = the scene's first timestamp.
  std::optional<double> time_origin_s;
  /// commonroad and tracks_csv: CAVs taking over recorded vehicles, and roadside units.
  /// (Dataset agents are the dataset's own: folders >= 0 are CAVs, < 0 RSUs.)
  std::vector<ReplayAgentConfig> agents;
  Opv2vReplayConfig dataset;

  template <class V>
  void visit_config(V& v) {
    v("path", path, "data file or dataset folder, relative to the scenario file");
    v("scene", scene, "tracks_csv: scene_id (required); dataset: scenario folder (empty = first)");
    v("time_origin_s", time_origin_s, "tracks_csv: timestamp_s of t = 0; null = first timestamp");
    v("agents", agents, "commonroad, tracks_csv: CAVs taking over recorded vehicles, RSUs");
    v("dataset", dataset, "dataset: reading options");
  }
};

struct ScenarioConfig {
  std::string name;
  std::string description;
  WorldKind world = WorldKind::kGenerated;
  /// Seeds the layout (building heights) and the traffic; the same seed, the same run.
  std::uint64_t seed = 1;
  /// Length of the scenario [s] (published from t = 0).
  double duration_s = 60.0;
  /// Generated worlds: traffic runs this long before t = 0 so the scene is populated.
  double warmup_s = 40.0;
  LayoutConfig layout;
  TrafficConfig traffic;
  std::vector<GeneratedAgentConfig> agents;
  ReplayConfig replay;

  template <class V>
  void visit_config(V& v) {
    v.required("name", name, "scenario name");
    v("description", description, "one line about the scenario");
    v("world", world, "generated, commonroad, tracks_csv or dataset");
    v("seed", seed, "random seed of layout and traffic");
    v("duration_s", duration_s, "scenario length [s]");
    v("warmup_s", warmup_s, "generated: traffic time before t = 0 [s]");
    v("layout", layout, "generated: the junction");
    v("traffic", traffic, "generated: the traffic");
    v("agents", agents, "generated: CAVs and roadside units");
    v("replay", replay, "commonroad, tracks_csv, dataset: the recording and its agents");
  }
};

/// One scenario of an evaluation suite, run once per seed (replacing the file's seed).
struct SuiteEntry {
  /// Scenario file, relative to the suite file's folder.
  std::string scenario;
  std::vector<std::uint64_t> seeds;

  template <class V>
  void visit_config(V& v) {
    v.required("scenario", scenario, "scenario file, relative to this file");
    v.required("seeds", seeds, "seeds to run it with");
  }
};

/// A suite given only by seeds (deploy/scenarios/heldout_seeds.yaml).
struct ScenarioSuite {
  std::string suite;
  std::vector<SuiteEntry> entries;

  template <class V>
  void visit_config(V& v) {
    v.required("suite", suite, "suite name");
    v.required("entries", entries, "scenarios and their seeds");
  }
};

/// Builds a generated world (config.world must be kGenerated). On error returns null
/// and sets `error` ("agents[0].from_arm: unknown arm \"up\" (this layout has ...)").
[[nodiscard]] std::unique_ptr<WorldSource> make_generated_world(const ScenarioConfig& config,
                                                                std::string* error);

/// Builds the world the scenario names (generated, or a replay of recorded data).
/// `scenario_path` is the scenario file's path: data files it names are resolved
/// relative to its folder. On error returns null and sets `error`.
/// `report` (optional) receives what a replay read and skipped (bad dataset frames).
[[nodiscard]] std::unique_ptr<WorldSource> make_world(const ScenarioConfig& config,
                                                      const std::string& scenario_path,
                                                      std::string* error,
                                                      ReplayLoadReport* report = nullptr);

/// Seed of a sub-stream (layout, traffic, ...) derived from the scenario seed with
/// SplitMix64, so neighbouring seeds give unrelated streams.
[[nodiscard]] std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream);

/// Seed of the generated layout (building heights, parked cars) of a scenario.
[[nodiscard]] std::uint64_t layout_seed(const ScenarioConfig& config);

/// The sensor mount of a generated RSU: its corner of `layout`, z = its mast height.
/// Errors name the key ("corner: unknown corner ...", "mast_height_m: ...").
[[nodiscard]] std::optional<msg::Pose3> rsu_pose(const Layout& layout, const GeneratedAgentConfig& agent,
                                                 std::string* error);

/// What an agent process needs to know of its scenario without running its traffic:
/// the static occluders, and every agent's kind and, for RSUs, their sensor mount.
struct ScenarioSite {
  std::vector<map::Occluder> occluders;
  /// Every agent in scenario order; pose only for RSUs (CAVs move: see the ground truth).
  std::vector<AgentState> agents;
};

/// The site of a generated, CommonRoad or tracks CSV scenario (datasets: an error, their
/// agents replay recorded point clouds).
[[nodiscard]] std::optional<ScenarioSite> scenario_site(const ScenarioConfig& config, std::string* error);

/// A GroundTruthObject for a participant (z = half its height: boxes stand on z = 0).
[[nodiscard]] msg::GroundTruthObject to_ground_truth(const ParticipantState& p);

}  // namespace cooperrisk::sim
