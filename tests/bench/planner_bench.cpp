// The planner on a fixed scene (issue 9's target: one plan of N = 30 steps at 0.1 s with
// 10 warm-started iterations <= 2 ms, a cold start with 150 iterations <= 10 ms).
// Needs no data files; about two minutes by hand with 5 repetitions.
//
// Scene: the dense scene's predictions (dense_scene.hpp: 60 participants x 6 modes) in
// an ego frame placed at a world pose with a yaw (so the frame rotation is exercised);
// a real map stack from RiskMapBuilder (defaults: 282 x 160 x 7, 0.5 m, float32) read
// through RiskMapField, and for comparison AnalyticRisk (the field at the trajectory
// points themselves, RiskQuery, fast expectation). Reference path like a junction: 20 m
// behind the ego straight ahead, 12 m further a left quarter circle of 15 m radius, then
// straight to the grid's edge. Ego on the path at 10 m/s, default MpcConfig (N = 30,
// dt = 0.1 s, v* = 10 m/s).
//
// Warm start as in the planner node: the previous plan (cold, 150 iterations, one tick
// earlier, at the map's stamp) shifted by one tick, its first control the one being
// applied, solved from its state after one step with the plan 0.1 s after the map. The
// iteration budgets are forced (solve(..., iterations)); the counter `mpc_iters` is the
// number actually done (fewer when an iteration finds no decrease), `risk_evals` the
// RiskSource calls of one plan.
//
// After the table: the targets and the ratios between benchmarks of the same run (medians
// when run with repetitions). Console output only; use --benchmark_out for JSON.
// Run: build/pbench/tests/planner/cooperrisk_planner_bench --benchmark_repetitions=5
//        --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cooperrisk/planner/analytic_risk.hpp"
#include "cooperrisk/planner/mpc.hpp"
#include "cooperrisk/planner/reference_path.hpp"
#include "cooperrisk/planner/risk_map_field.hpp"
#include "cooperrisk/risk/risk_map_builder.hpp"
#include "cooperrisk/risk/risk_query.hpp"
#include "dense_scene.hpp"

namespace cooperrisk::planner {
namespace {

/// World pose of the ego frame.
const msg::Pose3 kEgoFrame{310.0, -120.0, 0.0, 0.0, 0.0, 0.6};
constexpr double kSpeedMps = 10.0;
constexpr double kTickS = 0.1;
constexpr std::size_t kWarmIterations = 10;
constexpr std::size_t kColdIterations = 150;

map::Point2 to_world(double x, double y) {
  const double c = std::cos(kEgoFrame.yaw_rad), s = std::sin(kEgoFrame.yaw_rad);
  return {kEgoFrame.x_m + c * x - s * y, kEgoFrame.y_m + s * x + c * y};
}

// In the ego frame: (-20, 0) -> (12, 0), arc about (12, 15) to (27, 15), -> (27, 39).
ReferencePath junction_path() {
  std::vector<map::Point2> p{to_world(-20.0, 0.0)};
  for (int i = 0; i <= 30; ++i) {
    const double a = -std::numbers::pi / 2 + std::numbers::pi / 2 * i / 30;
    p.push_back(to_world(12.0 + 15.0 * std::cos(a), 15.0 + 15.0 * std::sin(a)));
  }
  p.push_back(to_world(27.0, 39.0));
  std::string error;
  return *ReferencePath::create(p, &error);
}

/// A source that counts its calls (single-threaded use only).
class Counting final : public RiskSource {
 public:
  explicit Counting(const RiskSource& inner) : inner_(inner) {}
  RiskSample evaluate(const EgoPose& ego, double t_s) const override {
    ++calls_;
    return inner_.evaluate(ego, t_s);
  }
  [[nodiscard]] std::size_t calls() const { return calls_; }

