// `cooperrisk render`: the risk-map figure (paper Figure 3, middle column) of one ego at
// one time. Runs the world to the time (ground-truth histories: the prediction sample
// of eval/prediction_data nearest it), predicts with a registry predictor, builds the
// risk map stack with RiskMapBuilder and writes one PNG per map step plus a contact
// sheet (eval/render).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include "cooperrisk/core/config.hpp"
#include "cooperrisk/eval/perception_pipeline.hpp"
#include "cooperrisk/eval/png.hpp"
#include "cooperrisk/eval/prediction_samples.hpp"
#include "cooperrisk/eval/risk_figure.hpp"
#include "cooperrisk/prediction/registry.hpp"
#include "cooperrisk/risk/risk_config.hpp"
#include "cooperrisk/risk/risk_map_builder.hpp"
#include "cooperrisk/sim/scenario.hpp"

namespace cooperrisk::tools {
namespace {

struct RenderOptions {
  std::string scenario;
  std::string commonroad;
  double at_s = 0.0;
  std::string ego;
  std::string predictor = "map";
  std::string predictor_config;
  std::string risk_config;
  std::string out_dir = "out/render";
  int scale = 3;
  bool json = false;
  /// Draw and predict the fusion server's tracked objects instead of the ground truth.
  bool fused = false;
};

// The risk node's `risk:` and `risk_map:` sections (risk_service/risk/README.md keys).
struct RenderRiskConfig {
  risk::RiskFieldConfig risk;
  risk::RiskMapConfig risk_map;

  template <class V>
  void visit_config(V& v) {
    v("risk", risk, "risk field (Eq. 4-9)");
    v("risk_map", risk_map, "risk map grid, steps and encoding (Eq. 10)");
  }
};

// A problem with the user's input (a file, a flag): exit code 2.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct WorldSpec {
  std::string label;
  std::string path;
  sim::ScenarioConfig config;
};

std::string fixed(double v, int digits = 1) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}

WorldSpec world_spec(const RenderOptions& o) {
  if (!o.scenario.empty()) {
    auto config = config::load_file<sim::ScenarioConfig>(o.scenario);
    return {config.name, o.scenario, std::move(config)};
  }
  return {std::filesystem::path(o.commonroad).filename().string(), o.commonroad,
          eval::replay_scenario(sim::WorldKind::kCommonRoad, o.commonroad)};
}

