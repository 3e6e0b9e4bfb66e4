// cooperrisk_detector_calibration: fits the detector error model to the PCL detector on
// the shipped generated scenarios and compares the shipped defaults
// (DetectorModelConfig{} for CAVs, DetectorModelConfig::roadside() for roadside units)
// with the PCL detector: detection rate vs points, AP@0.5 per scenario.
// The procedure and the numbers: agents/perception_model/README.md, "Calibration".
//
//   cooperrisk_detector_calibration [--scenarios DIR] [--end SECONDS] [--step SECONDS]
//
// Defaults: the repository's deploy/scenarios, t = 0, 1, ..., 30 s.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <map>
#include <string>
#include <vector>

#include "cooperrisk/eval/average_precision.hpp"
#include "detector_calibration.hpp"

namespace {

using namespace cooperrisk;
using namespace cooperrisk::agents;
using calibration::CalibrationData;
using calibration::KindFit;

constexpr int kModelRepetitions = 4;

DetectorModelConfig shipped(bool roadside) {
  return roadside ? DetectorModelConfig::roadside() : DetectorModelConfig{};
}

void print_fit(const char* kind, const KindFit& f) {
  const fit::DetectionFit& d = f.detection;
  std::printf("\n== %s: %zu frames, %zu objects with >= %u points (%zu detected), %zu matches\n",
              kind, f.frames, d.samples, d.config.min_points, d.detected, f.matches);
  std::printf("detection.points_at_half        %.3f  (ln: se %.3f)\n", d.config.points_at_half,
              d.log_points_at_half_se);
  std::printf("detection.slope_per_log_points  %.3f  (se %.3f)\n", d.config.slope_per_log_points,
              d.slope_se);
  std::printf("detection.range_logit_per_m     %.4f (se %.4f)\n", d.config.range_logit_per_m,
              d.range_logit_se);
  std::printf("detection.occluded_logit        %.3f  (se %.3f)\n", d.config.occluded_logit,
              d.occluded_logit_se);
  std::printf("detection.max_probability       %.4f (se %.4f)  converged %d, log-lik %.1f\n",
              d.config.max_probability, d.max_probability_se, d.converged ? 1 : 0,
              d.log_likelihood);
  std::printf("box.center_base_m               %.4f (se %.4f)  [%zu unoccluded, %zu occluded]\n",
              f.center.base, f.center.base_se, f.center.samples, f.center.occluded_samples);
  std::printf("box.center_per_m                %.5f (se %.5f)\n", f.center.per_m,
              f.center.per_m_se);
  std::printf("box.center_sparsity_m           %.4f (se %.4f)\n", f.center.sparsity,
              f.center.sparsity_se);
  std::printf("box.occluded_factor             %.3f\n", f.center.occluded_factor);
  std::printf("box.vertical_ratio              %.3f\n", f.vertical_ratio);
  std::printf("box.heading_base_deg            %.3f  (se %.3f)  [%zu elongated]\n", f.heading.base,
              f.heading.base_se, f.heading_samples);
  std::printf("box.heading_sparsity_deg        %.3f  (se %.3f)  (occluded factor %.2f)\n",
              f.heading.sparsity, f.heading.sparsity_se, f.heading.occluded_factor);
  std::printf("box.heading_flip_probability    %.4f\n", f.flip_rate);
  std::printf("box.size_base_rel               %.4f (se %.4f)\n", f.size.base, f.size.base_se);
  std::printf("box.size_sparsity_rel           %.4f (se %.4f)  (occluded factor %.2f)\n",
              f.size.sparsity, f.size.sparsity_se, f.size.occluded_factor);
  std::printf("class_confusion_probability     %.4f\n", f.class_confusion);
  std::printf("score: points_at_half %.2f slope %.3f min %.3f max %.3f noise %.3f\n",
              f.score.points_at_half, f.score.slope_per_log_points, f.score.min, f.score.max,
              f.score.noise_stddev);
  const FalsePositiveConfig& fp = f.false_positives;
  std::printf("false_positives.rate_per_frame  %.3f  (se %.3f, %zu in all)\n", f.fp_rate,
              f.fp_rate_se, f.fp_count);
  std::printf("false_positives ranges [%.1f, %.1f] m (5-95 %%), score %.3f +- %.3f, size sd %.3f\n",
              fp.min_range_m, fp.max_range_m, fp.score_mean, fp.score_stddev, fp.size_rel_stddev);
  for (const auto& [name, s] : {std::pair{"car", fp.car}, std::pair{"pedestrian", fp.pedestrian},
                                std::pair{"cyclist", fp.cyclist}}) {
    std::printf("  %-10s weight %.3f  %.2f x %.2f x %.2f m\n", name, s.weight, s.length_m,
                s.width_m, s.height_m);
  }
  std::printf("matches of objects below min_points: %zu\n", f.matches_below_min_points);
}

// PCL detection rate per point bin against the expectation of a model config.
void print_curve(const char* kind, const CalibrationData& data, bool roadside,
                 const DetectorModelConfig& fitted, const DetectorModelConfig& defaults) {
  const std::vector<std::uint32_t> edges{0, 5, 10, 20, 50, 100, 200, 500, 1000000};
  std::printf("\n%s detection rate vs points (occluded share in brackets)\n", kind);
  std::printf("| points | objects | PCL | model (shipped) | model (this fit) |\n|---|---|---|---|---|\n");
  for (std::size_t b = 0; b + 1 < edges.size(); ++b) {
    double n = 0.0, hits = 0.0, p_def = 0.0, p_fit = 0.0, occ = 0.0;
    for (const calibration::TruthRecord& t : data.truth) {
      if (t.roadside != roadside || t.points < edges[b] || t.points >= edges[b + 1]) continue;
      n += 1.0;
      hits += t.detected ? 1.0 : 0.0;
      occ += t.occluded ? 1.0 : 0.0;
      p_def += detection_probability(defaults.detection, t.points, t.range_m, t.occluded);
      p_fit += detection_probability(fitted.detection, t.points, t.range_m, t.occluded);
    }
    if (n == 0.0) continue;
    std::printf("| %u-%s | %.0f (%.0f %%) | %.3f | %.3f | %.3f |\n", edges[b],
                b + 2 == edges.size() ? "" : std::to_string(edges[b + 1] - 1).c_str(), n,
                100.0 * occ / n, hits / n, p_def / n, p_fit / n);
  }
}

// "AP (TP/FP per frame)" of a set of frames.
std::string ap_cell(const std::vector<eval::ApFrame>& frames) {
  const eval::ApResult r = eval::average_precision(frames);
  const double n = static_cast<double>(frames.size());
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3f (%.2f / %.2f)", r.ap.value_or(0.0),
                static_cast<double>(r.true_positives) / n,
                static_cast<double>(r.false_positives) / n);
  return buf;
}

