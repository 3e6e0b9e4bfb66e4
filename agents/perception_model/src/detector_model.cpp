#include "cooperrisk/agents/detector_model.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "cooperrisk/core/random.hpp"

namespace cooperrisk::agents {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDegToRad = kPi / 180.0;
// Bounds the Poisson loop; with rate_per_frame <= 100 a frame never gets near it.
constexpr int kMaxFalsePositives = 1000;

// The random primitives (cooperrisk/core/random.hpp): fixed engine outputs per draw,
// documented in detector_model.hpp, reproducible with any standard library.

using random::standard_normal;
using random::stream_seed;
using random::uniform_open;

double logistic(double z) { return 1.0 / (1.0 + std::exp(-z)); }

double wrap_angle(double a) {
  double r = std::remainder(a, 2.0 * kPi);
  if (r <= -kPi) r += 2.0 * kPi;
  return r;
}

// 1/sqrt(n) with n taken as at least 1, so an oracle detection of a pointless object
// gets the one-point error rather than infinity.
double inv_sqrt_points(std::uint32_t points) {
  return 1.0 / std::sqrt(static_cast<double>(std::max<std::uint32_t>(points, 1)));
}

// A size after noise: noise never takes it below min_size_m, nor below the true size
// when that is already smaller; a zero error returns `size` bit-identical.
double noisy_size(double size, double rel_sigma, double normal, double min_size_m) {
  return std::max(size * (1.0 + rel_sigma * normal), std::min(size, min_size_m));
}

std::optional<std::string> check_object(const VisibleObject& o, std::size_t index) {
  struct Field {
    const char* name;
    double value;
    bool is_size;
  };
  const msg::Box3& b = o.box;
  for (const Field& f :
       {Field{"x_m", b.x_m, false}, Field{"y_m", b.y_m, false}, Field{"z_m", b.z_m, false},
        Field{"length_m", b.length_m, true}, Field{"width_m", b.width_m, true},
        Field{"height_m", b.height_m, true}, Field{"yaw_rad", b.yaw_rad, false}}) {
    if (!std::isfinite(f.value) || (f.is_size && f.value < 0.0)) {
      std::ostringstream s;
      s << "detector model: object " << index << ": box." << f.name << " = " << f.value
        << ", expected " << (f.is_size ? "finite and >= 0" : "a finite number")
        << "; object skipped";
      return s.str();
    }
  }
  if (static_cast<std::uint32_t>(o.object_class) >= msg::kObjectClassCount) {
    std::ostringstream s;
    s << "detector model: object " << index
      << ": object_class = " << static_cast<std::uint32_t>(o.object_class) << ", expected 0-"
      << msg::kObjectClassCount - 1 << "; object skipped";
    return s.str();
  }
  return std::nullopt;
}

}  // namespace

double detection_probability(const DetectionProbabilityConfig& c, std::uint32_t points,
                             double range_m, bool occluded) {
  if (points < c.min_points) return 0.0;
  if (c.detect_all) return 1.0;
  if (points == 0) return 0.0;
  const double z =
      c.slope_per_log_points * std::log(static_cast<double>(points) / c.points_at_half) -
      c.range_logit_per_m * range_m - (occluded ? c.occluded_logit : 0.0);
  return c.max_probability * logistic(z);
}

double center_stddev_m(const BoxNoiseConfig& c, std::uint32_t points, double range_m,
                       bool occluded) {
  const double sparse = c.center_sparsity_m * inv_sqrt_points(points);
  const double far = c.center_per_m * range_m;
  const double sigma = std::sqrt(c.center_base_m * c.center_base_m + far * far + sparse * sparse);
  return occluded ? sigma * c.occluded_factor : sigma;
}

double heading_stddev_rad(const BoxNoiseConfig& c, std::uint32_t points, bool occluded) {
  const double sparse = c.heading_sparsity_deg * inv_sqrt_points(points);
  const double sigma = std::hypot(c.heading_base_deg, sparse) * kDegToRad;
  return occluded ? sigma * c.occluded_factor : sigma;
}

double size_rel_stddev(const BoxNoiseConfig& c, std::uint32_t points, bool occluded) {
  const double sigma = std::hypot(c.size_base_rel, c.size_sparsity_rel * inv_sqrt_points(points));
  return occluded ? sigma * c.occluded_factor : sigma;
}