std::unique_ptr<prediction::Predictor> load_predictor(const RenderOptions& o) {
  try {
    return prediction::make_predictor_from_file(o.predictor, o.predictor_config, "--predictor");
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
}

RenderRiskConfig load_risk_config(const RenderOptions& o) {
  RenderRiskConfig c;
  if (!o.risk_config.empty()) config::load_file_into(c, o.risk_config);
  const std::string source = o.risk_config.empty() ? "risk defaults" : o.risk_config;
  if (auto problem = risk::validate(c.risk)) throw InputError(source + ": " + *problem);
  if (auto problem = risk::validate(c.risk_map)) throw InputError(source + ": " + *problem);
  return c;
}

// Runs the world to just past the sample's future and returns the recording.
eval::WorldRecording record_to(const RenderOptions& o, const WorldSpec& spec,
                               sim::WorldSource& world, const eval::SampleConfig& sc) {
  const double future_s = static_cast<double>(sc.future_steps) * sc.future_period_s;
  if (!(o.at_s >= 0.0) || !std::isfinite(o.at_s)) {
    throw InputError("--at " + fixed(o.at_s) + ": expected a time >= 0 s");
  }
  if (o.at_s + 1e-9 < sc.history_length_s) {
    throw InputError("--at " + fixed(o.at_s) + ": outside the run of " + spec.path +
                     " (a sample needs " + fixed(sc.history_length_s) +
                     " s of history: the first is at " + fixed(sc.history_length_s) + " s)");
  }
  const bool generated = !world.end_time_s().has_value();
  if (generated && o.at_s + future_s > spec.config.duration_s + 1e-9) {
    throw InputError("--at " + fixed(o.at_s) + ": outside the run of " + spec.path +
                     " (duration_s " + fixed(spec.config.duration_s) + "; a sample needs " +
                     fixed(sc.history_length_s) + " s of history and " + fixed(future_s) +
                     " s of future, so " + fixed(sc.history_length_s) +
                     " <= T <= " + fixed(spec.config.duration_s - future_s) + ")");
  }
  eval::RecordingResult rec =
      eval::record_world(world, o.at_s + future_s + sc.sample_period_s, sc.world_rate_hz);
  if (!rec.ok()) throw InputError(spec.path + ": " + rec.error);
  return std::move(rec.recording);
}

const eval::PredictionSample& nearest_sample(const RenderOptions& o, const WorldSpec& spec,
                                             const eval::SampleSet& set,
                                             const eval::SampleConfig& sc) {
  if (!set.ok()) throw InputError(spec.path + ": " + set.error);
  if (set.samples.empty()) {
    throw InputError("--at " + fixed(o.at_s) + ": " + spec.path +
                     " has no prediction sample (too short for " + fixed(sc.history_length_s) +
                     " s of history and the future)");
  }
  const auto best =
      std::min_element(set.samples.begin(), set.samples.end(), [&](const auto& a, const auto& b) {
        return std::abs(a.t_s - o.at_s) < std::abs(b.t_s - o.at_s);
      });
  if (std::abs(best->t_s - o.at_s) > sc.sample_period_s / 2.0 + 1e-9) {
    throw InputError("--at " + fixed(o.at_s) + ": outside the run of " + spec.path +
                     " (sample times " + fixed(set.samples.front().t_s) + " ... " +
                     fixed(set.samples.back().t_s) + " s, every " + fixed(sc.sample_period_s) +
                     " s)");
  }
  if (!o.ego.empty() && best->ego_id != o.ego) {
    throw InputError("--ego " + o.ego + ": not present in " + spec.path +
                     " at t = " + fixed(best->t_s) + " s");
  }
  return *best;
}

void check_ego(const RenderOptions& o, const WorldSpec& spec, const eval::WorldRecording& rec) {
  if (o.ego.empty()) return;
  std::string names;
  for (const eval::CavTrack& cav : rec.cavs) {
    if (cav.agent_id == o.ego) return;
    names += (names.empty() ? "" : ", ") + cav.agent_id;
  }
  throw InputError("--ego " + o.ego + ": no such CAV in " + spec.path +
                   (names.empty() ? " (it has none)" : " (CAVs: " + names + ")"));
}

struct EgoTruth {
  std::optional<eval::EgoBox> box;
  double speed_mps = 0.0;
};

// The ego's ground-truth box and speed along its heading at the sample time.
EgoTruth ego_truth(const eval::WorldRecording& rec, const eval::PredictionSample& s) {
  const auto cav = std::find_if(rec.cavs.begin(), rec.cavs.end(),
                                [&](const auto& c) { return c.agent_id == s.ego_id; });
  if (cav == rec.cavs.end()) return {};  // scene frame
  const auto track = std::find_if(rec.objects.begin(), rec.objects.end(),
                                  [&](const auto& t) { return t.object_id == cav->object_id; });
  if (track == rec.objects.end() || track->states.empty()) return {eval::EgoBox{}, 0.0};
  const auto state = std::min_element(
      track->states.begin(), track->states.end(), [&](const auto& a, const auto& b) {
        return std::llabs(a.stamp_ns - s.stamp_ns) < std::llabs(b.stamp_ns - s.stamp_ns);
      });
  const double yaw = s.ego_pose.yaw_rad;
  return {eval::EgoBox{track->length_m, track->width_m},
          state->vx_mps * std::cos(yaw) + state->vy_mps * std::sin(yaw)};
}

// The ego's view as the fusion server built it at the tick nearest --at: the whole
// perception pipeline (world, the scenario's agents with the detector error model and a
// 100 ms / 0.2 m / 0.2 deg link, the fusion server) in one process, in lock-step.
struct FusedView {
  msg::FusedObjects view;
  double t_s = 0.0;
  double ego_speed_mps = 0.0;  // ground truth, along the ego's heading
  eval::EgoBox ego_box;
};

FusedView fused_view_at(const RenderOptions& o, const WorldSpec& spec) {
  if (spec.config.world != sim::WorldKind::kGenerated)
    throw InputError("--fused: " + spec.path + " is not a generated scenario (world: generated)");
  eval::PipelineSettings s;
  s.scenario = spec.config;
  s.duration_s = o.at_s + 0.05;  // the tick at --at is the last one
  s.link.latency_fixed_s = 0.1;
  s.link.position_noise_m = 0.2;
  s.link.heading_noise_deg = 0.2;
  s.fusions = {eval::FusionNodeConfig{}};
  const eval::PipelineResult r = eval::run_pipeline(s);
  const std::vector<eval::ViewRecord>& ticks = r.ticks.at(s.fusions.front().node_name);
  for (auto tick = ticks.rbegin(); tick != ticks.rend(); ++tick) {
    const auto view = o.ego.empty() ? tick->objects.begin() : tick->objects.find(o.ego);
    if (view == tick->objects.end()) continue;
    FusedView out{view->second, static_cast<double>(tick->truth.stamp_ns) * 1e-9, 0.0, {}};
    for (const msg::GroundTruthObject& g : tick->truth.objects) {
      if (g.agent_id != view->first) continue;
      const double yaw = view->second.ego_pose.yaw_rad;
      out.ego_speed_mps = g.vx_mps * std::cos(yaw) + g.vy_mps * std::sin(yaw);
      out.ego_box = {g.box.length_m, g.box.width_m};
    }
    return out;
  }
  throw InputError("--fused: no view of " + (o.ego.empty() ? std::string("any ego") : o.ego) +
                   " up to --at " + fixed(o.at_s) + " s in " + spec.path);
}

struct Written {
  std::vector<std::string> files;
  std::vector<double> max_risk;
};

Written write_figures(const RenderOptions& o, const eval::RiskFigureScene& scene) {
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  if (ec) throw InputError("--out " + o.out_dir + ": " + ec.message());
  eval::FigureStyle style;
  style.pixels_per_cell = o.scale;
  Written w;
  const std::vector<double> cells = risk::decode_cells(scene.map);
  const std::size_t plane = static_cast<std::size_t>(scene.map.rows) * scene.map.cols;
  const auto write = [&](const std::string& name, const eval::Raster& image) {
    const std::filesystem::path path = std::filesystem::path(o.out_dir) / name;
    if (auto error = eval::write_png(path, image)) throw InputError("--out " + *error);
    w.files.push_back(path.string());
  };
  for (std::size_t k = 0; k < scene.map.step_times_s.size(); ++k) {
    const auto first = cells.begin() + static_cast<std::ptrdiff_t>(k * plane);
    w.max_risk.push_back(*std::max_element(first, first + static_cast<std::ptrdiff_t>(plane)));
    write("step" + std::to_string(k) + "_t" + fixed(scene.map.step_times_s[k]) + "s.png",
          eval::render_risk_step(scene, k, style));
  }
  write("contact_sheet.png", eval::render_contact_sheet(scene, style));
  return w;
}

int run_render(const RenderOptions& o) {
  try {
    const WorldSpec spec = world_spec(o);
    const auto predictor = load_predictor(o);
    const RenderRiskConfig risk_config = load_risk_config(o);
    std::string error;
    const auto world = sim::make_world(spec.config, spec.path, &error);
    if (world == nullptr) throw InputError(spec.path + ": " + error);
    eval::RiskFigureScene scene;
    scene.scenario = spec.label;
    scene.predictor = o.predictor;
    scene.lanes = world->lane_graph();
    double ego_speed_mps = 0.0;
    std::int64_t stamp_ns = 0;
    if (o.fused) {
      const FusedView fused = fused_view_at(o, spec);
      scene.ego_id = fused.view.ego_id;
      scene.time_s = fused.t_s;
      scene.ego_pose = fused.view.ego_pose;
      scene.ego = fused.ego_box;
      scene.objects = fused.view.objects;
      scene.object_source = eval::ObjectSource::kFused;
      ego_speed_mps = fused.ego_speed_mps;
      stamp_ns = fused.view.stamp_ns;
    } else {
      eval::SampleConfig sc;
      sc.ego_id = o.ego;
      const eval::WorldRecording rec = record_to(o, spec, *world, sc);
      check_ego(o, spec, rec);
      const eval::SampleSet set = eval::make_samples(rec, sc);
      const eval::PredictionSample& sample = nearest_sample(o, spec, set, sc);
      const EgoTruth ego = ego_truth(rec, sample);
      scene.ego_id = sample.ego_id;
      scene.time_s = sample.t_s;
      scene.ego_pose = sample.ego_pose;
      scene.ego = ego.box;
      scene.objects = sample.objects;
      scene.object_source = eval::ObjectSource::kGroundTruth;
      ego_speed_mps = ego.speed_mps;
      stamp_ns = sample.stamp_ns;
    }
    const prediction::PredictionInput input{scene.ego_id, stamp_ns, scene.ego_pose, scene.objects,
                                            world->lane_graph()};
    const prediction::PredictionResult predicted = predictor->predict(input);
    if (!predicted.error.empty())
      std::cerr << "cooperrisk render: predictor: " << predicted.error << "\n";
    risk::RiskMapBuilder builder(risk_config.risk, risk_config.risk_map);
    const risk::RiskMapResult built = builder.build(predicted.set, {0.0, 0.0, 0.0, ego_speed_mps});
    scene.map = built.map;
    scene.predictions = predicted.set;
    const Written written = write_figures(o, scene);

    std::size_t modes = 0;
    for (const auto& object : predicted.set.objects) modes += object.modes.size();
    if (o.json) {
      const nlohmann::json j = {{"scenario", spec.label},
                                {"ego", scene.ego_id},
                                {"t_s", scene.time_s},
                                {"predictor", o.predictor},
                                {"objects_from", o.fused ? "fused" : "ground_truth"},
                                {"ego_speed_mps", ego_speed_mps},
                                {"objects", scene.objects.size()},
                                {"modes", modes},
                                {"rejected", built.rejected.size()},
                                {"step_times_s", built.map.step_times_s},
                                {"max_risk", written.max_risk},
                                {"files", written.files}};
      std::cout << j.dump() << "\n";
    } else {
      for (const std::string& f : written.files) std::cout << f << "\n";
      const double top = *std::max_element(written.max_risk.begin(), written.max_risk.end());
      std::cout << spec.label << ", " << scene.ego_id << " at " << fixed(scene.time_s) << " s ("
                << fixed(ego_speed_mps) << " m/s), " << o.predictor << ": " << scene.objects.size()
                << (o.fused ? " fused" : " ground-truth") << " objects, " << modes
                << " modes, max risk " << eval::format_value(top) << "\n";
    }
  } catch (const InputError& e) {
    std::cerr << "cooperrisk render: " << e.what() << "\n";
    return 2;
  }
  return 0;
}

}  // namespace