// AP@0.5 (ground truth with >= 5 points) per scenario and kind: PCL and the shipped model.
void print_ap(const CalibrationData& data, const DetectorModelConfig& cav_fit,
              const DetectorModelConfig& rsu_fit) {
  std::map<std::string, std::vector<eval::ApFrame>> pcl, model, fitted;
  DetectorErrorModel cav_model(shipped(false));
  DetectorErrorModel rsu_model(shipped(true));
  DetectorErrorModel cav_fitted(cav_fit);
  DetectorErrorModel rsu_fitted(rsu_fit);
  for (const calibration::ScanRecord& s : data.scans) {
    const std::string kind = s.roadside ? "rsu" : "cav";
    for (const std::string& key : {s.scenario + " " + kind, std::string("all ") + kind}) {
      pcl[key].push_back(
          calibration::ap_frame(s, s.pcl_world, calibration::GroundTruthSet::kWithPoints));
    }
    for (int r = 0; r < kModelRepetitions; ++r) {
      const auto dets = calibration::model_detections(s.roadside ? rsu_model : cav_model, s);
      const auto frame = calibration::ap_frame(s, dets, calibration::GroundTruthSet::kWithPoints);
      model[s.scenario + " " + kind].push_back(frame);
      model[std::string("all ") + kind].push_back(frame);
      const auto f = calibration::ap_frame(
          s, calibration::model_detections(s.roadside ? rsu_fitted : cav_fitted, s),
          calibration::GroundTruthSet::kWithPoints);
      fitted[s.scenario + " " + kind].push_back(f);
      fitted[std::string("all ") + kind].push_back(f);
    }
  }
  std::printf("\nAP@0.5 (true / false positives per frame), GT within 50 m with >= 5 "
              "points (model: %d runs per scan)\n",
              kModelRepetitions);
  std::printf("| scenario | agent | PCL | model (shipped) | model (this fit) |\n|---|---|---|---|---|\n");
  for (const auto& [key, frames] : pcl) {
    const auto space = key.find(' ');
    std::printf("| %s | %s | %s | %s | %s |\n", key.substr(0, space).c_str(),
                key.substr(space + 1).c_str(), ap_cell(frames).c_str(),
                ap_cell(model[key]).c_str(), ap_cell(fitted[key]).c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::string dir = COOPERRISK_SCENARIO_DIR;
    double end_s = 30.0;
    double step_s = 1.0;
    for (int i = 1; i + 1 < argc; i += 2) {
      const std::string key = argv[i];
      if (key == "--scenarios") {
        dir = argv[i + 1];
      } else if (key == "--end") {
        end_s = std::stod(argv[i + 1]);
      } else if (key == "--step") {
        step_s = std::stod(argv[i + 1]);
      } else {
        std::fprintf(stderr, "unknown option %s\n", key.c_str());
        return 2;
      }
    }
    if ((argc - 1) % 2 != 0 || !(step_s > 0.0)) {
      std::fprintf(stderr, "usage: %s [--scenarios DIR] [--end SECONDS] [--step SECONDS]\n",
                   argv[0]);
      return 2;
    }
    std::vector<double> times;
    for (double t = 0.0; t <= end_s + 1e-9; t += step_s) times.push_back(t);
    const auto scenarios = calibration::generated_scenarios(dir);
    const auto start = std::chrono::steady_clock::now();
    const CalibrationData data = calibration::collect(scenarios, times);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("%zu scenarios x %zu ticks: %zu scans, %zu ground-truth records, %zu false "
                "positives (%.1f s)\n",
                scenarios.size(), times.size(), data.scans.size(), data.truth.size(),
                data.false_positives.size(), seconds);
    const LidarDetectorConfig pcl;
    const std::uint32_t min_points = pcl.cluster.min_points;
    DetectorModelConfig fits[2];
    for (const bool roadside : {false, true}) {
      const char* kind = roadside ? "RSU" : "CAV";
      const KindFit f = calibration::fit_kind(data, roadside, min_points);
      print_fit(kind, f);
      const DetectorModelConfig fitted = calibration::apply(f, shipped(roadside), data, roadside);
      fits[roadside ? 1 : 0] = fitted;
      std::printf("matches below IoU %.1f: PCL %.4f, model as fitted %.4f, after the sigma "
                  "scale %.3f: %.4f\n",
                  calibration::kCoreIou, f.share_below_core,
                  calibration::model_share_below_core(calibration::apply(f, shipped(roadside)),
                                                      data, roadside),
                  fitted.box.center_base_m / f.center.base,
                  calibration::model_share_below_core(fitted, data, roadside));
      print_curve(kind, data, roadside, fitted, shipped(roadside));
      const auto samples = calibration::detection_samples(data, roadside);
      std::printf("log-likelihood of the detections: shipped %.1f, this fit %.1f\n",
                  fit::detection_log_likelihood(shipped(roadside).detection, samples),
                  fit::detection_log_likelihood(fitted.detection, samples));
    }
    for (const bool roadside : {false, true}) {
      const BoxNoiseConfig& b = fits[roadside ? 1 : 0].box;
      std::printf("\n%s box after the IoU matching: center %.4f + %.5f r + %.4f/sqrt(n) m, "
                  "heading %.3f + %.3f/sqrt(n) deg, size %.4f + %.4f/sqrt(n), z ratio %.3f\n",
                  roadside ? "RSU" : "CAV", b.center_base_m, b.center_per_m, b.center_sparsity_m,
                  b.heading_base_deg, b.heading_sparsity_deg, b.size_base_rel,
                  b.size_sparsity_rel, b.vertical_ratio);
    }
    print_ap(data, fits[0], fits[1]);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cooperrisk_detector_calibration: %s\n", e.what());
    return 1;
  }
}