double mean_score(const ModelScoreConfig& c, std::uint32_t points) {
  const double n = static_cast<double>(std::max<std::uint32_t>(points, 1));
  return c.min +
         (c.max - c.min) * logistic(c.slope_per_log_points * std::log(n / c.points_at_half));
}

msg::ObjectClass confused_class(msg::ObjectClass c, double u) {
  using C = msg::ObjectClass;
  const auto pick = [u](C a, C b) { return u < 0.5 ? a : b; };
  switch (c) {
    case C::kCar:
      return C::kTruck;
    case C::kTruck:
      return pick(C::kCar, C::kBus);
    case C::kBus:
      return C::kTruck;
    case C::kPedestrian:
      return C::kCyclist;
    case C::kCyclist:
      return pick(C::kPedestrian, C::kMotorcycle);
    case C::kMotorcycle:
      return C::kCyclist;
    case C::kUnknown:
      break;
  }
  return c;
}

DetectorErrorModel::DetectorErrorModel(const DetectorModelConfig& config)
    : config_(config),
      object_rng_(stream_seed(config.seed, 0)),
      fp_rng_(stream_seed(config.seed, 1)) {
  if (auto error = validate(config_)) throw std::invalid_argument(*error);
}

void DetectorErrorModel::detect(std::span<const VisibleObject> truth, ModelDetections& out,
                                std::string* error) {
  out.detections.clear();
  out.truth_index.clear();
  if (error != nullptr) error->clear();
  ++counters_.frames;
  const BoxNoiseConfig& box = config_.box;

  for (std::size_t i = 0; i < truth.size(); ++i) {
    const VisibleObject& o = truth[i];
    if (auto problem = check_object(o, i)) {
      ++counters_.objects_rejected;
      if (error != nullptr && error->empty()) *error = std::move(*problem);
      continue;
    }
    ++counters_.objects;
    // The 12 draws of the header, all made before any is used.
    std::mt19937_64& rng = object_rng_;
    const double u_detect = uniform_open(rng);
    const double n_x = standard_normal(rng);
    const double n_y = standard_normal(rng);
    const double n_z = standard_normal(rng);
    const double n_yaw = standard_normal(rng);
    const double u_flip = uniform_open(rng);
    const double n_length = standard_normal(rng);
    const double n_width = standard_normal(rng);
    const double n_height = standard_normal(rng);
    const double u_confuse = uniform_open(rng);
    const double u_pick = uniform_open(rng);
    const double n_score = standard_normal(rng);

    const std::uint32_t n = o.points_on_target;
    const double range_m = std::hypot(o.box.x_m, o.box.y_m);
    if (!(u_detect < detection_probability(config_.detection, n, range_m, o.occluded))) {
      ++counters_.objects_missed;
      continue;
    }

    msg::Detection d;
    d.box = o.box;
    const double sigma_xy = center_stddev_m(box, n, range_m, o.occluded);
    d.box.x_m += sigma_xy * n_x;
    d.box.y_m += sigma_xy * n_y;
    d.box.z_m += box.vertical_ratio * sigma_xy * n_z;
    const double dyaw = heading_stddev_rad(box, n, o.occluded) * n_yaw;
    const bool flip = u_flip < box.heading_flip_probability;
    if (dyaw != 0.0 || flip) d.box.yaw_rad = wrap_angle(d.box.yaw_rad + dyaw + (flip ? kPi : 0.0));
    const double sigma_size = size_rel_stddev(box, n, o.occluded);
    d.box.length_m = noisy_size(o.box.length_m, sigma_size, n_length, box.min_size_m);
    d.box.width_m = noisy_size(o.box.width_m, sigma_size, n_width, box.min_size_m);
    d.box.height_m = noisy_size(o.box.height_m, sigma_size, n_height, box.min_size_m);

    d.object_class = o.object_class;
    if (u_confuse < config_.class_confusion_probability) {
      d.object_class = confused_class(o.object_class, u_pick);
      if (d.object_class != o.object_class) ++counters_.class_confusions;
    }
    const ModelScoreConfig& sc = config_.score;
    d.score =
        static_cast<float>(std::clamp(mean_score(sc, n) + sc.noise_stddev * n_score, 0.0, 1.0));

    out.detections.push_back(d);
    out.truth_index.push_back(static_cast<std::int64_t>(i));
    ++counters_.objects_detected;
  }
  add_false_positives(out);
}

