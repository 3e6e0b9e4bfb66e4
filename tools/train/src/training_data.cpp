#include "training_data.hpp"

#include <filesystem>
#include <limits>
#include <stdexcept>

#include "cooperrisk/core/config.hpp"
#include "cooperrisk/core/enum_name.hpp"
#include "cooperrisk/eval/fused_prediction_scores.hpp"
#include "cooperrisk/eval/perception_pipeline.hpp"
#include "cooperrisk/eval/prediction_samples.hpp"
#include "cooperrisk/prediction/learned_features.hpp"
#include "cooperrisk/prediction/safetensors.hpp"
#include "cooperrisk/sim/scenario.hpp"

namespace cooperrisk::train {

using namespace prediction::learned;

std::vector<WorldSpec> suite_worlds(const std::string& suite_path) {
  const auto suite = config::load_file<sim::ScenarioSuite>(suite_path);
  const std::filesystem::path dir = std::filesystem::path(suite_path).parent_path();
  std::vector<WorldSpec> worlds;
  for (const sim::SuiteEntry& entry : suite.entries) {
    const std::string path = (dir / entry.scenario).lexically_normal().string();
    const auto base = config::load_file<sim::ScenarioConfig>(path);
    for (const std::uint64_t seed : entry.seeds) {
      worlds.push_back({path, seed, base.name + "#" + std::to_string(seed), std::nullopt});
    }
  }
  if (worlds.empty()) throw std::invalid_argument(suite_path + ": no worlds");
  return worlds;
}

std::vector<WorldSpec> recorded_worlds(const std::vector<std::string>& commonroad,
                                       const std::vector<std::string>& tracks_csv) {
  std::vector<WorldSpec> worlds;
  const auto name_of = [](const std::string& path) {
    return std::filesystem::path(path).filename().string();
  };
  for (const std::string& file : commonroad) {
    if (!std::filesystem::is_regular_file(file)) {
      throw std::invalid_argument(file + ": no such CommonRoad file");
    }
    worlds.push_back(
        {file, 0, name_of(file), eval::replay_scenario(sim::WorldKind::kCommonRoad, file)});
  }
  for (const std::string& file : tracks_csv) {
    std::string error;
    const auto scenes = eval::tracks_csv_scenes(file, &error);
    if (scenes.empty()) throw std::invalid_argument(error.empty() ? file + ": no scene" : error);
    for (const std::string& scene : scenes) {
      worlds.push_back({file, 0, name_of(file) + ":" + scene,
                        eval::replay_scenario(sim::WorldKind::kTracksCsv, file, scene)});
    }
  }
  return worlds;
}

std::string shared_world(const std::vector<WorldSpec>& a, const std::vector<WorldSpec>& b) {
  for (const WorldSpec& x : a) {
    for (const WorldSpec& y : b) {
      if (x.seed == y.seed && std::filesystem::weakly_canonical(x.scenario_path) ==
                                  std::filesystem::weakly_canonical(y.scenario_path)) {
        return "world " + x.label + " is in both the training and the validation suite";
      }
    }
  }
  return {};
}

namespace {

void append_sample(const eval::PredictionSample& s, Dataset& d) {
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    const auto& o = s.objects[i];
    const AgentFrame frame = agent_frame(o);
    const auto h = history_features(o, frame);
    d.history.insert(d.history.end(), h.begin(), h.end());
    const auto sc = scene_features(frame);
    d.scene.insert(d.scene.end(), sc.begin(), sc.end());
    const auto& steps = s.futures[i].steps;
    for (int k = 0; k < prediction::kFutureSteps; ++k) {
      const auto& p = steps.at(static_cast<std::size_t>(k));
      const auto a = to_agent(frame, p.x_m, p.y_m);
      d.future.push_back(static_cast<float>(a[0]));
      d.future.push_back(static_cast<float>(a[1]));
    }
    d.size.push_back(static_cast<float>(o.box.length_m));
    d.size.push_back(static_cast<float>(o.box.width_m));
  }
  d.scene_begin.push_back(d.scene_begin.back() + static_cast<std::int64_t>(s.objects.size()));
}

}  // namespace

std::string data_label(const WorldSpec& world, fusion::PerceptionMode histories) {
  if (world.replay || histories == fusion::PerceptionMode::kGroundTruth) return world.label;
  return world.label + "@" + std::string(enum_name(histories));
}

