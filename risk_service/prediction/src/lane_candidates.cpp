// Lane-following candidates: lane matching, paths, profiles and their likelihood.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "mode_candidates.hpp"
#include "route.hpp"
#include "speed_profile.hpp"

namespace cooperrisk::prediction::detail {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kHorizonS = kFutureSteps * kStepPeriodS;
// A matched lane with less than this left ahead hands over to its matched successor.
constexpr double kHandOverM = 1.0;

struct LaneMatch {
  const map::Lane* lane = nullptr;
  map::Projection projection;
  double heading_error_rad = 0.0;
};

std::vector<LaneMatch> match_lanes(const ObjectState& st, const map::LaneGraph& graph,
                                   const LaneMatchConfig& c) {
  std::vector<LaneMatch> out;
  const double tolerance = c.max_heading_deg * kDegToRad;
  for (const map::Lane& lane : graph.lanes()) {
    const map::Projection p = lane.centre.project({st.position.x, st.position.y});
    if (p.distance_m > c.max_distance_m) continue;
    const double error = wrap_angle(st.heading_rad - lane.centre.heading_at(p.s_m));
    if (std::abs(error) > tolerance) continue;
    out.push_back({&lane, p, error});
  }
  // Near the end of a lane whose successor also matches, the successor's paths already
  // cover every branch: drop the ending lane so each path is generated once.
  std::erase_if(out, [&](const LaneMatch& m) {
    if (m.lane->centre.length_m() - m.projection.s_m > kHandOverM) return false;
    return std::any_of(out.begin(), out.end(), [&](const LaneMatch& other) {
      return std::find(m.lane->successors.begin(), m.lane->successors.end(), other.lane->id) !=
             m.lane->successors.end();
    });
  });
  return out;
}

double square(double x) { return x * x; }

// The energy terms that depend only on the matched lane: lateral offset of the recent
// positions, heading error, and heading change over the last second.
double lane_energy(const ObjectState& st, const LaneMatch& m, const ModeWeightConfig& w) {
  double lateral_sq = 0.0;
  for (const Vec2& p : st.recent_positions) {
    lateral_sq += square(m.lane->centre.project({p.x, p.y}).l_m);
  }
  lateral_sq /= static_cast<double>(st.recent_positions.size());
  double e = lateral_sq / square(w.sigma_lateral_m) +
             square(m.heading_error_rad / (w.sigma_heading_deg * kDegToRad));
  if (st.yaw_rate_radps) {
    const double travelled = std::max(0.5, st.speed_mps * 1.0);
    const double s = m.projection.s_m;
    const double lane_change =
        wrap_angle(m.lane->centre.heading_at(s) - m.lane->centre.heading_at(s - travelled));
    e += square((*st.yaw_rate_radps - lane_change) / (w.sigma_yaw_rate_degps * kDegToRad));
  }
  return 0.5 * e;
}

double turn_prior(map::TurnType t, const ModeWeightConfig& w) {
  switch (t) {
    case map::TurnType::kLeft:
      return w.prior_left;
    case map::TurnType::kRight:
      return w.prior_right;
    case map::TurnType::kStraight:
      break;
  }
  return w.prior_straight;
}

double profile_prior(ProfileKind k, const ModeWeightConfig& w) {
  switch (k) {
    case ProfileKind::kCruise:
      return w.prior_cruise;
    case ProfileKind::kStop:
      return w.prior_stop;
    case ProfileKind::kKeep:
      break;
  }
  return w.prior_keep;
}

WorldTrajectory follow(const Route& route, const SpeedProfile& profile, double lateral0_m,
                       double decay_s) {
  WorldTrajectory traj{};
  for (int k = 0; k < kFutureSteps; ++k) {
    const auto i = static_cast<std::size_t>(k);
    const double t = step_time_s(k);
    const double lateral = decay_s > 0.0 ? lateral0_m * std::exp(-t / decay_s) : lateral0_m;
    const Vec2 p = route.offset_point(profile.s_m[i], lateral);
    traj[i] = {p.x, p.y, route.heading_at(profile.s_m[i]), profile.v_mps[i]};
  }
  return traj;
}

}  // namespace

WorldTrajectory standing_trajectory(const ObjectState& st) {
  WorldTrajectory traj{};
  for (WorldStep& s : traj) s = {st.position.x, st.position.y, st.heading_rad, 0.0};
  return traj;
}

std::vector<Candidate> lane_candidates(const ObjectState& st, const map::LaneGraph& graph,
                                       const MapConfig& c) {
  const bool cyclist = st.group == ClassGroup::kCyclist;
  const double target =
      cyclist ? c.speed.cyclist_target_speed_mps : c.speed.vehicle_target_speed_mps;
  const double decay = cyclist ? 0.0 : c.lateral_decay_s;
  const MotionUncertainty* model = cyclist ? &c.cyclist_mode : &c.vehicle_mode;
  const double reach =
      std::max(st.speed_mps, target) * kHorizonS + 0.5 * c.speed.accel_mps2 * kHorizonS * kHorizonS;
  const ModeWeightConfig& w = c.weights;
  std::vector<Candidate> out;
  for (const LaneMatch& m : match_lanes(st, graph, c.lane_match)) {
    const double lane_e = lane_energy(st, m, w);
    for (const map::LanePath& path : graph.reachable_paths(m.lane->id, m.projection.s_m, reach)) {
      const auto route = Route::from_lanes(graph, path, m.projection.s_m);
      if (!route) continue;
      const SpeedProfile profiles[] = {
          keep_profile(st.speed_mps), cruise_profile(*route, st.speed_mps, target, c.speed),
          stop_profile(*route, st.speed_mps, st.half_length_m, c.speed)};
      for (const SpeedProfile& p : profiles) {
        double e = lane_e;
        if (st.accel_mps2)
          e += 0.5 * square((*st.accel_mps2 - p.initial_accel_mps2) / w.sigma_accel_mps2);
        const double prior = turn_prior(route->turn(), w) * profile_prior(p.kind, w);
        out.push_back({follow(*route, p, m.projection.l_m, decay),
                       std::log(prior) - e / w.temperature, model});
      }
    }
  }
  return out;
}

}  // namespace cooperrisk::prediction::detail
