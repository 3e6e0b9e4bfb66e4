#include "demo_planning.hpp"

#include "cooperrisk/core/config.hpp"
#include "cooperrisk/eval/planning_run.hpp"
#include "default_scenario.hpp"

namespace cooperrisk::tools {
namespace {

nlohmann::json number_or_null(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

}  // namespace

nlohmann::json run_demo_planning(double sim_seconds) {
  eval::PlanningSettings s;
  s.pipeline.scenario = config::load_string<sim::ScenarioConfig>(kDefaultScenarioYaml,
                                                                 "embedded crossroad_signal.yaml");
  s.pipeline.duration_s = sim_seconds;
  const eval::PlanningResult open = eval::run_planning(s);
  s.pipeline.closed_loop = true;
  const eval::PlanningResult closed = eval::run_planning(s);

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
                      {"wall_seconds", open.pipeline.wall_s + closed.pipeline.wall_s}};
  std::size_t collisions = 0;
  for (const auto& [ego, m] : closed.driven) {
    collisions += m.events.size();
    j["closed_loop"][ego] = {{"collisions", m.events.size()},
                             {"mean_speed_mps", number_or_null(m.mean_speed_mps)},
                             {"max_abs_jerk_mps3", number_or_null(m.max_abs_jerk_mps3)}};
  }
  j["closed_loop_collisions"] = collisions;
  j["ok"] = aware.plans == 2 * open.truth.size() && blind.plans == aware.plans &&
            aware.cr.rate.has_value() && blind.cr.rate.has_value();
  return j;
}

}  // namespace cooperrisk::tools
