// Pedestrian candidates: walking along nearby crosswalks (both directions) and staying.
#include <cmath>
#include <numbers>

#include "mode_candidates.hpp"
#include "route.hpp"
#include "speed_profile.hpp"

namespace cooperrisk::prediction::detail {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
// Speed scale of the stay likelihood: a pedestrian walking at 1.3 m/s stops within the
// horizon with weight ~ exp(-0.5 (1.3 / 0.5)^2) relative to its prior.
constexpr double kStaySpeedScaleMps = 0.5;

WorldTrajectory walk(const Route& route, double speed_mps, double lateral_m) {
  WorldTrajectory traj{};
  for (int k = 0; k < kFutureSteps; ++k) {
    const double s = speed_mps * step_time_s(k);
    const Vec2 p = route.offset_point(s, lateral_m);
    traj[static_cast<std::size_t>(k)] = {p.x, p.y, route.heading_at(s), speed_mps};
  }
  return traj;
}

}  // namespace

std::vector<Candidate> crosswalk_candidates(const ObjectState& st, const map::LaneGraph& graph,
                                            const MapConfig& c) {
  const PedestrianConfig& pc = c.pedestrian;
  const bool walking = st.speed_mps >= c.stationary_speed_mps;
  const double speed = walking ? st.speed_mps : pc.walking_speed_mps;
  std::vector<Candidate> out;
  for (const map::Crosswalk& cw : graph.crosswalks()) {
    const map::Projection p = cw.centre.project({st.position.x, st.position.y});
    if (p.distance_m > cw.width_m / 2.0 + pc.crosswalk_margin_m) continue;
    for (const bool reverse : {false, true}) {
      const auto route = Route::from_polyline(cw.centre, p.s_m, reverse);
      if (!route) continue;
      const double error = wrap_angle(st.heading_rad - route->heading_at(0.0));
      // A standing pedestrian's yaw says little about which way it will walk.
      const double e =
          walking ? 0.5 * std::pow(error / (pc.sigma_heading_deg * kDegToRad), 2) : 0.0;
      const double lateral = reverse ? -p.l_m : p.l_m;
      out.push_back({walk(*route, speed, lateral),
                     std::log(pc.prior_walk) - e / c.weights.temperature, &c.pedestrian_mode});
    }
  }
  if (out.empty()) return out;
  const double stay_e = 0.5 * std::pow(st.speed_mps / kStaySpeedScaleMps, 2);
  out.push_back({standing_trajectory(st), std::log(pc.prior_stay) - stay_e / c.weights.temperature,
                 &c.pedestrian_mode});
  return out;
}

}  // namespace cooperrisk::prediction::detail