std::vector<msg::Detection> DetectorErrorModel::detect(std::span<const VisibleObject> truth) {
  ModelDetections out;
  detect(truth, out);
  return std::move(out.detections);
}

void DetectorErrorModel::add_false_positives(ModelDetections& out) {
  const FalsePositiveConfig& f = config_.false_positives;
  std::mt19937_64& rng = fp_rng_;
  // Knuth: the count is how many uniforms can be multiplied before the product falls
  // to exp(-rate) or below.
  const double limit = std::exp(-f.rate_per_frame);
  int count = 0;
  for (double product = uniform_open(rng); product > limit && count < kMaxFalsePositives;
       product *= uniform_open(rng)) {
    ++count;
  }

  // Sensor above the local ground: p_sensor = R^T (p_ground - (0, 0, h)), R = Ry(pitch) Rx(roll).
  const double cp = std::cos(f.sensor_pitch_deg * kDegToRad);
  const double sp = std::sin(f.sensor_pitch_deg * kDegToRad);
  const double cr = std::cos(f.sensor_roll_deg * kDegToRad);
  const double sr = std::sin(f.sensor_roll_deg * kDegToRad);
  const std::array shapes{std::pair{msg::ObjectClass::kCar, &f.car},
                          std::pair{msg::ObjectClass::kPedestrian, &f.pedestrian},
                          std::pair{msg::ObjectClass::kCyclist, &f.cyclist}};
  const double total_weight = f.car.weight + f.pedestrian.weight + f.cyclist.weight;

  for (int k = 0; k < count; ++k) {
    const double u_shape = uniform_open(rng);
    const double u_range = uniform_open(rng);
    const double u_azimuth = uniform_open(rng);
    const double u_yaw = uniform_open(rng);
    const double n_length = standard_normal(rng);
    const double n_width = standard_normal(rng);
    const double n_height = standard_normal(rng);
    const double n_score = standard_normal(rng);

    std::size_t s = 0;
    for (double cumulative = shapes[0].second->weight;
         s + 1 < shapes.size() && u_shape * total_weight >= cumulative;
         cumulative += shapes[s].second->weight) {
      ++s;
    }
    const FalsePositiveShape& shape = *shapes[s].second;
    msg::Detection d;
    d.object_class = shapes[s].first;
    d.box.length_m =
        noisy_size(shape.length_m, f.size_rel_stddev, n_length, config_.box.min_size_m);
    d.box.width_m = noisy_size(shape.width_m, f.size_rel_stddev, n_width, config_.box.min_size_m);
    d.box.height_m =
        noisy_size(shape.height_m, f.size_rel_stddev, n_height, config_.box.min_size_m);

    const double r0 = f.min_range_m;
    const double r1 = f.max_range_m;
    const double range_m = std::sqrt(r0 * r0 + u_range * (r1 * r1 - r0 * r0));  // area-uniform
    const double azimuth = 2.0 * kPi * u_azimuth;
    const double gx = range_m * std::cos(azimuth);
    const double gy = range_m * std::sin(azimuth);
    const double gz = 0.5 * d.box.height_m - f.sensor_height_m;
    const double wx = cp * gx - sp * gz;  // Ry^T
    const double wz = sp * gx + cp * gz;
    d.box.x_m = wx;
    d.box.y_m = cr * gy + sr * wz;  // Rx^T
    d.box.z_m = -sr * gy + cr * wz;
    // An upright box keeps its ground yaw; for a tilted sensor that is the same
    // small-angle approximation the caller makes for the true boxes.
    d.box.yaw_rad = kPi * (2.0 * u_yaw - 1.0);
    d.score = static_cast<float>(std::clamp(f.score_mean + f.score_stddev * n_score, 0.0, 1.0));

    out.detections.push_back(d);
    out.truth_index.push_back(-1);
    ++counters_.false_positives;
  }
}

}  // namespace cooperrisk::agents