 private:
  const RiskSource& inner_;
  mutable std::size_t calls_ = 0;
};

/// One risk input: the source of the current plan and of the previous one (a tick earlier
/// relative to the same map or predictions), the previous plan (cold, full budget, from
/// the ego) and the state a tick later on it.
struct Input {
  std::unique_ptr<RiskSource> previous_source;
  std::unique_ptr<RiskSource> source;
  MpcSolution previous;
  PathState x0;
};

struct Scene {
  MpcPlanner planner{MpcConfig{}};
  ReferencePath path = junction_path();
  msg::RiskMap map_f32;
  msg::RiskMap map_u16;
  Input map;
  Input analytic;
  std::vector<std::pair<EgoPose, double>> points;  // on the path at the plan's s and times
};

void make_previous_plan(const Scene& s, Input& in) {
  const map::Point2 p = to_world(0.0, 0.0);
  const EgoPose ego{p.x_m, p.y_m, kEgoFrame.yaw_rad, kSpeedMps};
  in.previous = s.planner.solve(MpcPlanner::path_state(s.path, ego), s.path,
                                in.previous_source.get(), {}, kColdIterations);
  in.x0 = in.previous.states[1];
}

const Scene& scene() {
  static const std::unique_ptr<Scene> scene = [] {
    auto s = std::make_unique<Scene>();
    msg::PredictionSet set = bench::dense_scene();
    set.ego_pose = kEgoFrame;
    const risk::EgoState ego{0.0, 0.0, 0.0, kSpeedMps};  // ego frame: heading 0
    {
      risk::RiskMapBuilder builder(risk::RiskFieldConfig{}, risk::RiskMapConfig{});
      s->map_f32 = builder.build(set, ego).map;
    }
    {
      risk::RiskMapConfig u16;
      u16.encoding = risk::MapEncoding::kUint16;
      risk::RiskMapBuilder builder(risk::RiskFieldConfig{}, u16);
      s->map_u16 = builder.build(set, ego).map;
    }
    // The map is stamped at the previous plan; the current plan is a tick later.
    s->map.previous_source = std::make_unique<RiskMapField>(s->map_f32, s->map_f32.ego_pose, 0.0);
    s->map.source = std::make_unique<RiskMapField>(s->map_f32, s->map_f32.ego_pose, kTickS);
    auto query = std::make_shared<const risk::RiskQuery>(risk::RiskFieldConfig{}, set);
    s->analytic.previous_source = std::make_unique<AnalyticRisk>(query, set.ego_pose, 0.0);
    s->analytic.source = std::make_unique<AnalyticRisk>(query, set.ego_pose, kTickS);
    make_previous_plan(*s, s->map);
    make_previous_plan(*s, s->analytic);
    for (std::size_t k = 1; k < s->map.previous.states.size(); ++k) {
      const PathState& x = s->map.previous.states[k];
      s->points.emplace_back(MpcPlanner::world_pose(s->path, {x.s_m, x.v_mps, 0.0, 0.0}),
                             static_cast<double>(k - 1) * kTickS);
    }
    return s;
  }();
  return *scene;
}

// The counters of one plan: iterations done, converged, risk calls, the risk term.
void report_plan(benchmark::State& state, const Input& in, const std::vector<Control>& warm,
                 std::size_t budget, std::optional<Control> applied) {
  const Scene& s = scene();
  const Counting counting(*in.source);
  const MpcSolution solution = s.planner.solve(in.x0, s.path, &counting, warm, budget, applied);
  state.counters["mpc_iters"] = static_cast<double>(solution.iterations);
  state.counters["converged"] = solution.converged ? 1.0 : 0.0;
  state.counters["risk_evals"] = static_cast<double>(counting.calls());
  state.counters["risk_cost"] = solution.cost.risk;
}

// As the node: the previous plan shifted, its first control the one being applied.
void plan_warm(benchmark::State& state, const Input& in) {
  const Scene& s = scene();
  const std::size_t n = s.planner.config().horizon_steps;
  const Control applied = in.previous.controls.front();
  for (auto _ : state) {
    const std::vector<Control> warm = shift_controls(in.previous.controls, kTickS, kTickS, n);
    MpcSolution solution =
        s.planner.solve(in.x0, s.path, in.source.get(), warm, kWarmIterations, applied);
    benchmark::DoNotOptimize(solution.controls.data());
  }
  report_plan(state, in, shift_controls(in.previous.controls, kTickS, kTickS, n), kWarmIterations,
              applied);
}

// As the node's first plan: no previous plan, no applied control.
void plan_cold(benchmark::State& state, const Input& in) {
  const Scene& s = scene();
  for (auto _ : state) {
    MpcSolution solution = s.planner.solve(in.x0, s.path, in.source.get(), {}, kColdIterations);
    benchmark::DoNotOptimize(solution.controls.data());
  }
  report_plan(state, in, {}, kColdIterations, std::nullopt);
}

void BM_PlanWarm10(benchmark::State& state) { plan_warm(state, scene().map); }
void BM_PlanCold150(benchmark::State& state) { plan_cold(state, scene().map); }
void BM_PlanWarm10Analytic(benchmark::State& state) { plan_warm(state, scene().analytic); }
void BM_PlanCold150Analytic(benchmark::State& state) { plan_cold(state, scene().analytic); }
BENCHMARK(BM_PlanWarm10)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanCold150)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanWarm10Analytic)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanCold150Analytic)->Unit(benchmark::kMillisecond);

