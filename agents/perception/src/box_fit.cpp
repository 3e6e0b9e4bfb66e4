#include "cooperrisk/agents/box_fit.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>

namespace cooperrisk::agents {
namespace {

using geometry::Vec2;
constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kQuarterTurn = std::numbers::pi / 2.0;

struct Extents {
  double min_u = std::numeric_limits<double>::infinity();
  double max_u = -std::numeric_limits<double>::infinity();
  double min_v = std::numeric_limits<double>::infinity();
  double max_v = -std::numeric_limits<double>::infinity();
};

Extents extents_at(std::span<const Vec2> points, double c, double s) {
  Extents e;
  for (const Vec2& p : points) {
    const double u = c * p.x + s * p.y;
    const double v = -s * p.x + c * p.y;
    e.min_u = std::min(e.min_u, u);
    e.max_u = std::max(e.max_u, u);
    e.min_v = std::min(e.min_v, v);
    e.max_v = std::max(e.max_v, v);
  }
  return e;
}

// Higher is better for both criteria.
double criterion_value(std::span<const Vec2> points, double heading, const BoxFitConfig& config) {
  const double c = std::cos(heading);
  const double s = std::sin(heading);
  const Extents e = extents_at(points, c, s);
  if (config.criterion == FitCriterion::kArea) {
    return -(e.max_u - e.min_u) * (e.max_v - e.min_v);
  }
  double sum = 0.0;
  for (const Vec2& p : points) {
    const double u = c * p.x + s * p.y;
    const double v = -s * p.x + c * p.y;
    const double du = std::min(u - e.min_u, e.max_u - u);
    const double dv = std::min(v - e.min_v, e.max_v - v);
    sum += 1.0 / std::max(std::min(du, dv), config.closeness_floor_m);
  }
  return sum;
}

double wrap_quarter(double heading) {
  const double h = std::fmod(heading, kQuarterTurn);
  return h < 0.0 ? h + kQuarterTurn : h;
}

double wrap_half(double heading) {
  // Into (-pi/2, pi/2].
  double h = std::remainder(heading, std::numbers::pi);
  if (h <= -kQuarterTurn) h += std::numbers::pi;
  return h;
}

// [lo, hi] grown to `target` on the side away from the sensor coordinate s.
std::pair<double, double> extend(double lo, double hi, double s, double target) {
  if (hi - lo >= target) return {lo, hi};
  if (s <= lo) return {lo, lo + target};
  if (s >= hi) return {hi - target, hi};
  const double mid = 0.5 * (lo + hi);
  return {mid - 0.5 * target, mid + 0.5 * target};
}

}  // namespace

RectangleFit fit_rectangle(std::span<const Vec2> points, const BoxFitConfig& config) {
  if (points.empty()) return {};
  // Centre the points first: the criterion sums many small distances, and world or
  // ground coordinates are tens of metres.
  Vec2 mean;
  for (const Vec2& p : points) {
    mean.x += p.x;
    mean.y += p.y;
  }
  mean.x /= static_cast<double>(points.size());
  mean.y /= static_cast<double>(points.size());
  const std::size_t limit = std::max<std::size_t>(config.max_fit_points, 1);
  const std::size_t stride = (points.size() + limit - 1) / limit;
  std::vector<Vec2> centred;
  centred.reserve(points.size() / stride + 1);
  for (std::size_t i = 0; i < points.size(); i += stride) {
    centred.push_back({points[i].x - mean.x, points[i].y - mean.y});
  }

  const double coarse = config.coarse_step_deg * kDegToRad;
  const double fine = config.fine_step_deg * kDegToRad;
  double best_heading = 0.0;
  double best_value = -std::numeric_limits<double>::infinity();
  const auto consider = [&](double heading) {
    const double value = criterion_value(centred, heading, config);
    if (value > best_value) {
      best_value = value;
      best_heading = heading;
    }
  };
  const int coarse_steps = static_cast<int>(std::ceil(kQuarterTurn / coarse - 1e-9));
  for (int k = 0; k < coarse_steps; ++k) consider(k * coarse);
  const double centre = best_heading;
  const int fine_steps = static_cast<int>(std::floor(coarse / fine + 1e-9));
  for (int k = -fine_steps; k <= fine_steps; ++k) {
    if (k != 0) consider(wrap_quarter(centre + k * fine));
  }

  RectangleFit fit;
  fit.heading_rad = wrap_quarter(best_heading);
  const double c = std::cos(fit.heading_rad);
  const double s = std::sin(fit.heading_rad);
  Extents e;
  for (const Vec2& p : points) {
    const double u = c * (p.x - mean.x) + s * (p.y - mean.y);
    const double v = -s * (p.x - mean.x) + c * (p.y - mean.y);
    e.min_u = std::min(e.min_u, u);
    e.max_u = std::max(e.max_u, u);
    e.min_v = std::min(e.min_v, v);
    e.max_v = std::max(e.max_v, v);
  }
  const double mean_u = c * mean.x + s * mean.y;
  const double mean_v = -s * mean.x + c * mean.y;
  fit.min_u = e.min_u + mean_u;
  fit.max_u = e.max_u + mean_u;
  fit.min_v = e.min_v + mean_v;
  fit.max_v = e.max_v + mean_v;
  return fit;
}

std::optional<msg::ObjectClass> classify_by_size(double length, double width, double height,
                                                 const ClassifierConfig& c) {
  // Written so that NaN is rejected.
  if (!(height >= c.min_height_m && height <= c.max_height_m && length <= c.max_length_m &&
        width <= c.max_width_m)) {
    return std::nullopt;
  }
  if (height >= c.large_vehicle_min_height_m) {
    return length >= c.bus_min_length_m ? msg::ObjectClass::kBus : msg::ObjectClass::kTruck;
  }
  if (length <= c.pedestrian_max_length_m) return msg::ObjectClass::kPedestrian;
  if (length <= c.cyclist_max_length_m && width <= c.cyclist_max_width_m &&
      height >= c.cyclist_min_height_m) {
    return msg::ObjectClass::kCyclist;
  }
  if (length <= c.car_max_length_m && width <= c.car_max_width_m) return msg::ObjectClass::kCar;
  return msg::ObjectClass::kUnknown;
}

ClassSize typical_size(msg::ObjectClass object_class, const ClassifierConfig& c) {
  switch (object_class) {
    case msg::ObjectClass::kCar:
      return c.car;
    case msg::ObjectClass::kTruck:
      return c.truck;
    case msg::ObjectClass::kBus:
      return c.bus;
    case msg::ObjectClass::kCyclist:
    case msg::ObjectClass::kMotorcycle:
      return c.cyclist;
    case msg::ObjectClass::kPedestrian:
      return c.pedestrian;
    case msg::ObjectClass::kUnknown:
      break;
  }
  return {};
}

CompletedFootprint complete_footprint(const RectangleFit& fit, msg::ObjectClass object_class,
                                      const Vec2& sensor_xy, const ClassifierConfig& config) {
  const ClassSize typical = typical_size(object_class, config);
  const double eu = fit.extent_u();
  const double ev = fit.extent_v();
  const double c = std::cos(fit.heading_rad);
  const double s = std::sin(fit.heading_rad);
  const double sensor_u = c * sensor_xy.x + s * sensor_xy.y;
  const double sensor_v = -s * sensor_xy.x + c * sensor_xy.y;
  // A side longer than a typical width + margin is (part of) the length. When neither
  // is, only a front or rear face and a short piece of side were seen: the face is the
  // one across the line of sight, so the length runs along it (away from the sensor).
  bool length_along_u = eu >= ev;
  if (typical.length_m > 0.0 && std::max(eu, ev) <= typical.width_m + config.width_axis_margin_m) {
    const double ray_u = 0.5 * (fit.min_u + fit.max_u) - sensor_u;
    const double ray_v = 0.5 * (fit.min_v + fit.max_v) - sensor_v;
    length_along_u = std::abs(ray_u) >= std::abs(ray_v);
  }
  const double target_u = length_along_u ? typical.length_m : typical.width_m;
  const double target_v = length_along_u ? typical.width_m : typical.length_m;
  const auto [u0, u1] = extend(fit.min_u, fit.max_u, sensor_u, target_u);
  const auto [v0, v1] = extend(fit.min_v, fit.max_v, sensor_v, target_v);

  CompletedFootprint out;
  const double mu = 0.5 * (u0 + u1);
  const double mv = 0.5 * (v0 + v1);
  out.box.x_m = c * mu - s * mv;
  out.box.y_m = s * mu + c * mv;
  out.box.length_m = length_along_u ? u1 - u0 : v1 - v0;
  out.box.width_m = length_along_u ? v1 - v0 : u1 - u0;
  out.box.yaw_rad = wrap_half(length_along_u ? fit.heading_rad : fit.heading_rad + kQuarterTurn);
  const double completed = (u1 - u0) + (v1 - v0);
  out.completeness = completed > 0.0 ? std::clamp((eu + ev) / completed, 0.0, 1.0) : 1.0;
  return out;
}

}  // namespace cooperrisk::agents
