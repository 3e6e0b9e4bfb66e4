// Calibration of the predictors' sigma models on the shipped generated scenarios
// (deploy/scenarios/*.yaml with world: generated; the held-out suite is not used).
//
// Each world runs its duration_s twice (its seed, seed + 1000); ground truth is sampled at 2 Hz. At
// every sample time t0 >= 2 s, every participant present at t0 - 2 ... t0 + 3 s gives one forecast
// from its ground-truth state (history: the five 2 Hz samples t0 - 2 ... t0), and its
// errors at 0.5 ... 3 s are split into along-track (along the predicted heading) and
// cross-track. The RMS per step and class group is fitted with fit_sigma_model().
//   * cv: the errors of the constant-velocity forecast -> CvConfig's sigma models.
//   * map: the errors of the mode nearest the ground truth (minADE mode, scene
//     consistency off) -> MapConfig's per-mode sigma models.
// The test prints the table and checks that the shipped defaults ARE the fit (within
// 10 % or 0.02 m of each term): after changing the traffic model, rerun it and copy the
// printed values into the member initializers. It also prints minADE / minFDE (K = 6)
// of cv, map and map with joint modes, and the pairwise overlap probability, which is
// how scene.enabled's default was decided (README.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>

#include "cooperrisk/core/config.hpp"
#include "cooperrisk/prediction/cv_predictor.hpp"
#include "cooperrisk/prediction/map_predictor.hpp"
#include "cooperrisk/sim/scenario.hpp"

