// `cooperrisk predict-eval`: a predictor from the registry run over ground-truth
// prediction samples (eval/prediction_data) of one or more worlds, scored with the
// prediction metrics (eval/metrics): minADE/minFDE (K = 6 and K = 1), miss rate, EPA
// and TOR, printed as text or as one JSON object.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include "progress_bar.hpp"
#include "cooperrisk/core/config.hpp"
#include "cooperrisk/eval/prediction_metrics.hpp"
#include "cooperrisk/eval/prediction_samples.hpp"
#include "cooperrisk/prediction/registry.hpp"
#include "cooperrisk/sim/scenario.hpp"

namespace cooperrisk::tools {
namespace {

struct PredictEvalOptions {
  std::string predictor;
  std::string predictor_config;
  std::string scenario;
  std::string suite;
  std::string commonroad;
  std::string tracks_csv;
  std::string scene;
  std::optional<double> duration_s;
  bool json = false;
};

// One world to run: its scenario, the file its data paths are relative to, its length.
struct WorldJob {
  std::string label;
  sim::ScenarioConfig config;
  std::string scenario_path;
  double duration_s = 0.0;
};

// A problem with the user's input (a file, a field, an option): exit code 2.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

double duration_of(const PredictEvalOptions& o, double fallback) {
  return o.duration_s.value_or(fallback);
}

std::vector<WorldJob> scenario_jobs(const PredictEvalOptions& o) {
  auto config = config::load_file<sim::ScenarioConfig>(o.scenario);
  const double duration = duration_of(o, config.duration_s);
  return {{config.name, std::move(config), o.scenario, duration}};
}

std::vector<WorldJob> suite_jobs(const PredictEvalOptions& o) {
  const auto suite = config::load_file<sim::ScenarioSuite>(o.suite);
  const std::filesystem::path dir = std::filesystem::path(o.suite).parent_path();
  std::vector<WorldJob> jobs;
  for (const sim::SuiteEntry& entry : suite.entries) {
    const std::string path = (dir / entry.scenario).string();
    const auto base = config::load_file<sim::ScenarioConfig>(path);
    for (const std::uint64_t seed : entry.seeds) {
      WorldJob job{base.name + "#" + std::to_string(seed), base, path,
                   duration_of(o, base.duration_s)};
      job.config.seed = seed;
      jobs.push_back(std::move(job));
    }
  }
  return jobs;
}

std::vector<WorldJob> tracks_csv_jobs(const PredictEvalOptions& o) {
  std::string error;
  std::vector<std::string> scenes = eval::tracks_csv_scenes(o.tracks_csv, &error);
  if (scenes.empty()) throw InputError("--tracks-csv " + error);
  if (!o.scene.empty()) {
    if (std::find(scenes.begin(), scenes.end(), o.scene) == scenes.end()) {
      std::string names;
      for (const auto& s : scenes) names += (names.empty() ? "" : ", ") + s;
      throw InputError("--scene: no scene \"" + o.scene + "\" in " + o.tracks_csv + " (it has " +
                       names + ")");
    }
    scenes = {o.scene};
  }
  std::vector<WorldJob> jobs;
  for (const std::string& scene : scenes) {
    jobs.push_back({scene, eval::replay_scenario(sim::WorldKind::kTracksCsv, o.tracks_csv, scene),
                    o.tracks_csv, duration_of(o, std::numeric_limits<double>::infinity())});
  }
  return jobs;
}

std::vector<WorldJob> world_jobs(const PredictEvalOptions& o) {
  if (!o.scenario.empty()) return scenario_jobs(o);
  if (!o.suite.empty()) return suite_jobs(o);
  if (!o.tracks_csv.empty()) return tracks_csv_jobs(o);
  return {{std::filesystem::path(o.commonroad).filename().string(),
           eval::replay_scenario(sim::WorldKind::kCommonRoad, o.commonroad), o.commonroad,
           duration_of(o, std::numeric_limits<double>::infinity())}};
}

std::unique_ptr<prediction::Predictor> load_predictor(const PredictEvalOptions& o) {
  try {
    return prediction::make_predictor_from_file(o.predictor, o.predictor_config, "--predictor");
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
}

struct RunTotals {
  eval::PredictionMetricsAccumulator metrics;
  std::size_t samples = 0;
  std::size_t prediction_errors = 0;
  std::string first_prediction_error;
  double predict_s = 0.0;
};

void evaluate_world(const WorldJob& job, std::size_t index, prediction::Predictor& predictor,
                    ProgressBar& bar, RunTotals& totals) {
  std::string error;
  const auto world = sim::make_world(job.config, job.scenario_path, &error);
  if (world == nullptr) throw InputError(job.scenario_path + ": " + error);
  const eval::SampleSet set = eval::extract_samples(
      *world, job.duration_s, {}, [&](double f) { bar.show(index, job.label, "world", f); });
  if (!set.ok()) throw InputError(job.scenario_path + ": " + set.error);
  for (std::size_t n = 0; n < set.samples.size(); ++n) {
    const eval::PredictionSample& s = set.samples[n];
    const prediction::PredictionInput input{s.ego_id, s.stamp_ns, s.ego_pose, s.objects,
                                            world->lane_graph()};
    const auto start = std::chrono::steady_clock::now();
    const prediction::PredictionResult result = predictor.predict(input);
    totals.predict_s +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!result.error.empty()) {
      if (totals.prediction_errors++ == 0) totals.first_prediction_error = result.error;
    }
    totals.metrics.add(result.set, s.objects, s.futures);
    bar.show(index, job.label, "predict",
             static_cast<double>(n + 1) / static_cast<double>(set.samples.size()));
  }
  totals.samples += set.samples.size();
}

nlohmann::json number_or_null(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

nlohmann::json report_json(const PredictEvalOptions& o, const std::vector<WorldJob>& jobs,
                           const RunTotals& t, double wall_s) {
  const eval::PredictionMetrics m = t.metrics.result();
  nlohmann::json j;
  j["predictor"] = o.predictor;
  j["worlds"] = jobs.size();
  j["samples"] = t.samples;
  j["k_modes"] = eval::PredictionMetricsConfig{}.k_modes;
  j["predicted_agents"] = m.predicted_agents;
  j["ground_truth_agents"] = m.ground_truth_agents;
  j["matched_agents"] = m.matched_agents;
  j["malformed_predictions"] = m.malformed_predictions;
  j["prediction_errors"] = t.prediction_errors;
  if (t.prediction_errors > 0) j["first_prediction_error"] = t.first_prediction_error;
  j["min_ade"] = number_or_null(m.min_ade_m);
  j["min_fde"] = number_or_null(m.min_fde_m);
  j["min_ade_k1"] = number_or_null(m.min_ade_k1_m);
  j["min_fde_k1"] = number_or_null(m.min_fde_k1_m);
  j["miss_rate"] = number_or_null(m.miss_rate);
  j["epa"] = number_or_null(m.epa);
  j["tor"] = number_or_null(m.tor);
  j["tor_pairs"] = m.overlap_pairs;
  j["predict_s"] = t.predict_s;
  j["wall_s"] = wall_s;
  return j;
}

void print_text(const nlohmann::json& j) {
  const auto num = [&](const char* key) {
    return j[key].is_null() ? std::string("n/a") : std::to_string(j[key].get<double>());
  };
  std::cout << "predictor " << j["predictor"].get<std::string>() << ": " << j["worlds"]
            << " world(s), " << j["samples"] << " samples, " << j["matched_agents"]
            << " matched agents\n"
            << "  minADE (K=" << j["k_modes"] << ") " << num("min_ade") << " m, minFDE "
            << num("min_fde") << " m\n"
            << "  minADE (K=1) " << num("min_ade_k1") << " m, minFDE " << num("min_fde_k1")
            << " m\n"
            << "  miss rate " << num("miss_rate") << ", EPA " << num("epa") << ", TOR "
            << num("tor") << " (" << j["tor_pairs"] << " pairs)\n"
            << "  prediction errors " << j["prediction_errors"] << ", wall " << num("wall_s")
            << " s\n";
}

int run_predict_eval(const PredictEvalOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  try {
    const std::vector<WorldJob> jobs = world_jobs(o);
    const auto predictor = load_predictor(o);
    ProgressBar bar(jobs.size());
    RunTotals totals;
    for (std::size_t i = 0; i < jobs.size(); ++i)
      evaluate_world(jobs[i], i, *predictor, bar, totals);
    bar.finish();
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const nlohmann::json report = report_json(o, jobs, totals, wall);
    if (o.json) {
      std::cout << report.dump(2) << "\n";
    } else {
      print_text(report);
    }
  } catch (const InputError& e) {
    std::cerr << "cooperrisk predict-eval: " << e.what() << "\n";
    return 2;
  }
  return 0;
}

}  // namespace

void add_predict_eval_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<PredictEvalOptions>();
  auto* cmd = app.add_subcommand(
      "predict-eval",
      "Score a predictor on ground-truth samples (minADE/minFDE, miss rate, EPA, TOR)");
  cmd->add_option("--predictor", o->predictor, "predictor name")
      ->required()
      ->check(CLI::IsMember(prediction::predictor_names()));
  cmd->add_option("--predictor-config", o->predictor_config, "YAML settings of the predictor")
      ->check(CLI::ExistingFile);
  auto* source = cmd->add_option_group("source", "the world(s) to sample (exactly one)");
  source->add_option("--scenario", o->scenario, "scenario file (deploy/scenarios/*.yaml)");
  source->add_option("--suite", o->suite, "scenario suite file (each scenario once per seed)");
  source->add_option("--commonroad", o->commonroad, "CommonRoad 2020a XML file (scene frame)");
  auto* tracks_csv = source->add_option("--tracks-csv", o->tracks_csv,
                                        "tracks CSV file (every scene, or --scene)");
  source->require_option(1);
  cmd->add_option("--scene", o->scene, "tracks CSV: the one scene_id to evaluate")
      ->needs(tracks_csv);
  cmd->add_option("--duration", o->duration_s,
                  "seconds of each world to sample (default: "
                  "the scenario's duration, a recording's end)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--json", o->json, "one JSON object instead of text");
  cmd->callback([o, &exit_code] { exit_code = run_predict_eval(*o); });
}

}  // namespace cooperrisk::tools
