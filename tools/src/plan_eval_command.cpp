// `cooperrisk plan-eval`: the whole pipeline with planners on one or more scenarios
// (eval/pipeline/planning_run.hpp): the risk-aware MPC and its risk-blind baseline plan
// every tick from the same states over the same risk maps; prints each variant's
// open-loop collision rate CR (paper Table 1) and their ratio, and with --closed-loop
// what the CAVs really drove when following the risk-aware plans.
#include <CLI/CLI.hpp>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include "cooperrisk/core/config.hpp"
#include "cooperrisk/eval/planning_run.hpp"
#include "cooperrisk/prediction/registry.hpp"
#include "default_scenario.hpp"
#include "progress_bar.hpp"

namespace cooperrisk::tools {
namespace {

struct PlanEvalOptions {
  std::vector<std::string> scenarios;
  double duration_s = 20.0;
  std::string predictor = "map";
  std::string detector = "model";
  bool closed_loop = false;
  double desired_speed_mps = 10.0;
  std::optional<double> risk_weight;
  std::string planner_config;
  std::string exposure = "object_frame";
  std::string drive = "risk_aware";
  bool json = false;
};

nlohmann::ordered_json optional_number(const std::optional<double>& v) {
  return v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(nullptr);
}

nlohmann::ordered_json run_one(const PlanEvalOptions& o, const std::string& scenario_file) {
  eval::PlanningSettings s;
  if (scenario_file.empty()) {
    s.pipeline.scenario = config::load_string<sim::ScenarioConfig>(
        kDefaultScenarioYaml, "embedded crossroad_signal.yaml");
  } else {
    s.pipeline.scenario_file = scenario_file;
  }
  s.pipeline.duration_s = o.duration_s;
  s.pipeline.closed_loop = o.closed_loop;
  s.pipeline.detector =
      o.detector == "pcl" ? agents::DetectorKind::kPcl : agents::DetectorKind::kModel;
  s.predictor = o.predictor;
  if (!o.planner_config.empty())
    s.planner = config::load_file<planner::PlannerNodeConfig>(o.planner_config);
  s.planner.mpc.desired_speed_mps = o.desired_speed_mps;
  if (o.risk_weight) s.variants[0].risk_weight = *o.risk_weight;
  // The first variant publishes on v2x/plan: the one the CAVs follow in closed loop.
  if (o.drive == "risk_blind") std::swap(s.variants[0], s.variants[1]);
  s.risk.exposure =
      o.exposure == "object_frame" ? risk::ExposureForm::kObjectFrame : risk::ExposureForm::kPaper;
  const eval::PlanningResult r = eval::run_planning(s);
  nlohmann::ordered_json j;
  j["scenario"] = scenario_file.empty() ? std::string("embedded crossroad_signal") : scenario_file;
  j["predictor"] = o.predictor;
  j["closed_loop"] = o.closed_loop;
  j["ticks"] = r.truth.size();
  for (const auto& [name, v] : r.variants) {
    j["variants"][name] = {{"plans", v.plans},
                           {"evaluated", v.cr.evaluated},
                           {"collided", v.cr.collided},
                           {"cr", optional_number(v.cr.rate)},
                           {"fallbacks", v.fallbacks},
                           {"solve_ms_mean", v.solve_ms_mean},
                           {"solve_ms_max", v.solve_ms_max}};
    for (const eval::PlanCollisionRecord& c : v.collisions) {
      j["variants"][name]["collisions"].push_back({{"ego", c.ego_id},
                                                   {"plan_stamp_s", 1e-9 * c.plan_stamp_ns},
                                                   {"after_s", c.after_s},
                                                   {"object_id", c.object_id}});
    }
  }
  const auto& aware = r.variants.at("risk_aware").cr;
  const auto& blind = r.variants.at("risk_blind").cr;
  j["driving"] = o.closed_loop ? nlohmann::ordered_json(o.drive) : nlohmann::ordered_json(nullptr);
  j["cr_ratio_aware_to_blind"] = aware.rate && blind.rate && *blind.rate > 0.0
                                     ? nlohmann::ordered_json(*aware.rate / *blind.rate)
                                     : nlohmann::ordered_json(nullptr);
  for (const auto& [ego, m] : r.driven) {
    j["driven"][ego] = {{"collisions", m.events.size()},
                        {"objects_hit", m.objects_hit.size()},
                        {"mean_speed_mps", optional_number(m.mean_speed_mps)},
                        {"path_length_m", m.path_length_m},
                        {"route_progress_m", optional_number(m.route_progress_m)},
                        {"route_progress_mps", optional_number(m.route_progress_mps)},
                        {"max_abs_accel_mps2", optional_number(m.max_abs_accel_mps2)},
                        {"max_abs_jerk_mps3", optional_number(m.max_abs_jerk_mps3)}};
  }
  j["wall_s"] = r.pipeline.wall_s;
  return j;
}

std::string fixed(const nlohmann::ordered_json& v, int digits = 3) {
  if (!v.is_number()) return "-";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v.get<double>());
  return buffer;
}

void print_text(const nlohmann::ordered_json& runs) {
  for (const auto& run : runs) {
    std::cout << run["scenario"].get<std::string>() << "  (" << run["ticks"] << " ticks, "
              << (run["closed_loop"].get<bool>() ? "closed loop" : "open loop") << ", predictor "
              << run["predictor"].get<std::string>() << ")\n";
    for (const auto& [name, v] : run["variants"].items()) {
      std::cout << "  " << name << ": CR " << fixed(v["cr"]) << " (" << v["collided"] << "/"
                << v["evaluated"] << " plans), fallbacks " << v["fallbacks"] << ", solve "
                << fixed(v["solve_ms_mean"], 2) << " ms mean, " << fixed(v["solve_ms_max"], 2)
                << " ms max\n";
    }
    std::cout << "  CR ratio risk-aware / risk-blind: " << fixed(run["cr_ratio_aware_to_blind"])
              << "\n";
    if (run.contains("driven")) {
      for (const auto& [ego, m] : run["driven"].items()) {
        std::cout << "  " << ego << " drove: " << m["collisions"] << " collisions, "
                  << fixed(m["mean_speed_mps"], 2) << " m/s mean, max |jerk| "
                  << fixed(m["max_abs_jerk_mps3"], 1) << " m/s^3\n";
      }
    }
  }
}

int run_plan_eval(const PlanEvalOptions& o) {
  std::vector<std::string> files = o.scenarios;
  if (files.empty()) files.push_back("");  // the embedded default scenario
  nlohmann::ordered_json runs = nlohmann::ordered_json::array();
  ProgressBar bar(files.size());
  int status = 0;
  for (std::size_t i = 0; i < files.size(); ++i) {
    bar.show(i, files[i].empty() ? "embedded default" : files[i], "running", 0.0);
    try {
      runs.push_back(run_one(o, files[i]));
    } catch (const config::ConfigError& e) {
      bar.finish();
      std::cerr << "cooperrisk plan-eval: " << e.what() << "\n";
      return 2;
    } catch (const std::exception& e) {  // one scenario failing does not hide the others
      bar.finish();
      std::cerr << "cooperrisk plan-eval: " << (files[i].empty() ? "default" : files[i]) << ": "
                << e.what() << "\n";
      status = 1;
    }
  }
  bar.finish();
  if (o.json) {
    std::cout << nlohmann::ordered_json{{"runs", runs}}.dump(2) << "\n";
  } else {
    print_text(runs);
  }
  return status;
}

}  // namespace

