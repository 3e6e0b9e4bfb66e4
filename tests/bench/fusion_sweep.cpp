// The delay and pose-noise sweep of the fusion server (issue "Fusion server": what latency
// compensation buys). Each point runs the whole perception pipeline in one process
// (world, four agents with the detector error model, fusion nodes; lock-step; in-process
// bus) and scores the fused detections of both egos against the ground truth at the tick:
// AP@0.5 (global sort) and the mean centre error of detections within 2 m of a GT box.
//
// Delay sweep: one run per delay, two fusion nodes side by side on the same agents
// (compensated = propagate_stale on, raw = off). Noise sweep: position sigma s m and
// heading sigma s deg together, 100 ms delay, compensated.
// Run: build/default/tests/fusion/cooperrisk_fusion_sweep [--scenario NAME] [--duration S]
//      (prints a markdown table; docs/performance.md quotes it)
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "cooperrisk/eval/perception_pipeline.hpp"

namespace {

using namespace cooperrisk;
using namespace cooperrisk::fusion;
using namespace cooperrisk::eval;

struct Options {
  std::string scenario = "crossroad_signal";
  double duration_s = 12.0;
  std::vector<double> delays_s{0.0, 0.1, 0.2, 0.3, 0.4, 0.5};
  std::vector<double> noises{0.0, 0.2, 0.4, 0.6, 0.8, 1.0};
};

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--scenario") == 0) {
      o.scenario = argv[i + 1];
    } else if (std::strcmp(argv[i], "--duration") == 0) {
      o.duration_s = std::stod(argv[i + 1]);
    } else if (std::strcmp(argv[i], "--points") == 0) {  // the smoke test: one point each
      const auto n = static_cast<std::size_t>(std::stoul(argv[i + 1]));
      o.delays_s.resize(std::min(n, o.delays_s.size()));
      o.noises.resize(std::min(n, o.noises.size()));
    } else {
      std::fprintf(stderr, "usage: %s [--scenario NAME] [--duration S] [--points N]\n", argv[0]);
      std::exit(2);
    }
  }
  return o;
}

PipelineSettings settings_for(const Options& o, double delay_s, double noise) {
  PipelineSettings s;
  s.scenario_file = std::string(COOPERRISK_SCENARIO_DIR) + "/" + o.scenario + ".yaml";
  s.duration_s = o.duration_s;
  s.link.latency_fixed_s = delay_s;
  s.link.position_noise_m = noise;
  s.link.heading_noise_deg = noise;
  return s;
}

// The first 2 s are left out: tracks need a few ticks before they can tell velocities.
constexpr std::size_t kSettleTicks = 20;

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  const EvaluationRange range;
  std::printf("scenario %s, %.0f s per point, egos cav1 + cav2, detector model\n\n",
              o.scenario.c_str(), o.duration_s);
  std::printf("| delay [ms] | AP compensated | AP raw | centre error compensated [m] | "
              "centre error raw [m] |\n|---|---|---|---|---|\n");
  for (const double d : o.delays_s) {
    PipelineSettings s = settings_for(o, d, 0.2);
    FusionNodeConfig raw = fusion_named("raw", PerceptionMode::kV2x);
    raw.fusion.propagate_stale = false;
    s.fusions = {fusion_named("compensated", PerceptionMode::kV2x), raw};
    const PipelineResult r = run_pipeline(s);
    const ViewScore with = score_detections(r.ticks.at("compensated"), range, kSettleTicks);
    const ViewScore without = score_detections(r.ticks.at("raw"), range, kSettleTicks);
    std::printf("| %.0f | %.3f | %.3f | %.3f | %.3f |\n", d * 1e3, with.ap.ap.value_or(-1),
                without.ap.ap.value_or(-1), with.mean_position_error_m,
                without.mean_position_error_m);
    std::fflush(stdout);
  }
  std::printf("\n| pose noise [m, deg] | AP v2x | AP single | centre error v2x [m] |\n"
              "|---|---|---|---|\n");
  for (const double n : o.noises) {
    PipelineSettings s = settings_for(o, 0.1, n);
    s.fusions = {fusion_named("v2x", PerceptionMode::kV2x),
                 fusion_named("single", PerceptionMode::kSingle)};
    const PipelineResult r = run_pipeline(s);
    const ViewScore v2x = score_detections(r.ticks.at("v2x"), range, kSettleTicks);
    const ViewScore single = score_detections(r.ticks.at("single"), range, kSettleTicks);
    std::printf("| %.1f | %.3f | %.3f | %.3f |\n", n, v2x.ap.ap.value_or(-1),
                single.ap.ap.value_or(-1), v2x.mean_position_error_m);
    std::fflush(stdout);
  }
  return 0;
}
