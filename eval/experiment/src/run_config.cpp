#include "cooperrisk/eval/run_config.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cooperrisk/core/config.hpp"
#include "cooperrisk/prediction/registry.hpp"

namespace cooperrisk::eval {
namespace {

/// Over DDS a planner's tick waits this long for its own risk map once the risk
/// service's report is in (planner_node.hpp, await_input_s): a report is small and can
/// overtake the map it announces, which is fragmented [s, wall].
constexpr double kDdsAwaitInputS = 2.0;

}  // namespace

void validate(const RunConfig& c) {
  if (!(c.duration_s > 0.0 && c.duration_s <= 3600.0))
    throw std::invalid_argument("duration_s: expected a value in (0, 3600] s, got " +
                                std::to_string(c.duration_s));
  if (!(c.snapshot_time_s >= 0.0))
    throw std::invalid_argument("snapshot_time_s: expected >= 0 s, got " +
                                std::to_string(c.snapshot_time_s));
  if (c.closed_loop && !c.planning)
    throw std::invalid_argument("closed_loop: needs planning: true (the CAVs drive the plans)");
  if (auto e = fusion::validate(c.plausibility)) throw std::invalid_argument(*e);
  const std::vector<std::string> names = prediction::predictor_names();
  if (std::find(names.begin(), names.end(), c.predictor) == names.end()) {
    std::string known;
    for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("predictor: unknown predictor '" + c.predictor +
                                "' (known: " + known + ")");
  }
}

RunConfig load_run_config(const std::filesystem::path& file) {
  RunConfig c = config::load_file<RunConfig>(file);
  try {
    validate(c);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(file.string() + ": " + e.what());
  }
  if (!c.scenario.empty() && std::filesystem::path(c.scenario).is_relative())
    c.scenario = (std::filesystem::absolute(file).parent_path() / c.scenario).lexically_normal();
  return c;
}

PlanningSettings planning_settings(const RunConfig& c, sim::ScenarioConfig scenario,
                                   std::uint32_t dds_domain) {
  validate(c);
  if (c.seed) scenario.seed = *c.seed;
  PlanningSettings s;
  s.pipeline.scenario = std::move(scenario);
  s.pipeline.duration_s = c.duration_s;
  s.pipeline.detector = c.detector;
  s.pipeline.link = c.link;
  s.pipeline.closed_loop = c.closed_loop;
  s.pipeline.bus = c.bus;
  s.pipeline.dds = bus::loopback_dds_config(dds_domain);
  s.perception = c.perception;
  s.plausibility = c.plausibility;
  s.snapshot_time_s = c.snapshot_time_s;
  s.predictor = c.predictor;
  s.risk = c.risk;
  s.planner.mpc = c.mpc;
  if (c.bus != bus::BusKind::kInProcess) s.planner.await_input_s = kDdsAwaitInputS;
  s.collision = c.collision;
  if (!c.planning) s.variants.clear();
  return s;
}

}  // namespace cooperrisk::eval
