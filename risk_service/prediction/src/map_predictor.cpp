#include "cooperrisk/prediction/map_predictor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "cooperrisk/prediction/input_check.hpp"
#include "mode_candidates.hpp"

namespace cooperrisk::prediction {
namespace {

using detail::Candidate;
using detail::ClassGroup;
using detail::ObjectState;
using detail::WorldTrajectory;

std::string problem(const std::string& key, double value, const char* expected) {
  std::ostringstream s;
  s << "map." << key << " = " << value << ", expected " << expected;
  return s.str();
}

bool positive(double v) { return v > 0.0 && std::isfinite(v); }
bool non_negative(double v) { return v >= 0.0 && std::isfinite(v); }
bool probability(double v) { return v > 0.0 && v <= 1.0; }

struct WeightedTrajectory {
  WorldTrajectory trajectory;
  double weight;
  const MotionUncertainty* uncertainty;
};

WorldTrajectory free_trajectory(const ObjectState& st) {
  WorldTrajectory traj{};
  const double vx = st.speed_mps * std::cos(st.heading_rad);
  const double vy = st.speed_mps * std::sin(st.heading_rad);
  for (int k = 0; k < kFutureSteps; ++k) {
    const double t = detail::step_time_s(k);
    traj[static_cast<std::size_t>(k)] = {st.position.x + vx * t, st.position.y + vy * t,
                                         st.heading_rad, st.speed_mps};
  }
  return traj;
}

double free_weight(ClassGroup g, const ModeWeightConfig& w) {
  switch (g) {
    case ClassGroup::kPedestrian:
      return w.pedestrian_free_motion_weight;
    case ClassGroup::kCyclist:
      return w.cyclist_free_motion_weight;
    case ClassGroup::kVehicle:
      break;
  }
  return w.free_motion_weight;
}

// Softmax of the candidates' logits scaled to `mass`.
void add_softmax(const std::vector<Candidate>& cands, double mass,
                 std::vector<WeightedTrajectory>& out) {
  double top = -std::numeric_limits<double>::infinity();
  for (const Candidate& c : cands) top = std::max(top, c.logit);
  double sum = 0.0;
  for (const Candidate& c : cands) sum += std::exp(c.logit - top);
  for (const Candidate& c : cands) {
    out.push_back({c.trajectory, mass * std::exp(c.logit - top) / sum, c.uncertainty});
  }
}

bool close_everywhere(const WorldTrajectory& a, const WorldTrajectory& b, double d) {
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (std::hypot(a[k].x_m - b[k].x_m, a[k].y_m - b[k].y_m) > d) return false;
  }
  return true;
}

// Heaviest first; a mode close to a heavier one is merged into it; at most `max_modes`
// are kept and renormalised.
std::vector<WeightedTrajectory> select_modes(std::vector<WeightedTrajectory> all, int max_modes,
                                             double merge_distance_m) {
  std::stable_sort(
      all.begin(), all.end(),
      [](const WeightedTrajectory& a, const WeightedTrajectory& b) { return a.weight > b.weight; });
  std::vector<WeightedTrajectory> kept;
  for (const WeightedTrajectory& m : all) {
    auto twin = std::find_if(kept.begin(), kept.end(), [&](const WeightedTrajectory& k) {
      return close_everywhere(k.trajectory, m.trajectory, merge_distance_m);
    });
    if (twin != kept.end()) {
      twin->weight += m.weight;
    } else {
      kept.push_back(m);
    }
  }
  // Merging can reorder the weights.
  std::stable_sort(
      kept.begin(), kept.end(),
      [](const WeightedTrajectory& a, const WeightedTrajectory& b) { return a.weight > b.weight; });
  if (kept.size() > static_cast<std::size_t>(max_modes))
    kept.resize(static_cast<std::size_t>(max_modes));
  const double total =
      std::accumulate(kept.begin(), kept.end(), 0.0,
                      [](double s, const WeightedTrajectory& m) { return s + m.weight; });
  for (WeightedTrajectory& m : kept) m.weight /= total;
  return kept;
}

const MotionUncertainty& mode_uncertainty(ClassGroup g, const MapConfig& c) {
  switch (g) {
    case ClassGroup::kPedestrian:
      return c.pedestrian_mode;
    case ClassGroup::kCyclist:
      return c.cyclist_mode;
    case ClassGroup::kVehicle:
      break;
  }
  return c.vehicle_mode;
}

std::vector<Candidate> map_candidates(const ObjectState& st, const map::LaneGraph* graph,
                                      const MapConfig& c) {
  if (graph == nullptr) return {};
  if (st.group == ClassGroup::kPedestrian) return detail::crosswalk_candidates(st, *graph, c);
  return detail::lane_candidates(st, *graph, c);
}

}  // namespace