void add_plan_eval_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<PlanEvalOptions>();
  auto* cmd = app.add_subcommand(
      "plan-eval",
      "run the pipeline with the risk-aware MPC and its risk-blind baseline; report CR");
  cmd->add_option("--scenario", o->scenarios,
                  "scenario file(s) (default: the embedded crossroad_signal)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--duration", o->duration_s, "simulated seconds per scenario")
      ->check(CLI::Range(1.0, 600.0));
  cmd->add_option("--predictor", o->predictor, "the risk service's predictor")
      ->check(CLI::IsMember(prediction::predictor_names()));
  cmd->add_option("--detector", o->detector, "model (calibrated error model) or pcl (LiDAR + PCL)")
      ->check(CLI::IsMember({"model", "pcl"}));
  cmd->add_option("--desired-speed", o->desired_speed_mps, "the MPC's v* [m/s]")
      ->check(CLI::Range(1.0, 20.0));
  cmd->add_option("--risk-weight", o->risk_weight,
                  "the risk-aware variant's risk weight (default: the planner config's, 30)")
      ->check(CLI::Range(0.0, 1e6));
  cmd->add_option("--planner-config", o->planner_config,
                  "planner YAML (mpc weights and limits, route, ...; ego ids are set per CAV)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--exposure", o->exposure, "risk exposure form: paper or object_frame")
      ->check(CLI::IsMember({"paper", "object_frame"}));
  cmd->add_option("--drive", o->drive, "closed loop: the variant the CAVs follow")
      ->check(CLI::IsMember({"risk_aware", "risk_blind"}));
  cmd->add_flag("--closed-loop", o->closed_loop,
                "the CAVs follow the risk-aware plans (else the traffic model drives them)");
  cmd->add_flag("--json", o->json, "print one JSON object");
  cmd->callback([o, &exit_code] { exit_code = run_plan_eval(*o); });
}

}  // namespace cooperrisk::tools
