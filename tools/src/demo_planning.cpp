#include "demo_planning.hpp"

#include <future>

#include "cooperrisk/core/config.hpp"
#include "default_scenario.hpp"

namespace cooperrisk::tools {
namespace {

nlohmann::json number_or_null(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

}  // namespace

DemoPlanning run_demo_planning(double sim_seconds, double snapshot_time_s) {
  DemoPlanning d;
  eval::PlanningSettings& s = d.settings;
  s.pipeline.scenario = config::load_string<sim::ScenarioConfig>(kDefaultScenarioYaml,
                                                                 "embedded crossroad_signal.yaml");
  s.pipeline.duration_s = sim_seconds;
  s.snapshot_time_s = snapshot_time_s;
  // The three runs are independent (each its own bus, world and nodes) and deterministic:
  // run them side by side on the machine's cores.
  const auto run = [](eval::PlanningSettings settings) { return eval::run_planning(settings); };
  eval::PlanningSettings single = s;
  single.perception = eval::PerceptionMode::kSingle;
  eval::PlanningSettings closed_settings = s;
  closed_settings.pipeline.closed_loop = true;
  auto single_run = std::async(std::launch::async, run, single);
  auto closed_run = std::async(std::launch::async, run, closed_settings);
  d.open["v2x"] = eval::run_planning(s);
  d.open["single"] = single_run.get();
  d.closed = closed_run.get();
  d.wall_s["v2x"] = d.open["v2x"].pipeline.wall_s;
  d.wall_s["single"] = d.open["single"].pipeline.wall_s;
  d.wall_s["closed"] = d.closed.pipeline.wall_s;

  const eval::PlanningResult& open = d.open.at("v2x");
  const eval::VariantResult& aware = open.variants.at("risk_aware");
  const eval::VariantResult& blind = open.variants.at("risk_blind");
  nlohmann::json j = {{"scenario", s.pipeline.scenario.name},
                      {"ticks", open.truth.size()},
                      {"plans_risk_aware", aware.plans},
                      {"plans_risk_blind", blind.plans},
                      {"fallbacks", aware.fallbacks + blind.fallbacks},
                      {"cr_risk_aware", number_or_null(aware.cr.rate)},
                      {"cr_risk_blind", number_or_null(blind.cr.rate)},
                      {"solve_ms_mean", aware.solve_ms_mean},
                      {"solve_ms_max", aware.solve_ms_max},
                      {"wall_seconds", d.wall_s["v2x"] + d.wall_s["closed"]}};
  std::size_t collisions = 0;
  for (const auto& [ego, m] : d.closed.driven) {
    collisions += m.events.size();
    j["closed_loop"][ego] = {{"collisions", m.events.size()},
                             {"mean_speed_mps", number_or_null(m.mean_speed_mps)},
                             {"route_progress_mps", number_or_null(m.route_progress_mps)},
                             {"max_abs_jerk_mps3", number_or_null(m.max_abs_jerk_mps3)}};
  }
  j["closed_loop_collisions"] = collisions;
  j["ok"] = aware.plans == 2 * open.truth.size() && blind.plans == aware.plans &&
            aware.cr.rate.has_value() && blind.cr.rate.has_value();
  d.summary = std::move(j);
  return d;
}

}  // namespace cooperrisk::tools