void add_render_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<RenderOptions>();
  auto* cmd = app.add_subcommand(
      "render", "PNG risk-map heatmaps of one ego at one time (one per step + a contact sheet)");
  auto* source = cmd->add_option_group("source", "the world (exactly one)");
  source->add_option("--scenario", o->scenario, "scenario file (deploy/scenarios/*.yaml)");
  source->add_option("--commonroad", o->commonroad, "CommonRoad 2020a XML file (scene frame)");
  source->require_option(1);
  cmd->add_option("--at", o->at_s, "world time of the prediction [s] (the nearest sample)")
      ->required();
  cmd->add_option("--ego", o->ego, "ego CAV (default: the first CAV present; else scene frame)");
  cmd->add_option("--predictor", o->predictor, "predictor name")
      ->capture_default_str()
      ->check(CLI::IsMember(prediction::predictor_names()));
  cmd->add_option("--predictor-config", o->predictor_config, "YAML settings of the predictor");
  cmd->add_option("--risk-config", o->risk_config,
                  "YAML with the risk node's risk: and risk_map: sections");
  cmd->add_option("--out", o->out_dir, "output directory")->capture_default_str();
  cmd->add_option("--scale", o->scale, "image pixels per map cell")
      ->capture_default_str()
      ->check(CLI::Range(1, 16));
  cmd->add_flag("--json", o->json, "one JSON line instead of text");
  cmd->add_flag("--fused", o->fused,
                "objects from the fusion server (the whole pipeline in one process, detector "
                "error model, 100 ms / 0.2 m / 0.2 deg link) instead of the ground truth");
  cmd->callback([o, &exit_code] { exit_code = run_render(*o); });
}

}  // namespace cooperrisk::tools
