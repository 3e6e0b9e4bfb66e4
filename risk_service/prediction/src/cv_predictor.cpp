#include "cooperrisk/prediction/cv_predictor.hpp"

#include <cmath>
#include <sstream>

#include "cooperrisk/prediction/input_check.hpp"
#include "forecast.hpp"

namespace cooperrisk::prediction {
namespace {

std::string problem(const std::string& key, double value, const char* expected) {
  std::ostringstream s;
  s << key << " = " << value << ", expected " << expected;
  return s.str();
}

bool non_negative(double v) { return v >= 0.0 && std::isfinite(v); }

}  // namespace

std::optional<std::string> validate(const MotionUncertainty& m, const std::string& key) {
  const std::pair<const char*, double> fields[] = {
      {"along_s0_m", m.along.s0_m},     {"along_v_mps", m.along.v_mps},
      {"along_a_mps2", m.along.a_mps2}, {"cross_s0_m", m.cross.s0_m},
      {"cross_v_mps", m.cross.v_mps},   {"cross_a_mps2", m.cross.a_mps2}};
  for (const auto& [name, value] : fields) {
    if (!non_negative(value)) return problem(key + "." + name, value, "finite and >= 0");
  }
  return std::nullopt;
}

std::optional<std::string> validate(const CvConfig& c) {
  if (!non_negative(c.min_speed_for_heading_mps)) {
    return problem("cv.min_speed_for_heading_mps", c.min_speed_for_heading_mps, "finite and >= 0");
  }
  if (auto e = validate(c.vehicle, "cv.vehicle")) return e;
  if (auto e = validate(c.cyclist, "cv.cyclist")) return e;
  return validate(c.pedestrian, "cv.pedestrian");
}

const MotionUncertainty& uncertainty_for(const CvConfig& config, msg::ObjectClass object_class) {
  switch (detail::class_group(object_class)) {
    case detail::ClassGroup::kPedestrian:
      return config.pedestrian;
    case detail::ClassGroup::kCyclist:
      return config.cyclist;
    case detail::ClassGroup::kVehicle:
      break;
  }
  return config.vehicle;
}

msg::PredictedMode constant_velocity_mode(const msg::TrackedObject& o, const CvConfig& config,
                                          double weight) {
  const double heading = detail::motion_heading(o, config.min_speed_for_heading_mps);
  const double speed = std::hypot(o.vx_mps, o.vy_mps);
  const MotionUncertainty& model = uncertainty_for(config, o.object_class);
  msg::PredictedMode mode;
  mode.weight = weight;
  for (int k = 0; k < kFutureSteps; ++k) {
    const double t = detail::step_time_s(k);
    const PlanarSigma sigma = step_sigma(model, t, heading, o.covariance);
    mode.steps.push_back({t, o.box.x_m + o.vx_mps * t, o.box.y_m + o.vy_mps * t, sigma.sigma_x_m,
                          sigma.sigma_y_m, sigma.rho, heading, speed});
  }
  return mode;
}

PredictionResult CvPredictor::predict(const PredictionInput& input) {
  PredictionResult result;
  result.set.ego_id = input.ego_id;
  result.set.stamp_ns = input.stamp_ns;
  result.set.predictor = std::string(name());
  for (const msg::TrackedObject& o : input.objects) {
    if (auto problem = check_object(o)) {
      append_error(result.error, *problem);
      continue;
    }
    result.set.objects.push_back(
        {o.track_id, o.object_class, {constant_velocity_mode(o, config_, 1.0)}});
  }
  return result;
}

}  // namespace cooperrisk::prediction
