#include "detector_calibration.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "cooperrisk/agents/point_cloud_adapters.hpp"
#include "cooperrisk/core/config.hpp"
#include "cooperrisk/geometry/bev_iou.hpp"
#include "cooperrisk/sim/lidar_visibility.hpp"
#include "cooperrisk/sim/scenario.hpp"
#include "perception_test_world.hpp"

namespace cooperrisk::agents::calibration {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;
constexpr double kRadToDeg = 180.0 / kPi;

double wrap(double a) {
  double r = std::remainder(a, 2.0 * kPi);
  if (r <= -kPi) r += 2.0 * kPi;
  return r;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

// One scan of one agent: records it and its matches.
void record_scan(const LidarDetector& detector, const fs::path& path, double t,
                 const sim::AgentState& agent, std::size_t agent_index,
                 const sim::LidarScene& scene, const std::vector<msg::GroundTruthObject>& objects,
                 const std::vector<msg::Box3>& parked, bool with_no_map, CalibrationData& data) {
  const test::AgentSensor sensor = test::sensor_for(agent, 100 + agent_index);
  const sim::LidarScan scan = test::scan_of(scene, sensor);
  std::vector<sim::ParticipantVisibility> visibility;
  sim::participant_visibility(scene, sensor.world_from_sensor(), sensor.lidar, visibility,
                              sensor.ignore_id);

  ScanRecord rec;
  rec.scenario = path.stem().string();
  rec.time_s = t;
  rec.roadside = sensor.roadside;
  rec.world_from_sensor = sensor.world_from_sensor_geometry();
  rec.sensor_x_m = rec.world_from_sensor.translation.x;
  rec.sensor_y_m = rec.world_from_sensor.translation.y;
  const auto start = std::chrono::steady_clock::now();
  const DetectionResult result = detector.detect(to_point_cloud(scan), sensor.sensor_in_ground(),
                                                 test::static_regions(scene, sensor));
  rec.detect_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (!result.ok()) throw std::runtime_error("PCL detector: " + result.error);
  if (with_no_map) {
    const DetectionResult no_map = detector.detect(to_point_cloud(scan), sensor.sensor_in_ground());
    if (!no_map.ok()) throw std::runtime_error("PCL detector: " + no_map.error);
    for (msg::Detection d : no_map.detections) {
      d.box = geometry::box_to_parent(d.box, rec.world_from_sensor);
      rec.pcl_no_map_world.push_back(d);
    }
  }
  std::vector<msg::Box3> det_world;
  for (msg::Detection d : result.detections) {
    d.box = geometry::box_to_parent(d.box, rec.world_from_sensor);
    det_world.push_back(d.box);
    rec.pcl_world.push_back(d);
  }

  // Every object but the CAV itself takes part in the matching; records are kept for
  // those within range.
  std::vector<msg::Box3> truth_world;
  std::vector<std::size_t> object_of;
  for (std::size_t k = 0; k < objects.size(); ++k) {
    if (!sensor.roadside && objects[k].object_id == agent.object_id) continue;
    truth_world.push_back(objects[k].box);
    object_of.push_back(k);
  }
  const std::vector<std::int64_t> to_truth = match(det_world, truth_world);
  std::vector<std::int64_t> detection_of(truth_world.size(), -1);
  for (std::size_t i = 0; i < to_truth.size(); ++i) {
    if (to_truth[i] >= 0) detection_of[static_cast<std::size_t>(to_truth[i])] =
        static_cast<std::int64_t>(i);
  }
  for (std::size_t j = 0; j < truth_world.size(); ++j) {
    const std::size_t k = object_of[j];
    const msg::GroundTruthObject& o = objects[k];
    const msg::Box3 box = geometry::box_to_child(o.box, rec.world_from_sensor);
    const double range = std::hypot(box.x_m, box.y_m);
    if (range > kTruthRangeM) continue;
    const std::uint32_t points = scan.participant_points[k];
    const bool occluded = visibility[k].occluded();
    rec.truth.push_back({o.object_class, box, points, occluded});
    rec.truth_world.push_back(o.box);

    TruthRecord t_rec;
    t_rec.roadside = sensor.roadside;
    t_rec.object_class = o.object_class;
    t_rec.points = points;
    t_rec.range_m = range;
    t_rec.occluded = occluded;
    t_rec.length_m = o.box.length_m;
    t_rec.width_m = o.box.width_m;
    if (detection_of[j] >= 0) {
      const msg::Detection& d = result.detections[static_cast<std::size_t>(detection_of[j])];
      t_rec.detected = true;
      t_rec.ex = d.box.x_m - box.x_m;
      t_rec.ey = d.box.y_m - box.y_m;
      t_rec.ez = d.box.z_m - box.z_m;
      t_rec.dyaw_rad = wrap(d.box.yaw_rad - box.yaw_rad);
      t_rec.rel_length = d.box.length_m / box.length_m - 1.0;
      t_rec.rel_width = d.box.width_m / box.width_m - 1.0;
      t_rec.rel_height = d.box.height_m / box.height_m - 1.0;
      t_rec.class_differs = d.object_class != o.object_class;
      t_rec.score = d.score;
      t_rec.iou = geometry::bev_iou(det_world[static_cast<std::size_t>(detection_of[j])], o.box);
    }
    data.truth.push_back(t_rec);
  }

  for (const msg::Box3& p : parked) {
    if (std::hypot(p.x_m - rec.sensor_x_m, p.y_m - rec.sensor_y_m) <= kTruthRangeM + 10.0) {
      rec.parked_world.push_back(p);
    }
  }
  // Unmatched detections on a parked car are "don't care"; the rest are false positives.
  std::vector<msg::Box3> unmatched;
  std::vector<std::size_t> unmatched_index;
  for (std::size_t i = 0; i < to_truth.size(); ++i) {
    if (to_truth[i] < 0) {
      unmatched.push_back(det_world[i]);
      unmatched_index.push_back(i);
    }
  }
  const std::vector<std::int64_t> on_parked = match(unmatched, rec.parked_world);
  for (std::size_t u = 0; u < unmatched.size(); ++u) {
    if (on_parked[u] >= 0) continue;
    const msg::Detection& d = result.detections[unmatched_index[u]];
    data.false_positives.push_back({sensor.roadside, std::hypot(d.box.x_m, d.box.y_m),
                                    d.object_class, d.score, d.box.length_m, d.box.width_m,
                                    d.box.height_m});
  }
  data.scans.push_back(std::move(rec));
}

}  // namespace

std::vector<fs::path> generated_scenarios(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".yaml") continue;
    try {
      if (config::load_file<sim::ScenarioConfig>(e.path()).world == sim::WorldKind::kGenerated) {
        out.push_back(e.path());
      }
    } catch (const config::ConfigError&) {
      // Not a scenario (e.g. the held-out seed suite).
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::int64_t> match(const std::vector<msg::Box3>& detections,
                                const std::vector<msg::Box3>& truth) {
  struct Pair {
    double iou;
    double distance;
    std::size_t det;
    std::size_t gt;
  };
  std::vector<Pair> pairs;
  for (std::size_t i = 0; i < detections.size(); ++i) {
    for (std::size_t j = 0; j < truth.size(); ++j) {
      const double distance = std::hypot(detections[i].x_m - truth[j].x_m,
                                         detections[i].y_m - truth[j].y_m);
      // Boxes farther apart than their half diagonals cannot overlap.
      const double reach = 0.5 * (std::hypot(detections[i].length_m, detections[i].width_m) +
                                  std::hypot(truth[j].length_m, truth[j].width_m));
      if (distance > std::max(reach, kMatchDistanceM)) continue;
      const double iou = geometry::bev_iou(detections[i], truth[j]);
      if (iou >= kMatchIou || distance <= kMatchDistanceM) pairs.push_back({iou, distance, i, j});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) {
    return std::tie(b.iou, a.distance, a.det, a.gt) < std::tie(a.iou, b.distance, b.det, b.gt);
  });
  std::vector<std::int64_t> out(detections.size(), -1);
  std::vector<bool> taken(truth.size(), false);
  for (const Pair& p : pairs) {
    if (out[p.det] >= 0 || taken[p.gt]) continue;
    out[p.det] = static_cast<std::int64_t>(p.gt);
    taken[p.gt] = true;
  }
  return out;
}

CalibrationData collect(const std::vector<fs::path>& scenarios, const std::vector<double>& times_s,
                        const LidarDetectorConfig& pcl, bool with_no_map) {
  const LidarDetector detector(pcl);
  CalibrationData data;
  for (const fs::path& path : scenarios) {
    const auto scenario = config::load_file<sim::ScenarioConfig>(path);
    std::string error;
    auto world = sim::make_generated_world(scenario, &error);
    if (world == nullptr) throw std::runtime_error(path.string() + ": " + error);
    for (const double t : times_s) {
      world->advance_to(t);
      const sim::LidarScene scene = test::scene_of(*world);
      const auto objects = world->objects();
      std::vector<msg::Box3> parked;
      for (const map::Occluder& o : scene.occluders) {
        if (test::is_parked_car(o)) parked.push_back(test::parked_car_box(o));
      }
      const auto agents = world->agents();
      for (std::size_t a = 0; a < agents.size(); ++a) {
        record_scan(detector, path, t, agents[a], a, scene, objects, parked, with_no_map, data);
      }
    }
  }
  return data;
}

std::vector<fit::DetectionSample> detection_samples(const CalibrationData& data, bool roadside) {
  std::vector<fit::DetectionSample> out;
  for (const TruthRecord& t : data.truth) {
    if (t.roadside == roadside) out.push_back({t.points, t.range_m, t.occluded, t.detected});
  }
  return out;
}

KindFit fit_kind(const CalibrationData& data, bool roadside, std::uint32_t min_points) {
  KindFit f;
  for (const ScanRecord& s : data.scans) f.frames += s.roadside == roadside ? 1U : 0U;
  const auto samples = detection_samples(data, roadside);
  fit::DetectionFitOptions options;
  options.min_points = min_points;
  f.detection = fit::fit_detection(samples, options);

  std::vector<fit::ErrorSample> center, heading, size;
  std::size_t below_core = 0;
  std::vector<fit::ScoreSample> scores;
  std::size_t flips = 0;
  std::size_t confusions = 0;
  for (const TruthRecord& t : data.truth) {
    if (t.roadside != roadside || !t.detected) continue;
    ++f.matches;
    if (t.points < min_points) ++f.matches_below_min_points;
    const double e2 = 0.5 * (t.ex * t.ex + t.ey * t.ey);
    if (t.iou < kCoreIou) {
      ++below_core;
      confusions += t.class_differs ? 1U : 0U;
      scores.push_back({t.points, t.score});
      continue;
    }
    center.push_back({t.points, t.range_m, t.occluded, e2});
    size.push_back({t.points, t.range_m, t.occluded,
                    (t.rel_length * t.rel_length + t.rel_width * t.rel_width +
                     t.rel_height * t.rel_height) /
                        3.0});
    // Heading: elongated objects only (a square footprint has no heading to fit).
    if (t.length_m >= 1.5 * t.width_m) {
      const bool flip = std::abs(t.dyaw_rad) > 0.5 * kPi;
      flips += flip ? 1U : 0U;
      const double residual_deg = (flip ? wrap(t.dyaw_rad - kPi) : t.dyaw_rad) * kRadToDeg;
      heading.push_back({t.points, t.range_m, t.occluded, residual_deg * residual_deg});
    }
    confusions += t.class_differs ? 1U : 0U;
    scores.push_back({t.points, t.score});
  }
  f.center = fit::fit_quadrature(center, true);
  f.heading = fit::fit_quadrature(heading, false);
  f.size = fit::fit_quadrature(size, false);
  f.heading_samples = heading.size();
  f.flip_rate = heading.empty() ? 0.0 : static_cast<double>(flips) / heading.size();
  f.class_confusion = f.matches == 0 ? 0.0 : static_cast<double>(confusions) / f.matches;
  f.score = fit::fit_score(scores);
  f.share_below_core = f.matches == 0 ? 0.0 : static_cast<double>(below_core) / f.matches;
  double ez2 = 0.0;
  double predicted = 0.0;
  // z over the core (unoccluded) against the x/y prediction.
  for (const TruthRecord& t : data.truth) {
    if (t.roadside != roadside || !t.detected || t.occluded || t.iou < kCoreIou) continue;
    ez2 += t.ez * t.ez;
    predicted += fit::quadrature_variance(f.center, t.points, t.range_m, false);
  }
  f.vertical_ratio = predicted > 0.0 ? std::sqrt(ez2 / predicted) : 0.0;

  // False positives.
  std::vector<double> ranges;
  struct ShapeStats {
    double count = 0.0;
    double l = 0.0, w = 0.0, h = 0.0, l2 = 0.0, w2 = 0.0, h2 = 0.0;
  };
  ShapeStats car, pedestrian, cyclist;
  double score_sum = 0.0;
  double score_sq = 0.0;
  for (const FalsePositiveRecord& p : data.false_positives) {
    if (p.roadside != roadside) continue;
    ++f.fp_count;
    ranges.push_back(p.range_m);
    score_sum += p.score;
    score_sq += p.score * p.score;
    ShapeStats& s = p.object_class == msg::ObjectClass::kPedestrian ? pedestrian
                    : p.object_class == msg::ObjectClass::kCyclist  ? cyclist
                                                                    : car;
    s.count += 1.0;
    s.l += p.length_m;
    s.w += p.width_m;
    s.h += p.height_m;
    s.l2 += p.length_m * p.length_m;
    s.w2 += p.width_m * p.width_m;
    s.h2 += p.height_m * p.height_m;
  }
  FalsePositiveConfig& fp = f.false_positives;
  const double frames = static_cast<double>(std::max<std::size_t>(f.frames, 1));
  f.fp_rate = static_cast<double>(f.fp_count) / frames;
  f.fp_rate_se = std::sqrt(static_cast<double>(f.fp_count)) / frames;
  fp.rate_per_frame = f.fp_rate;
  if (f.fp_count > 0) {
    fp.min_range_m = quantile(ranges, 0.05);
    fp.max_range_m = std::max(quantile(ranges, 0.95), fp.min_range_m + 1.0);
    const double n = static_cast<double>(f.fp_count);
    fp.score_mean = score_sum / n;
    fp.score_stddev = std::sqrt(std::max(0.0, score_sq / n - fp.score_mean * fp.score_mean));
    double rel_var = 0.0;
    double rel_count = 0.0;
    const auto shape = [&](const ShapeStats& s, FalsePositiveShape& out) {
      out.weight = s.count / n;
      if (s.count < 1.0) return;
      out.length_m = s.l / s.count;
      out.width_m = s.w / s.count;
      out.height_m = s.h / s.count;
      for (const auto& [sum, sq, mean] : {std::tuple{s.l, s.l2, out.length_m},
                                          std::tuple{s.w, s.w2, out.width_m},
                                          std::tuple{s.h, s.h2, out.height_m}}) {
        const double var = std::max(0.0, sq / s.count - (sum / s.count) * (sum / s.count));
        rel_var += s.count * var / (mean * mean);
        rel_count += s.count;
      }
    };
    shape(car, fp.car);
    shape(pedestrian, fp.pedestrian);
    shape(cyclist, fp.cyclist);
    fp.size_rel_stddev = rel_count > 0.0 ? std::sqrt(rel_var / rel_count) : fp.size_rel_stddev;
  }
  return f;
}

double model_share_below_core(const DetectorModelConfig& config, const CalibrationData& data,
                              bool roadside) {
  DetectorErrorModel model(config);
  ModelDetections out;
  double below = 0.0;
  double total = 0.0;
  for (const ScanRecord& s : data.scans) {
    if (s.roadside != roadside) continue;
    model.detect(s.truth, out);
    for (std::size_t i = 0; i < out.detections.size(); ++i) {
      if (out.truth_index[i] < 0) continue;
      const auto k = static_cast<std::size_t>(out.truth_index[i]);
      total += 1.0;
      below += geometry::bev_iou(out.detections[i].box, s.truth[k].box) < kCoreIou ? 1.0 : 0.0;
    }
  }
  return total > 0.0 ? below / total : 0.0;
}

DetectorModelConfig apply(const KindFit& f, DetectorModelConfig c) {
  const DetectionProbabilityConfig& d = f.detection.config;
  c.detection.min_points = d.min_points;
  c.detection.points_at_half = d.points_at_half;
  c.detection.slope_per_log_points = d.slope_per_log_points;
  c.detection.range_logit_per_m = d.range_logit_per_m;
  c.detection.occluded_logit = d.occluded_logit;
  c.detection.max_probability = d.max_probability;
  c.box.center_base_m = f.center.base;
  c.box.center_per_m = f.center.per_m;
  c.box.center_sparsity_m = f.center.sparsity;
  c.box.occluded_factor = f.center.occluded_factor;
  c.box.vertical_ratio = f.vertical_ratio;
  c.box.heading_base_deg = f.heading.base;
  c.box.heading_sparsity_deg = f.heading.sparsity;
  c.box.heading_flip_probability = f.flip_rate;
  c.box.size_base_rel = f.size.base;
  c.box.size_sparsity_rel = f.size.sparsity;
  c.class_confusion_probability = f.class_confusion;
  c.score = f.score;
  const FalsePositiveConfig& fp = f.false_positives;
  c.false_positives.rate_per_frame = fp.rate_per_frame;
  c.false_positives.min_range_m = fp.min_range_m;
  c.false_positives.max_range_m = fp.max_range_m;
  c.false_positives.car = fp.car;
  c.false_positives.pedestrian = fp.pedestrian;
  c.false_positives.cyclist = fp.cyclist;
  c.false_positives.size_rel_stddev = fp.size_rel_stddev;
  c.false_positives.score_mean = fp.score_mean;
  c.false_positives.score_stddev = fp.score_stddev;
  return c;
}

DetectorModelConfig apply(const KindFit& f, DetectorModelConfig base, const CalibrationData& data,
                          bool roadside) {
  DetectorModelConfig c = apply(f, std::move(base));
  const double target = f.share_below_core;
  if (model_share_below_core(c, data, roadside) <= target) return c;
  const BoxNoiseConfig fitted = c.box;
  const auto scaled = [&](double k) {
    BoxNoiseConfig b = fitted;
    for (double* v : {&b.center_base_m, &b.center_per_m, &b.center_sparsity_m, &b.heading_base_deg,
                      &b.heading_sparsity_deg, &b.size_base_rel, &b.size_sparsity_rel}) {
      *v *= k;
    }
    return b;
  };
  double lo = 0.0;
  double hi = 1.0;
  for (int i = 0; i < 14; ++i) {
    const double mid = 0.5 * (lo + hi);
    c.box = scaled(mid);
    (model_share_below_core(c, data, roadside) > target ? hi : lo) = mid;
  }
  const double k = 0.5 * (lo + hi);
  c.box = scaled(k);
  // Keep the measured z error: vertical_ratio multiplies the (scaled) x/y sigma.
  c.box.vertical_ratio = fitted.vertical_ratio / k;
  return c;
}

eval::ApFrame ap_frame(const ScanRecord& scan, const std::vector<msg::Detection>& detections_world,
                       GroundTruthSet set) {
  const auto in_range = [&](const msg::Box3& b) {
    return std::hypot(b.x_m - scan.sensor_x_m, b.y_m - scan.sensor_y_m) <= kEvalRangeM;
  };
  const auto is_vehicle = [](msg::ObjectClass c) {
    return c == msg::ObjectClass::kCar || c == msg::ObjectClass::kTruck ||
           c == msg::ObjectClass::kBus;
  };
  eval::ApFrame frame;
  for (const msg::Detection& d : detections_world) {
    if (!in_range(d.box)) continue;
    if (set == GroundTruthSet::kVehicles && !is_vehicle(d.object_class) &&
        d.object_class != msg::ObjectClass::kUnknown) {
      continue;
    }
    frame.detections.push_back(d);
  }
  for (std::size_t k = 0; k < scan.truth.size(); ++k) {
    const msg::Box3& b = scan.truth_world[k];
    if (!in_range(b)) continue;
    const bool seen = scan.truth[k].points_on_target >= kEvalMinPoints;
    switch (set) {
      case GroundTruthSet::kWithPoints:
        (seen ? frame.ground_truth : frame.ignored).push_back(b);
        break;
      case GroundTruthSet::kAllInRange:
        frame.ground_truth.push_back(b);
        break;
      case GroundTruthSet::kVehicles:
        (seen && is_vehicle(scan.truth[k].object_class) ? frame.ground_truth : frame.ignored)
            .push_back(b);
        break;
    }
  }
  for (const msg::Box3& p : scan.parked_world) {
    if (in_range(p)) frame.ignored.push_back(p);
  }
  return frame;
}

std::vector<msg::Detection> model_detections(DetectorErrorModel& model, const ScanRecord& scan) {
  ModelDetections out;
  model.detect(scan.truth, out);
  for (msg::Detection& d : out.detections) {
    d.box = geometry::box_to_parent(d.box, scan.world_from_sensor);
  }
  return std::move(out.detections);
}

}  // namespace cooperrisk::agents::calibration