namespace cooperrisk::prediction {
namespace {

namespace fs = std::filesystem;

// Every scenario runs with its own seed and with seed + kSecondSeedOffset (far from the
// held-out suite's 9101...9405), each for its duration_s.
constexpr std::uint64_t kSecondSeedOffset = 1000;
constexpr std::int64_t kNsPerS = 1'000'000'000;
constexpr int kHistory = 5;  // 2 s at 2 Hz
constexpr int kGroups = 3;   // vehicle, cyclist, pedestrian
const char* const kGroupNames[kGroups] = {"vehicle", "cyclist", "pedestrian"};

int group_of(msg::ObjectClass c) {
  if (c == msg::ObjectClass::kCyclist) return 1;
  if (c == msg::ObjectClass::kPedestrian) return 2;
  return 0;
}

using Frame = std::map<std::uint32_t, msg::GroundTruthObject>;

std::vector<fs::path> generated_scenarios() {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(COOPERRISK_SCENARIO_DIR)) {
    if (e.path().extension() != ".yaml" || e.path().filename() == "heldout_seeds.yaml") continue;
    if (config::load_file<sim::ScenarioConfig>(e.path()).world == sim::WorldKind::kGenerated)
      out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Along/cross squared errors per step.
struct Errors {
  std::array<double, kFutureSteps> along_sq{};
  std::array<double, kFutureSteps> cross_sq{};
  std::array<double, kFutureSteps> count{};
  void add(int k, double dx, double dy, double heading) {
    const double c = std::cos(heading);
    const double s = std::sin(heading);
    along_sq[k] += (c * dx + s * dy) * (c * dx + s * dy);
    cross_sq[k] += (-s * dx + c * dy) * (-s * dx + c * dy);
    count[k] += 1.0;
  }
  [[nodiscard]] std::array<double, kFutureSteps> rms(bool along) const {
    std::array<double, kFutureSteps> r{};
    for (int k = 0; k < kFutureSteps; ++k) {
      r[k] = count[k] > 0 ? std::sqrt((along ? along_sq[k] : cross_sq[k]) / count[k]) : 0.0;
    }
    return r;
  }
};

struct Displacement {
  double ade_sum = 0.0;
  double fde_sum = 0.0;
  double overlap_sum = 0.0;  // pairwise overlap probability (TOR-like), summed
  double pairs = 0.0;
  double n = 0.0;
};

struct Calibration {
  std::array<Errors, kGroups> cv;
  std::array<Errors, kGroups> map_best;
  Displacement cv_disp, map_disp, joint_disp;
};

msg::TrackedObject track_of(const std::vector<const Frame*>& past, std::uint32_t id,
                            std::int64_t now_ns) {
  const msg::GroundTruthObject& now = past.back()->at(id);
  msg::TrackedObject t;
  t.track_id = id;
  t.object_class = now.object_class;
  t.box = now.box;
  t.vx_mps = now.vx_mps;
  t.vy_mps = now.vy_mps;
  for (int h = 0; h < kHistory; ++h) {
    const msg::GroundTruthObject& g = past[static_cast<std::size_t>(h)]->at(id);
    t.history.push_back({now_ns - (kHistory - 1 - h) * kNsPerS / 2, g.box.x_m, g.box.y_m,
                         g.box.yaw_rad, g.vx_mps, g.vy_mps});
  }
  return t;
}

double ade(const msg::PredictedMode& m, const std::vector<const msg::GroundTruthObject*>& fut) {
  double sum = 0.0;
  for (int k = 0; k < kFutureSteps; ++k) {
    sum += std::hypot(m.steps[k].x_m - fut[k]->box.x_m, m.steps[k].y_m - fut[k]->box.y_m);
  }
  return sum / kFutureSteps;
}

double fde(const msg::PredictedMode& m, const std::vector<const msg::GroundTruthObject*>& fut) {
  return std::hypot(m.steps.back().x_m - fut.back()->box.x_m,
                    m.steps.back().y_m - fut.back()->box.y_m);
}

void add_displacement(
    const msg::PredictionSet& set,
    const std::map<std::uint32_t, std::vector<const msg::GroundTruthObject*>>& fut,
    const std::map<std::uint32_t, msg::Box3>& boxes, Displacement& d) {
  for (const msg::ObjectPrediction& o : set.objects) {
    double best_ade = 1e9;
    double best_fde = 1e9;
    for (const msg::PredictedMode& m : o.modes) {
      best_ade = std::min(best_ade, ade(m, fut.at(o.track_id)));
      best_fde = std::min(best_fde, fde(m, fut.at(o.track_id)));
    }
    d.ade_sum += best_ade;
    d.fde_sum += best_fde;
    d.n += 1.0;
  }
  for (std::size_t i = 0; i < set.objects.size(); ++i) {
    for (std::size_t k = i + 1; k < set.objects.size(); ++k) {
      const auto& a = set.objects[i];
      const auto& b = set.objects[k];
      const msg::Box3& ba = boxes.at(a.track_id);
      const msg::Box3& bb = boxes.at(b.track_id);
      double p = 0.0;
      for (std::size_t j = 0; j < a.modes.size(); ++j) {
        for (std::size_t jj = 0; jj < b.modes.size(); ++jj) {
          if (set.joint_modes && j != jj) continue;
          if (!modes_overlap(a.modes[j], ba.length_m, ba.width_m, b.modes[jj], bb.length_m,
                             bb.width_m))
            continue;
          p += set.joint_modes ? a.modes[j].weight : a.modes[j].weight * b.modes[jj].weight;
        }
      }
      d.overlap_sum += p;
      d.pairs += 1.0;
    }
  }
}

void add_errors(const msg::ObjectPrediction& o, bool best_only,
                const std::vector<const msg::GroundTruthObject*>& fut, Errors& e) {
  const msg::PredictedMode* mode = &o.modes.front();
  if (best_only) {
    for (const msg::PredictedMode& m : o.modes) {
      if (ade(m, fut) < ade(*mode, fut)) mode = &m;
    }
  }
  for (int k = 0; k < kFutureSteps; ++k) {
    const msg::PredictedStep& s = mode->steps[k];
    e.add(k, fut[k]->box.x_m - s.x_m, fut[k]->box.y_m - s.y_m, s.heading_rad);
  }
}

void calibrate_scenario(const sim::ScenarioConfig& scenario, Calibration& cal) {
  std::string error;
  const auto world = sim::make_generated_world(scenario, &error);
  ASSERT_TRUE(world) << error;
  std::vector<Frame> frames;
  for (double t = 0.0; t <= scenario.duration_s + 1e-9; t += kStepPeriodS) {
    world->advance_to(t);
    Frame f;
    for (const msg::GroundTruthObject& o : world->objects()) f[o.object_id] = o;
    frames.push_back(std::move(f));
  }
  CvPredictor cv{CvConfig{}};
  MapConfig marginal;
  marginal.scene.enabled = false;
  MapPredictor map_marginal{marginal};
  MapPredictor map_joint{MapConfig{}};
  for (std::size_t now = kHistory - 1; now + kFutureSteps < frames.size(); ++now) {
    std::vector<const Frame*> past;
    for (std::size_t h = now + 1 - kHistory; h <= now; ++h) past.push_back(&frames[h]);
    std::vector<msg::TrackedObject> tracks;
    std::map<std::uint32_t, std::vector<const msg::GroundTruthObject*>> fut;
    std::map<std::uint32_t, msg::Box3> boxes;
    const auto now_ns = static_cast<std::int64_t>(now) * kNsPerS / 2;
    for (const auto& [id, obj] : frames[now]) {
      std::vector<const msg::GroundTruthObject*> f;
      for (int k = 1; k <= kFutureSteps; ++k) {
        const auto it = frames[now + k].find(id);
        if (it != frames[now + k].end()) f.push_back(&it->second);
      }
      const bool has_past =
          std::all_of(past.begin(), past.end(), [&](const Frame* p) { return p->count(id) > 0; });
      if (f.size() != kFutureSteps || !has_past) continue;
      tracks.push_back(track_of(past, id, now_ns));
      fut[id] = f;
      boxes[id] = obj.box;
    }
    PredictionInput in;
    in.ego_id = "world";
    in.stamp_ns = now_ns;
    in.objects = tracks;
    in.lanes = world->lane_graph();
    const PredictionResult r_cv = cv.predict(in);
    const PredictionResult r_map = map_marginal.predict(in);
    const PredictionResult r_joint = map_joint.predict(in);
    ASSERT_TRUE(r_cv.error.empty() && r_map.error.empty()) << r_cv.error << r_map.error;
    for (std::size_t i = 0; i < tracks.size(); ++i) {
      const int g = group_of(tracks[i].object_class);
      add_errors(r_cv.set.objects[i], false, fut[tracks[i].track_id], cal.cv[g]);
      add_errors(r_map.set.objects[i], true, fut[tracks[i].track_id], cal.map_best[g]);
    }
    add_displacement(r_cv.set, fut, boxes, cal.cv_disp);
    add_displacement(r_map.set, fut, boxes, cal.map_disp);
    add_displacement(r_joint.set, fut, boxes, cal.joint_disp);
  }
}

std::array<double, kFutureSteps> step_times() {
  std::array<double, kFutureSteps> t{};
  for (int k = 0; k < kFutureSteps; ++k) t[k] = (k + 1) * kStepPeriodS;
  return t;
}

MotionUncertainty fit(const Errors& e) {
  const auto t = step_times();
  const auto along = e.rms(true);
  const auto cross = e.rms(false);
  return {fit_sigma_model(t, along), fit_sigma_model(t, cross)};
}

void print(const char* what, const char* group, const Errors& e, const MotionUncertainty& m) {
  std::cout << std::fixed << std::setprecision(2) << what << " " << group << " (n = " << e.count[0]
            << ")\n  rms along:";
  for (double v : e.rms(true)) std::cout << " " << v;
  std::cout << "\n  rms cross:";
  for (double v : e.rms(false)) std::cout << " " << v;
  std::cout << std::setprecision(3) << "\n  fit along {" << m.along.s0_m << ", " << m.along.v_mps
            << ", " << m.along.a_mps2 << "} cross {" << m.cross.s0_m << ", " << m.cross.v_mps
            << ", " << m.cross.a_mps2 << "}\n";
}

void print(const char* what, const Displacement& d) {
  std::cout << std::fixed << std::setprecision(3) << what << ": minADE " << d.ade_sum / d.n
            << " m, minFDE " << d.fde_sum / d.n << " m, overlap probability "
            << std::setprecision(6) << d.overlap_sum / std::max(1.0, d.pairs) << " over "
            << std::setprecision(0) << d.pairs << " pairs\n";
}

void expect_close(const SigmaModel& shipped, const SigmaModel& fitted, const std::string& what) {
  auto close = [](double a, double b) { return std::abs(a - b) <= std::max(0.02, 0.1 * b); };
  EXPECT_TRUE(close(shipped.s0_m, fitted.s0_m) && close(shipped.v_mps, fitted.v_mps) &&
              close(shipped.a_mps2, fitted.a_mps2))
      << what << ": shipped {" << shipped.s0_m << ", " << shipped.v_mps << ", " << shipped.a_mps2
      << "}, fitted {" << fitted.s0_m << ", " << fitted.v_mps << ", " << fitted.a_mps2 << "}";
}

TEST(PredictionCalibration, ShippedSigmaModelsAreTheFitOnTheGeneratedScenarios) {
  Calibration cal;
  const auto files = generated_scenarios();
  ASSERT_GE(files.size(), 4U);
  for (const fs::path& f : files) {
    auto scenario = config::load_file<sim::ScenarioConfig>(f);
    calibrate_scenario(scenario, cal);
    scenario.seed += kSecondSeedOffset;
    calibrate_scenario(scenario, cal);
  }
  const CvConfig cv;
  const MapConfig map;
  const MotionUncertainty* shipped_cv[kGroups] = {&cv.vehicle, &cv.cyclist, &cv.pedestrian};
  const MotionUncertainty* shipped_map[kGroups] = {&map.vehicle_mode, &map.cyclist_mode,
                                                   &map.pedestrian_mode};
  for (int g = 0; g < kGroups; ++g) {
    const MotionUncertainty cv_fit = fit(cal.cv[g]);
    const MotionUncertainty map_fit = fit(cal.map_best[g]);
    print("cv", kGroupNames[g], cal.cv[g], cv_fit);
    print("map best mode", kGroupNames[g], cal.map_best[g], map_fit);
    ASSERT_GT(cal.cv[g].count[0], 50.0) << kGroupNames[g];
    expect_close(shipped_cv[g]->along, cv_fit.along,
                 std::string("cv.") + kGroupNames[g] + " along");
    expect_close(shipped_cv[g]->cross, cv_fit.cross,
                 std::string("cv.") + kGroupNames[g] + " cross");
    expect_close(shipped_map[g]->along, map_fit.along,
                 std::string("map.") + kGroupNames[g] + "_mode along");
    expect_close(shipped_map[g]->cross, map_fit.cross,
                 std::string("map.") + kGroupNames[g] + "_mode cross");
  }
  print("cv", cal.cv_disp);
  print("map (marginal)", cal.map_disp);
  print("map (joint)", cal.joint_disp);
}

}  // namespace
}  // namespace cooperrisk::prediction