std::optional<std::string> validate(const MapConfig& c) {
  if (c.max_modes < 1) return problem("max_modes", c.max_modes, ">= 1");
  if (!non_negative(c.stationary_speed_mps)) {
    return problem("stationary_speed_mps", c.stationary_speed_mps, "finite and >= 0");
  }
  if (!non_negative(c.lateral_decay_s))
    return problem("lateral_decay_s", c.lateral_decay_s, "finite and >= 0");
  if (!non_negative(c.merge_distance_m))
    return problem("merge_distance_m", c.merge_distance_m, "finite and >= 0");
  if (!positive(c.lane_match.max_distance_m)) {
    return problem("lane_match.max_distance_m", c.lane_match.max_distance_m, "> 0");
  }
  if (!(c.lane_match.max_heading_deg > 0.0 && c.lane_match.max_heading_deg <= 180.0)) {
    return problem("lane_match.max_heading_deg", c.lane_match.max_heading_deg, "in (0, 180]");
  }
  const SpeedProfileConfig& s = c.speed;
  const std::pair<const char*, double> speeds[] = {
      {"speed.vehicle_target_speed_mps", s.vehicle_target_speed_mps},
      {"speed.cyclist_target_speed_mps", s.cyclist_target_speed_mps},
      {"speed.accel_mps2", s.accel_mps2},
      {"speed.comfortable_decel_mps2", s.comfortable_decel_mps2},
      {"speed.max_decel_mps2", s.max_decel_mps2},
      {"speed.lateral_accel_mps2", s.lateral_accel_mps2},
      {"weights.sigma_lateral_m", c.weights.sigma_lateral_m},
      {"weights.sigma_heading_deg", c.weights.sigma_heading_deg},
      {"weights.sigma_yaw_rate_degps", c.weights.sigma_yaw_rate_degps},
      {"weights.sigma_accel_mps2", c.weights.sigma_accel_mps2},
      {"weights.temperature", c.weights.temperature},
      {"pedestrian.walking_speed_mps", c.pedestrian.walking_speed_mps},
      {"pedestrian.sigma_heading_deg", c.pedestrian.sigma_heading_deg}};
  for (const auto& [key, value] : speeds) {
    if (!positive(value)) return problem(key, value, "finite and > 0");
  }
  if (!non_negative(c.pedestrian.crosswalk_margin_m)) {
    return problem("pedestrian.crosswalk_margin_m", c.pedestrian.crosswalk_margin_m, ">= 0");
  }
  const ModeWeightConfig& w = c.weights;
  const std::pair<const char*, double> priors[] = {
      {"weights.prior_straight", w.prior_straight},
      {"weights.prior_left", w.prior_left},
      {"weights.prior_right", w.prior_right},
      {"weights.prior_keep", w.prior_keep},
      {"weights.prior_cruise", w.prior_cruise},
      {"weights.prior_stop", w.prior_stop},
      {"pedestrian.prior_walk", c.pedestrian.prior_walk},
      {"pedestrian.prior_stay", c.pedestrian.prior_stay}};
  for (const auto& [key, value] : priors) {
    if (!probability(value)) return problem(key, value, "in (0, 1]");
  }
  const std::pair<const char*, double> free[] = {
      {"weights.free_motion_weight", w.free_motion_weight},
      {"weights.cyclist_free_motion_weight", w.cyclist_free_motion_weight},
      {"weights.pedestrian_free_motion_weight", w.pedestrian_free_motion_weight}};
  for (const auto& [key, value] : free) {
    if (!(value > 0.0 && value < 1.0)) return problem(key, value, "in (0, 1)");
  }
  if (auto e = validate(c.vehicle_mode, "map.vehicle_mode")) return e;
  if (auto e = validate(c.cyclist_mode, "map.cyclist_mode")) return e;
  if (auto e = validate(c.pedestrian_mode, "map.pedestrian_mode")) return e;
  if (auto e = validate(c.free_motion)) return "map.free_motion: " + *e;
  if (!non_negative(c.scene.overlap_penalty)) {
    return problem("scene.overlap_penalty", c.scene.overlap_penalty, "finite and >= 0");
  }
  if (c.scene.max_sweeps < 0) return problem("scene.max_sweeps", c.scene.max_sweeps, ">= 0");
  return std::nullopt;
}

PredictionResult MapPredictor::predict(const PredictionInput& input) {
  PredictionResult result;
  result.set.ego_id = input.ego_id;
  result.set.stamp_ns = input.stamp_ns;
  result.set.predictor = std::string(name());
  const detail::EgoFrame frame(input.ego_pose);
  std::vector<SceneObject> scene;
  for (const msg::TrackedObject& o : input.objects) {
    if (auto bad = check_object(o)) {
      append_error(result.error, *bad);
      continue;
    }
    const ObjectState st = detail::make_object_state(o, input.stamp_ns, frame,
                                                     config_.free_motion.min_speed_for_heading_mps);
    const bool standing = st.speed_mps < config_.stationary_speed_mps;
    const bool may_start =
        st.group == ClassGroup::kPedestrian && config_.pedestrian.start_from_standstill;
    std::vector<WeightedTrajectory> all;
    if (standing && !may_start) {
      all.push_back({detail::standing_trajectory(st), 1.0, &mode_uncertainty(st.group, config_)});
    } else {
      const std::vector<Candidate> cands = map_candidates(st, input.lanes, config_);
      const double w_free = cands.empty() ? 1.0 : free_weight(st.group, config_.weights);
      add_softmax(cands, 1.0 - w_free, all);
      all.push_back({standing ? detail::standing_trajectory(st) : free_trajectory(st), w_free,
                     &uncertainty_for(config_.free_motion, o.object_class)});
    }
    msg::ObjectPrediction pred{o.track_id, o.object_class, {}};
    for (const WeightedTrajectory& m :
         select_modes(std::move(all), config_.max_modes, config_.merge_distance_m)) {
      pred.modes.push_back(
          detail::to_mode(m.trajectory, m.weight, *m.uncertainty, o.covariance, frame));
    }
    scene.push_back({std::move(pred), o.box.length_m, o.box.width_m});
  }
  if (config_.scene.enabled) {
    select_joint_modes(scene, config_.max_modes, config_.scene);
    result.set.joint_modes = true;
  }
  for (SceneObject& s : scene) result.set.objects.push_back(std::move(s.prediction));
  return result;
}

}  // namespace cooperrisk::prediction
