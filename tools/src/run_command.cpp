// `cooperrisk run CONFIG`: one experiment from a YAML run config (eval/run_config.hpp):
// the whole pipeline in one process on the in-process bus, in lock-step (world, agents,
// fusion server, risk service, per CAV the risk-aware MPC and its risk-blind baseline),
// scored into DIR/metrics.json ({"runs": [row], "config": {...}}), report.md, the run
// config as resolved (run_config.yaml) and Figure-3 panels. With --record the run's
// messages also go into a SQLite recording that `cooperrisk eval` scores to the same
// metrics (eval/recorded_run.hpp).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>

#include "commands.hpp"
#include "cooperrisk/core/config.hpp"
#include "cooperrisk/core/enum_name.hpp"
#include "cooperrisk/eval/recorded_run.hpp"
#include "cooperrisk/eval/recorder.hpp"
#include "cooperrisk/eval/run_config.hpp"
#include "cooperrisk/eval/run_metrics.hpp"
#include "default_scenario.hpp"
#include "demo_report.hpp"
#include "progress_bar.hpp"
#include "run_report.hpp"

namespace cooperrisk::tools {
namespace {

struct RunOptions {
  std::string config;
  std::string bus;  // "" = the config's
  std::optional<std::uint32_t> domain;
  std::string output;
  std::string record;
  bool force = false;
  bool figures = true;
  bool json = false;
};

// The progress bar follows the world's clock (one tick per 0.1 s of simulated time).
struct ClockProgress {
  ProgressBar bar{1};
  bus::Subscription<msg::Clock> sub;
  std::unique_ptr<eval::Recorder> recorder;
};

}  // namespace

nlohmann::json run_config_summary(const eval::RunConfig& c, const std::string& scenario_name) {
  return {{"name", c.name.empty() ? scenario_name : c.name},
          {"scenario", scenario_name},
          {"scenario_file", c.scenario},
          {"seed", c.seed ? nlohmann::json(*c.seed) : nlohmann::json(nullptr)},
          {"duration_s", c.duration_s},
          {"perception", std::string(enum_name(c.perception))},
          {"predictor", c.predictor},
          {"detector", std::string(enum_name(c.detector))},
          {"planning", c.planning},
          {"closed_loop", c.closed_loop},
          {"bus", std::string(enum_name(c.bus))},
          {"link",
           {{"latency_fixed_s", c.link.latency_fixed_s},
            {"drop_probability", c.link.drop_probability},
            {"position_noise_m", c.link.position_noise_m},
            {"heading_noise_deg", c.link.heading_noise_deg}}},
          {"risk_weight", c.mpc.risk_weight},
          {"snapshot_time_s", c.snapshot_time_s}};
}

RunSetup prepare_run(const eval::RunConfig& config, std::uint32_t dds_domain) {
  const sim::ScenarioConfig scenario =
      config.scenario.empty() ? config::load_string<sim::ScenarioConfig>(
                                    kDefaultScenarioYaml, "embedded crossroad_signal.yaml")
                              : config::load_file<sim::ScenarioConfig>(config.scenario);
  RunSetup setup;
  setup.settings = eval::planning_settings(config, scenario, dds_domain);
  setup.labels = {setup.settings.pipeline.scenario.name,
                  std::string(enum_name(config.perception)),
                  config.predictor,
                  {},
                  0.0};
  for (const eval::PlannerVariant& v : setup.settings.variants)
    setup.labels.variants.push_back(v.name);
  setup.summary = run_config_summary(config, setup.labels.scenario);
  return setup;
}

RunOutcome execute_run(const eval::RunConfig& config, const std::string& record_path,
                       bool overwrite_recording, bool progress, std::uint32_t dds_domain) {
  if (config.bus != bus::BusKind::kInProcess && record_path.empty())
    throw std::invalid_argument("a run over DDS is scored from its recording: give a path");
  RunSetup setup = prepare_run(config, dds_domain);
  eval::PlanningSettings& settings = setup.settings;
  eval::RunLabels& labels = setup.labels;
  const nlohmann::json& summary = setup.summary;

  SystemClock wall_clock;
  std::unique_ptr<eval::RecordingWriter> writer;
  if (!record_path.empty()) {
    eval::RunMetadata meta;
    meta.tool_version = "cooperrisk " COOPERRISK_VERSION;
    meta.bus_kind = "inproc";
    meta.scenario = labels.scenario;
    meta.command_line = "cooperrisk run";
    meta.extra = eval::run_metadata_of(labels, config.closed_loop, summary);
    eval::RecordingWriterOptions wo;
    wo.overwrite = overwrite_recording;
    auto created = eval::RecordingWriter::create(record_path, meta, wall_clock, wo);
    if (!created) throw std::runtime_error(created.error());
    writer = std::move(*created);
  }
  const auto ticks = static_cast<std::size_t>(std::lround(config.duration_s * 10.0));
  settings.observe = [&](bus::Bus& bus) {
    auto p = std::make_shared<ClockProgress>();
    if (progress) {
      p->sub = bus.subscribe<msg::Clock>(
          "v2x/clock", bus::QoS::reliable(10),
          [bar = &p->bar, ticks, label = labels.scenario](const msg::Clock& c,
                                                          const bus::SampleInfo&) {
            bar->show(0, label, "running",
                      std::min(1.0, static_cast<double>(c.tick) / static_cast<double>(ticks)));
          });
    }
    if (writer) {
      std::vector<eval::RecordedTopic> topics = eval::default_recorded_topics();
      for (std::size_t i = 1; i < settings.variants.size(); ++i)
        topics.push_back({eval::variant_plan_topic(settings.variants, i), msg::MessageType::kPlan});
      p->recorder = std::make_unique<eval::Recorder>(bus, *writer, topics);
    }
    return p;
  };
  RunOutcome out;
  out.result = eval::run_planning(settings);
  if (progress) ProgressBar(1).finish();
  if (writer) {
    if (!writer->error().empty() || !writer->close()) throw std::runtime_error(writer->error());
  }
  labels.wall_s = out.result.pipeline.wall_s;
  if (config.bus != bus::BusKind::kInProcess) {
    // Over DDS the per-tick records are not kept in flight: rebuild them from the
    // recording (grouped by stamp, eval/recorded_run.hpp) and score that.
    auto rebuilt = eval::load_recorded_run(record_path, settings.collision);
    if (!rebuilt) throw std::runtime_error(rebuilt.error());
    rebuilt->result.snapshot_maps = std::move(out.result.snapshot_maps);
    rebuilt->result.pipeline.wall_s = out.result.pipeline.wall_s;
    out.result = std::move(rebuilt->result);
  }
  out.metrics["runs"].push_back(
      eval::run_metrics_row(labels, out.result, config.closed_loop ? &out.result : nullptr));
  out.metrics["config"] = eval::metrics_config(summary);
  out.settings = std::move(settings);
  return out;
}

void write_run_outputs(const std::string& dir, const eval::RunConfig& config, const RunOutcome& run,
                       bool figures) {
  std::filesystem::create_directories(dir);
  const std::filesystem::path d(dir);
  std::ofstream(d / "metrics.json") << run.metrics.dump(2) << "\n";
  std::ofstream(d / "run_config.yaml") << config::to_yaml(config);
  std::vector<DemoFigure> panels;
  if (figures && !run.result.snapshot_maps.empty())
    panels = write_figure3_panels(dir, run.settings, run.result);
  std::ofstream o(d / "report.md");
  const nlohmann::json& c = run.metrics["config"]["run"];
  o << "# cooperrisk run: " << c["name"].get<std::string>() << "\n\n"
    << "Scenario `" << c["scenario"].get<std::string>() << "`, " << c["duration_s"].get<double>()
    << " s of simulated time at 10 Hz, perception `" << c["perception"].get<std::string>()
    << "`, predictor `" << c["predictor"].get<std::string>() << "`, detector `"
    << c["detector"].get<std::string>() << "`, link latency "
    << c["link"]["latency_fixed_s"].get<double>() << " s, pose noise "
    << c["link"]["position_noise_m"].get<double>() << " m / "
    << c["link"]["heading_noise_deg"].get<double>() << " deg"
    << (c["closed_loop"].get<bool>() ? "; closed loop (the CAVs drive the risk-aware plans)" : "")
    << "; bus " << c["bus"].get<std::string>()
    << ". The run config as resolved: `run_config.yaml`; every number: `metrics.json`.\n\n"
    << eval::summary_table(run.metrics, true) << "\n";
  for (const DemoFigure& f : panels)
    o << "![" << f.ego_id << ": detections, risk map, plans](" << f.file << ")\n\n";
  o << metric_conventions_markdown();
}

namespace {

int run_run(const RunOptions& o) {
  eval::RunConfig config;
  try {
    config = eval::load_run_config(o.config);
  } catch (const std::exception& e) {
    std::cerr << "cooperrisk run: " << e.what() << "\n";
    return 2;
  }
  const std::string output =
      o.output.empty()
          ? "out/run/" + (config.name.empty() ? std::filesystem::path(o.config).stem().string()
                                              : config.name)
          : o.output;
  if (!o.bus.empty()) {
    for (const auto& [kind, name] : enum_names(bus::BusKind{})) {
      if (name == o.bus) config.bus = kind;
    }
  }
  std::string record = o.record;
  bool overwrite = o.force;
  if (config.bus != bus::BusKind::kInProcess && record.empty()) {
    record = (std::filesystem::path(output) / "run.db").string();
    overwrite = true;
    std::filesystem::create_directories(output);
  }
  // A domain of its own per process, so that parallel runs (a sweep) do not meet.
  const std::uint32_t domain =
      o.domain.value_or(100U + static_cast<std::uint32_t>(::getpid()) % 100U);
  try {
    const RunOutcome run = execute_run(config, record, overwrite, !o.json, domain);
    write_run_outputs(output, config, run, o.figures);
    if (o.json) {
      std::cout << run.metrics.dump(2) << "\n";
    } else {
      std::cout << eval::summary_table(run.metrics, false) << "wrote " << output
                << "/metrics.json and report.md"
                << (o.record.empty() ? std::string() : "; recording " + o.record) << "\n";
    }
  } catch (const config::ConfigError& e) {
    std::cerr << "cooperrisk run: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "cooperrisk run: " << o.config << ": " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

void add_run_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<RunOptions>();
  auto* cmd = app.add_subcommand(
      "run", "one experiment from a YAML run config (deploy/experiments/): metrics.json, report");
  cmd->footer(
      "The run config's keys and defaults: cooperrisk config defaults run\n"
      "Example: cooperrisk run deploy/experiments/default.yaml --output out/run/default");
  cmd->add_option("config", o->config, "run config (YAML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", o->output, "output directory (default out/run/<name>)");
  cmd->add_option("--record", o->record, "also record every topic into this SQLite file");
  cmd->add_option("--bus", o->bus,
                  "inproc, or fastdds / cyclone: the nodes talk over DDS on loopback (default: "
                  "the config's; recorded to DIR/run.db and scored from it)")
      ->check(CLI::IsMember({"inproc", "fastdds", "cyclone"}));
  cmd->add_option("--domain", o->domain, "DDS domain with --bus (default 100 + pid % 100)")
      ->check(CLI::Range(0, 232));
  cmd->add_flag("--force", o->force, "replace an existing recording");
  cmd->add_flag("!--no-figures", o->figures, "skip the Figure-3 PNGs");
  cmd->add_flag("--json", o->json, "print metrics.json on stdout (no progress bar)");
  cmd->callback([o, &exit_code] { exit_code = run_run(*o); });
}

}  // namespace cooperrisk::tools
