#include "cooperrisk/eval/planning_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <unordered_set>

#include "cooperrisk/geometry/bev_iou.hpp"

namespace cooperrisk::eval {
namespace {

constexpr double kNsPerS = 1e9;
// |t_s| beyond this cannot be turned into an int64 stamp safely; such a state is far
// outside any recorded truth anyway (about 115 days).
constexpr double kMaxPlanTimeS = 1e7;

bool finite_footprint(const msg::Box3& b) {
  return std::isfinite(b.x_m) && std::isfinite(b.y_m) && std::isfinite(b.yaw_rad) &&
         std::isfinite(b.length_m) && std::isfinite(b.width_m) && b.length_m >= 0.0 &&
         b.width_m >= 0.0;
}

double lerp(double a, double b, double alpha) { return a + alpha * (b - a); }

double lerp_angle(double a, double b, double alpha) {
  const double d = std::remainder(b - a, 2.0 * std::numbers::pi);
  return std::remainder(a + alpha * d, 2.0 * std::numbers::pi);
}

msg::GroundTruthObject interpolate(const msg::GroundTruthObject& a, const msg::GroundTruthObject& b,
                                   double alpha) {
  msg::GroundTruthObject o = alpha <= 0.5 ? a : b;
  o.box.x_m = lerp(a.box.x_m, b.box.x_m, alpha);
  o.box.y_m = lerp(a.box.y_m, b.box.y_m, alpha);
  o.box.z_m = lerp(a.box.z_m, b.box.z_m, alpha);
  o.box.length_m = lerp(a.box.length_m, b.box.length_m, alpha);
  o.box.width_m = lerp(a.box.width_m, b.box.width_m, alpha);
  o.box.height_m = lerp(a.box.height_m, b.box.height_m, alpha);
  o.box.yaw_rad = lerp_angle(a.box.yaw_rad, b.box.yaw_rad, alpha);
  o.vx_mps = lerp(a.vx_mps, b.vx_mps, alpha);
  o.vy_mps = lerp(a.vy_mps, b.vy_mps, alpha);
  return o;
}

// The first object of each id, by id.
std::unordered_map<std::uint32_t, const msg::GroundTruthObject*> by_id(const msg::GroundTruth& f) {
  std::unordered_map<std::uint32_t, const msg::GroundTruthObject*> m;
  m.reserve(f.objects.size());
  for (const msg::GroundTruthObject& o : f.objects) m.emplace(o.object_id, &o);
  return m;
}

msg::Box3 grown(msg::Box3 box, double margin_m) {
  box.length_m += 2.0 * margin_m;
  box.width_m += 2.0 * margin_m;
  return box;
}

bool overlaps(const msg::Box3& a, const msg::Box3& b) {
  return geometry::bev_intersection_area(a, b) > 0.0;
}

void check_margin(double margin_m, const char* who) {
  if (!(std::isfinite(margin_m) && margin_m >= 0.0)) {
    throw std::invalid_argument(std::string(who) +
                                ": safety_margin_m must be finite and >= 0 (got " +
                                std::to_string(margin_m) + ")");
  }
}

void check_ego(const EgoVehicle& ego) {
  const auto bad = [](double v) { return !(std::isfinite(v) && v > 0.0); };
  if (bad(ego.length_m) || bad(ego.width_m)) {
    throw std::invalid_argument(
        std::string("plan collision: ego ") + (bad(ego.length_m) ? "length_m" : "width_m") +
        " must be finite and > 0 (got " +
        std::to_string(bad(ego.length_m) ? ego.length_m : ego.width_m) + ")");
  }
}

}  // namespace

GroundTruthTimeline::GroundTruthTimeline(std::vector<msg::GroundTruth> frames) {
  std::stable_sort(frames.begin(), frames.end(),
                   [](const auto& a, const auto& b) { return a.stamp_ns < b.stamp_ns; });
  frames_.reserve(frames.size());
  for (msg::GroundTruth& f : frames) {
    if (!frames_.empty() && frames_.back().stamp_ns == f.stamp_ns) {
      ++duplicates_;
      continue;
    }
    frames_.push_back(std::move(f));
  }
}

bool GroundTruthTimeline::add(msg::GroundTruth frame) {
  const auto it =
      std::lower_bound(frames_.begin(), frames_.end(), frame.stamp_ns,
                       [](const msg::GroundTruth& f, std::int64_t t) { return f.stamp_ns < t; });
  if (it != frames_.end() && it->stamp_ns == frame.stamp_ns) {
    ++duplicates_;
    return false;
  }
  frames_.insert(it, std::move(frame));
  return true;
}

bool GroundTruthTimeline::covers(std::int64_t stamp_ns) const {
  return !frames_.empty() && frames_.front().stamp_ns <= stamp_ns &&
         stamp_ns <= frames_.back().stamp_ns;
}

std::optional<std::vector<msg::GroundTruthObject>> GroundTruthTimeline::objects_at(
    std::int64_t stamp_ns, TruthLookup lookup) const {
  if (!covers(stamp_ns)) return std::nullopt;
  const auto upper =
      std::upper_bound(frames_.begin(), frames_.end(), stamp_ns,
                       [](std::int64_t t, const msg::GroundTruth& f) { return t < f.stamp_ns; });
  const msg::GroundTruth& f0 = *(upper - 1);
  if (f0.stamp_ns == stamp_ns || upper == frames_.end()) return f0.objects;
  const msg::GroundTruth& f1 = *upper;
  const double alpha =
      static_cast<double>(stamp_ns - f0.stamp_ns) / static_cast<double>(f1.stamp_ns - f0.stamp_ns);
  if (lookup == TruthLookup::kNearest) return alpha <= 0.5 ? f0.objects : f1.objects;

  const auto in0 = by_id(f0);
  const auto in1 = by_id(f1);
  std::vector<msg::GroundTruthObject> out;
  out.reserve(std::max(f0.objects.size(), f1.objects.size()));
  for (const auto& o : f0.objects) {
    if (in0.at(o.object_id) != &o) continue;  // a duplicate id
    const auto it = in1.find(o.object_id);
    if (it != in1.end()) {
      out.push_back(interpolate(o, *it->second, alpha));
    } else if (alpha <= 0.5) {
      out.push_back(o);
    }
  }
  if (alpha > 0.5) {
    for (const auto& o : f1.objects) {
      if (in1.at(o.object_id) == &o && !in0.contains(o.object_id)) out.push_back(o);
    }
  }
  return out;
}

std::optional<EgoVehicle> find_ego(const msg::GroundTruth& frame, std::string_view agent_id) {
  for (const msg::GroundTruthObject& o : frame.objects) {
    if (o.agent_id != agent_id) continue;
    if (!(std::isfinite(o.box.length_m) && std::isfinite(o.box.width_m))) return std::nullopt;
    return EgoVehicle{o.object_id, o.box.length_m, o.box.width_m};
  }
  return std::nullopt;
}

PlanCollision check_plan_collision(const msg::Plan& plan, const EgoVehicle& ego,
                                   const GroundTruthTimeline& truth,
                                   const PlanCollisionConfig& config) {
  check_margin(config.safety_margin_m, "plan collision");
  check_ego(ego);
  PlanCollision out;
  std::unordered_set<std::uint32_t> hit;
  for (const msg::PlanState& s : plan.states) {
    if (!(std::isfinite(s.t_s) && std::isfinite(s.x_m) && std::isfinite(s.y_m) &&
          std::isfinite(s.yaw_rad))) {
      ++out.non_finite_states;
      continue;
    }
    // Rounded to the ns before the span test: 30 steps of 0.1 s must land on 3 s exactly.
    std::optional<std::vector<msg::GroundTruthObject>> objects;
    if (std::abs(s.t_s) < kMaxPlanTimeS) {
      objects = truth.objects_at(plan.stamp_ns + std::llround(s.t_s * kNsPerS), config.lookup);
    }
    if (!objects) {
      ++out.states_outside_span;
      continue;
    }
    ++out.states_checked;
    const msg::Box3 ego_box = grown({s.x_m, s.y_m, 0.0, ego.length_m, ego.width_m, 0.0, s.yaw_rad},
                                    config.safety_margin_m);
    std::optional<std::uint32_t> lowest;
    for (const msg::GroundTruthObject& o : *objects) {
      if (o.object_id == ego.object_id) continue;
      if (!finite_footprint(o.box)) {
        ++out.non_finite_objects;
        continue;
      }
      if (!overlaps(ego_box, o.box)) continue;
      hit.insert(o.object_id);
      if (!lowest || o.object_id < *lowest) lowest = o.object_id;
    }
    if (lowest && !out.collided) {
      out.collided = true;
      out.first_collision_t_s = s.t_s;
      out.object_id = lowest;
    }
  }
  out.evaluated = out.states_checked > 0;
  out.objects_hit.assign(hit.begin(), hit.end());
  std::sort(out.objects_hit.begin(), out.objects_hit.end());
  return out;
}

CollisionRateAccumulator::CollisionRateAccumulator(const PlanCollisionConfig& config)
    : config_(config) {
  check_margin(config.safety_margin_m, "collision rate config");
}

PlanCollision CollisionRateAccumulator::add(const msg::Plan& plan, const EgoVehicle& ego,
                                            const GroundTruthTimeline& truth) {
  PlanCollision outcome = check_plan_collision(plan, ego, truth, config_);
  add(outcome);
  return outcome;
}

void CollisionRateAccumulator::add(const PlanCollision& outcome) {
  ++counts_.instances;
  if (outcome.evaluated) ++counts_.evaluated;
  if (outcome.evaluated && outcome.collided) ++counts_.collided;
  counts_.non_finite_states += outcome.non_finite_states;
  counts_.non_finite_objects += outcome.non_finite_objects;
}

void CollisionRateAccumulator::merge(const CollisionRateAccumulator& other) {
  counts_.instances += other.counts_.instances;
  counts_.evaluated += other.counts_.evaluated;
  counts_.collided += other.counts_.collided;
  counts_.non_finite_states += other.counts_.non_finite_states;
  counts_.non_finite_objects += other.counts_.non_finite_objects;
}

CollisionRate CollisionRateAccumulator::result() const {
  CollisionRate r = counts_;
  if (r.evaluated > 0) {
    r.rate = static_cast<double>(r.collided) / static_cast<double>(r.evaluated);
  }
  return r;
}

ClosedLoopAccumulator::ClosedLoopAccumulator(std::uint32_t ego_object_id,
                                             const ClosedLoopConfig& config,
                                             std::optional<map::Polyline> route)
    : ego_id_(ego_object_id), config_(config), route_(std::move(route)) {
  check_margin(config.safety_margin_m, "closed-loop config");
}

void ClosedLoopAccumulator::add(const msg::GroundTruth& frame) {
  ++m_.frames;
  if (last_stamp_ns_ && frame.stamp_ns <= *last_stamp_ns_) {
    ++m_.out_of_order_frames;
    return;
  }
  last_stamp_ns_ = frame.stamp_ns;
  const auto ego_it = std::find_if(frame.objects.begin(), frame.objects.end(),
                                   [&](const auto& o) { return o.object_id == ego_id_; });
  if (ego_it == frame.objects.end()) {
    ++m_.frames_without_ego;
    return;
  }
  const msg::GroundTruthObject& ego = *ego_it;
  if (!finite_footprint(ego.box)) {
    ++m_.non_finite_ego_states;
    return;
  }
  ++m_.evaluated_frames;
  if (!first_ego_stamp_ns_) first_ego_stamp_ns_ = frame.stamp_ns;
  // Seconds since the first evaluated frame: epoch stamps in double seconds would lose
  // the sub-microsecond resolution the finite differences below divide by.
  const double t_s = static_cast<double>(frame.stamp_ns - *first_ego_stamp_ns_) / kNsPerS;
  m_.duration_s = t_s;

  // Progress.
  const map::Point2 pos{ego.box.x_m, ego.box.y_m};
  if (last_pos_) m_.path_length_m += std::hypot(pos.x_m - last_pos_->x_m, pos.y_m - last_pos_->y_m);
  if (!first_pos_) first_pos_ = pos;
  last_pos_ = pos;

  // Comfort: finite differences of the speed series, acceleration at interval middles.
  if (std::isfinite(ego.vx_mps) && std::isfinite(ego.vy_mps)) {
    const Sample speed{t_s, std::hypot(ego.vx_mps, ego.vy_mps)};
    if (last_speed_) {
      const Sample accel{0.5 * (speed.t_s + last_speed_->t_s),
                         (speed.value - last_speed_->value) / (speed.t_s - last_speed_->t_s)};
      m_.max_abs_accel_mps2 = std::max(m_.max_abs_accel_mps2.value_or(0.0), std::abs(accel.value));
      if (last_accel_) {
        const double jerk = (accel.value - last_accel_->value) / (accel.t_s - last_accel_->t_s);
        m_.max_abs_jerk_mps3 = std::max(m_.max_abs_jerk_mps3.value_or(0.0), std::abs(jerk));
      }
      last_accel_ = accel;
    }
    last_speed_ = speed;
  } else {
    ++m_.non_finite_ego_speeds;
  }

  // Collisions. Objects absent from this frame drop out of `contacts_`; a non-finite one
  // keeps its state, so a corrupt sample neither splits nor starts an event.
  const msg::Box3 ego_box = grown(ego.box, config_.safety_margin_m);
  std::unordered_map<std::uint32_t, std::size_t> contacts;
  std::unordered_set<std::uint32_t> seen;
  bool any = false;
  for (const msg::GroundTruthObject& o : frame.objects) {
    if (o.object_id == ego_id_ || !seen.insert(o.object_id).second) continue;
    const auto ongoing = contacts_.find(o.object_id);
    if (!finite_footprint(o.box)) {
      ++m_.non_finite_objects;
      if (ongoing != contacts_.end()) contacts.insert(*ongoing);
      continue;
    }
    if (!overlaps(ego_box, o.box)) continue;
    any = true;
    if (ongoing != contacts_.end()) {
      m_.events[ongoing->second].last_stamp_ns = frame.stamp_ns;
      contacts.insert(*ongoing);
    } else {
      contacts.emplace(o.object_id, m_.events.size());
      m_.events.push_back({o.object_id, frame.stamp_ns, frame.stamp_ns});
      const auto at = std::lower_bound(m_.objects_hit.begin(), m_.objects_hit.end(), o.object_id);
      if (at == m_.objects_hit.end() || *at != o.object_id) m_.objects_hit.insert(at, o.object_id);
    }
  }
  if (any) ++m_.collision_frames;
  contacts_ = std::move(contacts);
}

ClosedLoopMetrics ClosedLoopAccumulator::result() const {
  ClosedLoopMetrics r = m_;
  if (r.duration_s > 0.0) {
    r.mean_speed_mps = r.path_length_m / r.duration_s;
  }
  if (route_ && first_pos_) {
    r.route_progress_m = route_->project(*last_pos_).s_m - route_->project(*first_pos_).s_m;
    if (r.duration_s > 0.0) r.route_progress_mps = *r.route_progress_m / r.duration_s;
  }
  return r;
}

ClosedLoopMetrics closed_loop_metrics(std::span<const msg::GroundTruth> frames,
                                      std::uint32_t ego_object_id, const ClosedLoopConfig& config,
                                      std::optional<map::Polyline> route) {
  ClosedLoopAccumulator acc(ego_object_id, config, std::move(route));
  for (const msg::GroundTruth& f : frames) acc.add(f);
  return acc.result();
}

}  // namespace cooperrisk::eval