namespace {

// The samples of one generated world with the fusion server's tracks as histories.
std::vector<eval::PredictionSample> fused_world_samples(const WorldSpec& spec,
                                                        const sim::ScenarioConfig& config,
                                                        double duration_s,
                                                        fusion::PerceptionMode mode) {
  eval::PipelineSettings settings;
  settings.scenario_file = spec.scenario_path;
  settings.scenario = config;
  settings.duration_s = duration_s;
  settings.fusions = {eval::fusion_named("fusion", mode)};
  const eval::PipelineResult run = eval::run_pipeline(settings);
  return eval::fused_samples(run.ticks.at("fusion"));
}

}  // namespace

Dataset build_dataset(const std::vector<WorldSpec>& worlds, double duration_s,
                      const std::function<void(std::size_t, std::size_t)>& progress,
                      fusion::PerceptionMode histories) {
  Dataset d;
  for (std::size_t w = 0; w < worlds.size(); ++w) {
    const WorldSpec& spec = worlds[w];
    sim::ScenarioConfig config;
    double duration = duration_s;
    if (spec.replay) {
      config = *spec.replay;
      if (duration <= 0.0) duration = std::numeric_limits<double>::infinity();
    } else {
      config = config::load_file<sim::ScenarioConfig>(spec.scenario_path);
      config.seed = spec.seed;
      if (duration <= 0.0) duration = config.duration_s;
    }
    std::vector<eval::PredictionSample> samples;
    if (!spec.replay && histories != fusion::PerceptionMode::kGroundTruth) {
      try {
        samples = fused_world_samples(spec, config, duration, histories);
      } catch (const std::exception& e) {
        throw std::runtime_error(spec.label + ": " + e.what());
      }
    } else {
      std::string error;
      const auto world = sim::make_world(config, spec.scenario_path, &error);
      if (world == nullptr) throw std::runtime_error(spec.label + ": " + error);
      eval::SampleSet set = eval::extract_samples(*world, duration);
      if (!set.ok()) throw std::runtime_error(spec.label + ": " + set.error);
      samples = std::move(set.samples);
    }
    for (const auto& sample : samples) {
      if (!sample.objects.empty()) append_sample(sample, d);
    }
    d.worlds.push_back(data_label(spec, histories));
    if (progress) progress(w + 1, worlds.size());
  }
  return d;
}

void save_dataset(const Dataset& d, const std::string& path) {
  const auto a = d.objects();
  std::map<std::string, prediction::Tensor, std::less<>> t;
  t["history"] = {{a, kHistorySteps * kStepFeatures}, d.history};
  t["scene"] = {{a, kSceneFeatures}, d.scene};
  t["future"] = {{a, prediction::kFutureSteps * 2}, d.future};
  t["size"] = {{a, 2}, d.size};
  std::vector<float> begins(d.scene_begin.begin(), d.scene_begin.end());
  t["scene_begin"] = {{static_cast<std::int64_t>(begins.size())}, begins};
  std::string labels;
  for (const auto& w : d.worlds) labels += (labels.empty() ? "" : ",") + w;
  prediction::write_safetensors(path, t, {{"worlds", labels}});
}

bool load_dataset(const std::string& path, Dataset& d) {
  if (!std::filesystem::exists(path)) return false;
  const auto file = prediction::read_safetensors(path);
  const auto it = file.tensors().find("scene_begin");
  if (it == file.tensors().end()) {
    throw prediction::SafetensorsError(path + ": no tensor \"scene_begin\"");
  }
  // Offsets are stored as floats: exact below 2^24 objects, far above any dataset here.
  d.scene_begin.assign(it->second.values.begin(), it->second.values.end());
  const std::int64_t a = d.scene_begin.empty() ? 0 : d.scene_begin.back();
  d.history = file.require("history", {a, kHistorySteps * kStepFeatures}).values;
  d.scene = file.require("scene", {a, kSceneFeatures}).values;
  d.future = file.require("future", {a, prediction::kFutureSteps * 2}).values;
  d.size = file.require("size", {a, 2}).values;
  d.worlds.clear();
  std::string labels = file.require_metadata("worlds");
  for (std::size_t p = 0; !labels.empty();) {
    p = labels.find(',');
    d.worlds.push_back(labels.substr(0, p));
    labels = p == std::string::npos ? "" : labels.substr(p + 1);
  }
  return true;
}

}  // namespace cooperrisk::train