// Decoding a received map (282 x 160 x 7 cells into doubles); arg 0 float32, 1 uint16.
void BM_RiskMapFieldConstruct(benchmark::State& state) {
  const msg::RiskMap& map = state.range(0) == 0 ? scene().map_f32 : scene().map_u16;
  for (auto _ : state) {
    RiskMapField field(map, map.ego_pose, kTickS);
    benchmark::DoNotOptimize(&field);
  }
  state.SetLabel(state.range(0) == 0 ? "float32" : "uint16");
}
BENCHMARK(BM_RiskMapFieldConstruct)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// One evaluate() call, walking over the 30 points of a plan (on the path, at its speeds).
void evaluate(benchmark::State& state, const RiskSource& source) {
  const auto& points = scene().points;
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& [pose, t] = points[i];
    benchmark::DoNotOptimize(source.evaluate(pose, t));
    i = i + 1 == points.size() ? 0 : i + 1;
  }
}
void BM_RiskMapFieldEvaluate(benchmark::State& state) { evaluate(state, *scene().map.source); }
void BM_AnalyticRiskEvaluate(benchmark::State& state) { evaluate(state, *scene().analytic.source); }
BENCHMARK(BM_RiskMapFieldEvaluate);
BENCHMARK(BM_AnalyticRiskEvaluate)->Unit(benchmark::kMicrosecond);

/// The console table, then the targets and ratios of this run: per benchmark the median
/// real time if there were repetitions, else the last run's.
class RatioReporter final : public benchmark::ConsoleReporter {
 public:
  RatioReporter() : benchmark::ConsoleReporter(OO_None) {}

  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.error_occurred) continue;
      const double s = r.GetAdjustedRealTime() / benchmark::GetTimeUnitMultiplier(r.time_unit);
      const std::string name = r.run_name.str();
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name == "median") {
        medians_[name] = s;
      } else if (r.run_type == Run::RT_Iteration) {
        last_[name] = s;
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }

  void Finalize() override {
    target("BM_PlanWarm10", 2e-3);
    target("BM_PlanCold150", 10e-3);
    ratio("BM_PlanWarm10Analytic", "BM_PlanWarm10");
    ratio("BM_PlanCold150Analytic", "BM_PlanCold150");
    ratio("BM_AnalyticRiskEvaluate", "BM_RiskMapFieldEvaluate");
    ratio("BM_PlanCold150", "BM_PlanWarm10");
    ratio("BM_RiskMapFieldConstruct/0", "BM_PlanWarm10");
    ConsoleReporter::Finalize();
  }

 private:
  [[nodiscard]] std::optional<double> seconds(const std::string& name) const {
    if (auto m = medians_.find(name); m != medians_.end()) return m->second;
    if (auto l = last_.find(name); l != last_.end()) return l->second;
    return std::nullopt;
  }
  void target(const std::string& name, double limit_s) const {
    if (auto s = seconds(name)) {
      char line[160];
      std::snprintf(line, sizeof line, "target %s: %.3f ms <= %.0f ms: %s\n", name.c_str(),
                    *s * 1e3, limit_s * 1e3, *s <= limit_s ? "met" : "NOT met");
      GetOutputStream() << line;
    }
  }
  void ratio(const std::string& a, const std::string& b) const {
    const auto sa = seconds(a), sb = seconds(b);
    if (sa && sb && *sb > 0.0) {
      char line[160];
      std::snprintf(line, sizeof line, "ratio %s / %s = %.1f\n", a.c_str(), b.c_str(), *sa / *sb);
      GetOutputStream() << line;
    }
  }

  std::map<std::string, double> medians_;
  std::map<std::string, double> last_;
};

}  // namespace
}  // namespace cooperrisk::planner

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  cooperrisk::planner::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
