#include "cooperrisk/sim/traffic_sim.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "cooperrisk/sim/detail/text.hpp"
#include "geometry.hpp"

namespace cooperrisk::sim {
namespace {

using map::LaneId;
constexpr double kInf = std::numeric_limits<double>::infinity();
// Vehicles give way to a pedestrian this far [m] (about 2 s of walking) before the band.
constexpr double kPedestrianWarningM = 3.0;
// A crossing zone must be clear this long [s] before the next vehicle reaches it.
constexpr double kZoneMarginS = 0.5;
// Clearance times assume this share of a driver's maximum acceleration (a late estimate).
constexpr double kClearAccelShare = 0.75;
// Room add_vehicle() clears on the approach around a placed vehicle [m].
constexpr double kClearBehindM = 60.0;
constexpr double kClearAheadM = 30.0;
// Below this speed [m/s] drivers pulling away do not dawdle.
constexpr double kDawdleMinSpeedMps = 2.0;
// Pedestrians stand at the kerb this long [s] (uniform) before they look for a gap.
constexpr double kKerbDwellMinS = 2.0;
constexpr double kKerbDwellMaxS = 12.0;

using detail::concat;

// Time to cover `d` [m] from speed v accelerating at `a` up to `v_max` (an optimistic,
// i.e. early, arrival estimate for gap acceptance).
double time_to_cover(double d, double v, double a, double v_max) {
  if (d <= 0.0) return 0.0;
  v = std::max(v, 0.0);
  if (v >= v_max || a <= 0.0) return v > 1e-3 ? d / v : kInf;
  const double t1 = (v_max - v) / a;
  const double d1 = v * t1 + 0.5 * a * t1 * t1;
  if (d <= d1) return (-v + std::sqrt(v * v + 2.0 * a * d)) / a;
  return t1 + (d - d1) / v_max;
}

struct Dimensions {
  double length, width, height;
};

}  // namespace

std::string validate(const TrafficConfig& c) {
  auto range = [](const char* key, double v, double lo, double hi) {
    return detail::check_range("traffic", key, v, lo, hi);
  };
  const TrafficMix& m = c.mix;
  for (const std::string& e :
       {range("target_participants", c.target_participants, 0, 150),
        range("mix.car", m.car, 0, 1e6),
        range("mix.truck", m.truck, 0, 1e6),
        range("mix.bus", m.bus, 0, 1e6),
        range("mix.cyclist", m.cyclist, 0, 1e6),
        range("mix.pedestrian", m.pedestrian, 0, 1e6),
        range("imperfection_sigma", c.imperfection_sigma, 0, 1),
        range("left_turn_share", c.left_turn_share, 0, 1),
        range("right_turn_share", c.right_turn_share, 0, 1 - c.left_turn_share),
        range("lateral_accel_min_mps2", c.lateral_accel_min_mps2, 0.5, 6),
        range("lateral_accel_max_mps2", c.lateral_accel_max_mps2, c.lateral_accel_min_mps2, 6),
        range("critical_gap_left_min_s", c.critical_gap_left_min_s, 1, 15),
        range("critical_gap_left_max_s", c.critical_gap_left_max_s, c.critical_gap_left_min_s, 15),
        range("critical_gap_other_min_s", c.critical_gap_other_min_s, 1, 15),
        range("critical_gap_other_max_s", c.critical_gap_other_max_s, c.critical_gap_other_min_s,
              15),
        range("stop_sign_wait_s", c.stop_sign_wait_s, 0, 30),
        range("pedestrian_speed_mps", c.pedestrian_speed_mps, 0.6, 2.2),
        range("pedestrian_speed_stddev_mps", c.pedestrian_speed_stddev_mps, 0, 1),
        range("arrival_rate_per_arm_hz", c.arrival_rate_per_arm_hz, 0, 5),
        range("step_s", c.step_s, 0.005, 0.2)}) {
    if (!e.empty()) return e;
  }
  if (m.car + m.truck + m.bus + m.cyclist + m.pedestrian <= 0.0) {
    return "traffic.mix: at least one share must be positive";
  }
  const DriverSpread& d = c.drivers;
  for (const std::string& e :
       {range("drivers.nominal.desired_speed_mps", d.nominal.desired_speed_mps, 1, 40),
        range("drivers.nominal.min_gap_m", d.nominal.min_gap_m, 0.5, 10),
        range("drivers.nominal.accel_exponent", d.nominal.accel_exponent, 1, 10),
        range("drivers.time_headway_min_s", d.time_headway_min_s, 0.3, 5),
        range("drivers.time_headway_max_s", d.time_headway_max_s, d.time_headway_min_s, 5),
        range("drivers.max_accel_min_mps2", d.max_accel_min_mps2, 0.3, 5),
        range("drivers.max_accel_max_mps2", d.max_accel_max_mps2, d.max_accel_min_mps2, 5),
        range("drivers.comfort_decel_min_mps2", d.comfort_decel_min_mps2, 0.5, 6),
        range("drivers.comfort_decel_max_mps2", d.comfort_decel_max_mps2, d.comfort_decel_min_mps2,
              6),
        range("drivers.desired_speed_rel_stddev", d.desired_speed_rel_stddev, 0, 0.5),
        range("drivers.desired_speed_min_factor", d.desired_speed_min_factor, 0.1, 1),
        range("drivers.desired_speed_max_factor", d.desired_speed_max_factor, 1, 3)}) {
    if (!e.empty()) return e;
  }
  return {};
}

struct TrafficSim::Impl {
  struct Vehicle {
    std::uint32_t id = 0;
    msg::ObjectClass cls = msg::ObjectClass::kCar;
    std::string agent_id;
    std::vector<LaneId> route;  // [approach,] internal..., exit
    std::size_t index = 0;
    double s = 0.0;  // centre, along route[index]
    double v = 0.0;
    double a = 0.0;
    Dimensions dim{};
    double lateral = 0.0;
    IdmParams idm;
    double lateral_accel = 2.5;
    double gap_left_s = 4.5;
    double gap_other_s = 3.2;
    bool committed = false;       // may enter the junction; irrevocable
    double stopped_since = -1.0;  // stop sign: when it came to rest at the line
    bool stop_done = false;
    bool external = false;
    double x = 0.0, y = 0.0, yaw = 0.0;
  };
  struct Pedestrian {
    std::uint32_t id = 0;
    std::size_t crosswalk = 0;  // index into graph.crosswalks()
    int dir = 1;                // +1 along the crosswalk's centre line, -1 against
    double s = 0.0;
    double speed = 1.3;
    bool walking = false;
    double ready_at = 0.0;  // earliest time to start crossing (a dwell at the kerb)
    Dimensions dim{};
    double x = 0.0, y = 0.0, yaw = 0.0;
  };
  struct Entry {
    std::size_t vehicle;
    double s;  // the vehicle's centre in this lane's arc length
  };
  struct Candidate {
    double gap, speed;
  };

  Impl(const Layout& l, TrafficConfig c, std::uint64_t seed)
      : layout(l), cfg(std::move(c)), rng(seed) {
    const std::size_t n = layout.lane_info.size();
    length.assign(n, 0.0);
    for (const map::Lane& lane : layout.graph.lanes()) {
      length[static_cast<std::size_t>(lane.id)] = lane.centre.length_m();
    }
    occupancy.resize(n);
    crossings_of_lane.resize(n);
    for (std::size_t i = 0; i < layout.crosswalk_crossings.size(); ++i) {
      crossings_of_lane[static_cast<std::size_t>(layout.crosswalk_crossings[i].lane)].push_back(i);
    }
    const TrafficMix& m = cfg.mix;
    const double total = m.car + m.truck + m.bus + m.cyclist + m.pedestrian;
    pedestrian_target =
        static_cast<int>(std::lround(cfg.target_participants * m.pedestrian / total));
    vehicle_target = cfg.target_participants - pedestrian_target;
  }

  const Layout& layout;
  TrafficConfig cfg;
  std::mt19937_64 rng;
  double t = 0.0;
  std::uint32_t next_id = 1;
  std::vector<Vehicle> vehicles;  // ascending id
  std::vector<Pedestrian> pedestrians;
  std::vector<double> length;  // by lane id
  std::vector<std::vector<Entry>> occupancy;
  std::vector<std::vector<std::size_t>> crossings_of_lane;
  int vehicle_target = 0;
  int pedestrian_target = 0;
  TrafficCounters counters;

  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  }

  const map::Lane& lane(LaneId id) const { return *layout.graph.lane(id); }
  const LaneInfo& info(LaneId id) const { return layout.info(id); }
  double len(LaneId id) const { return length[static_cast<std::size_t>(id)]; }

  // ---- vehicles ---------------------------------------------------------------------

  msg::ObjectClass draw_vehicle_class() {
    const TrafficMix& m = cfg.mix;
    const double total = m.car + m.truck + m.bus + m.cyclist;
    const double r = uniform(0.0, total);
    if (r < m.car || total <= 0.0) return msg::ObjectClass::kCar;
    if (r < m.car + m.truck) return msg::ObjectClass::kTruck;
    if (r < m.car + m.truck + m.bus) return msg::ObjectClass::kBus;
    return msg::ObjectClass::kCyclist;
  }

  int draw_destination(int from) {
    const std::vector<int> dests = layout.destinations(from);
    std::vector<double> weights;
    for (int to : dests) {
      const LaneId first = layout.route(from, to).front();
      // Roundabouts: by how far round; crossroads: by the turn of the connector.
      map::TurnType turn = lane(first).turn;
      if (layout.config.kind == LayoutKind::kRoundabout) {
        // Counter-clockwise ring: the next arm round is a right turn, the opposite arm
        // straight on, the arm before `from` a left turn.
        const double rel =
            std::remainder(layout.arms[static_cast<std::size_t>(to)].direction_rad -
                               layout.arms[static_cast<std::size_t>(from)].direction_rad,
                           2 * std::numbers::pi);
        turn = std::abs(std::abs(rel) - std::numbers::pi) < 0.3 ? map::TurnType::kStraight
               : rel > 0                                        ? map::TurnType::kRight
                                                                : map::TurnType::kLeft;
      }
      const double straight = 1.0 - cfg.left_turn_share - cfg.right_turn_share;
      weights.push_back(turn == map::TurnType::kLeft    ? cfg.left_turn_share
                        : turn == map::TurnType::kRight ? cfg.right_turn_share
                                                        : straight);
    }
    double total = 0.0;
    for (double w : weights) total += w;
    if (total <= 0.0)
      return dests[static_cast<std::size_t>(uniform(0.0, 1.0) * dests.size()) % dests.size()];
    double r = uniform(0.0, total);
    for (std::size_t i = 0; i < dests.size(); ++i) {
      if (r < weights[i]) return dests[i];
      r -= weights[i];
    }
    return dests.back();
  }

  Vehicle make_vehicle(msg::ObjectClass cls) {
    Vehicle v;
    v.id = next_id++;
    v.cls = cls;
    v.idm = sample_driver(cfg.drivers, rng);
    v.lateral_accel = uniform(cfg.lateral_accel_min_mps2, cfg.lateral_accel_max_mps2);
    v.gap_left_s = uniform(cfg.critical_gap_left_min_s, cfg.critical_gap_left_max_s);
    v.gap_other_s = uniform(cfg.critical_gap_other_min_s, cfg.critical_gap_other_max_s);
    switch (cls) {
      case msg::ObjectClass::kTruck:
        v.dim = {uniform(7.5, 11.0), 2.5, uniform(3.2, 3.8)};
        v.idm.desired_speed_mps *= 0.9;
        v.idm.max_accel_mps2 *= 0.7;
        break;
      case msg::ObjectClass::kBus:
        v.dim = {12.0, 2.55, 3.2};
        v.idm.desired_speed_mps *= 0.85;
        v.idm.max_accel_mps2 *= 0.7;
        break;
      case msg::ObjectClass::kCyclist:
        v.dim = {1.8, 0.7, uniform(1.6, 1.85)};
        v.idm.desired_speed_mps = uniform(5.0, 7.0);
        v.idm.min_gap_m = 1.5;
        v.lateral = -(layout.config.lane_width_m / 2.0 - v.dim.width / 2.0 - 0.3);
        break;
      default:
        v.dim = {uniform(4.3, 5.0), uniform(1.75, 1.95), uniform(1.4, 1.7)};
        break;
    }
    return v;
  }

  // Distance from X's centre to (lane, s) along X's route (negative once passed), or
  // nullopt if the route does not contain the lane at or after X's previous lane.
  std::optional<double> route_distance(const Vehicle& x, LaneId target, double s_target) const {
    if (x.index > 0 && x.route[x.index - 1] == target) return s_target - len(target) - x.s;
    double offset = -x.s;
    for (std::size_t k = x.index; k < x.route.size(); ++k) {
      if (x.route[k] == target) return offset + s_target;
      offset += len(x.route[k]);
    }
    return std::nullopt;
  }

  bool in_junction(const Vehicle& x) const {
    return x.committed || info(x.route[x.index]).role == LaneRole::kInternal;
  }

  void rebuild_occupancy() {
    for (auto& list : occupancy) list.clear();
    for (std::size_t i = 0; i < vehicles.size(); ++i) {
      const Vehicle& v = vehicles[i];
      const LaneId here = v.route[v.index];
      occupancy[static_cast<std::size_t>(here)].push_back({i, v.s});
      const double half = v.dim.length / 2.0;
      // A vehicle also occupies the lanes its rear and front reach into.
      if (v.s - half < 0.0 && v.index > 0) {
        const LaneId prev = v.route[v.index - 1];
        occupancy[static_cast<std::size_t>(prev)].push_back({i, v.s + len(prev)});
      }
      if (v.s + half > len(here) && v.index + 1 < v.route.size()) {
        occupancy[static_cast<std::size_t>(v.route[v.index + 1])].push_back({i, v.s - len(here)});
      }
    }
    for (auto& list : occupancy) {
      std::sort(list.begin(), list.end(), [](const Entry& a, const Entry& b) { return a.s < b.s; });
    }
  }

  // ---- right of way -------------------------------------------------------------------

  bool conflicting(LaneId a, LaneId b) const {
    for (const Conflict& c : info(a).conflicts) {
      if (c.other == b && c.kind != ConflictKind::kDiverge) return true;
    }
    return false;
  }

  // The approach lane's vehicle closest to the stop line among those not committed.
  bool first_uncommitted(std::size_t vi) const {
    const Vehicle& v = vehicles[vi];
    for (const Entry& e : occupancy[static_cast<std::size_t>(v.route[0])]) {
      const Vehicle& o = vehicles[e.vehicle];
      if (e.vehicle != vi && e.s > v.s && !o.committed && o.route[o.index] == v.route[0])
        return false;
    }
    return true;
  }

  // `committed_only`: only vehicles that can no longer stop count (a left turner clearing
  // the junction at the end of its green).
  bool gaps_accepted(std::size_t vi, double dist_line, bool committed_only) const {
    const Vehicle& v = vehicles[vi];
    const double t_v = time_to_cover(dist_line, v.v, v.idm.max_accel_mps2, v.idm.desired_speed_mps);
    for (std::size_t k = 1; k < v.route.size() && info(v.route[k]).role == LaneRole::kInternal;
         ++k) {
      const double needed = lane(v.route[k]).turn == map::TurnType::kLeft &&
                                    layout.config.kind != LayoutKind::kRoundabout
                                ? v.gap_left_s
                                : v.gap_other_s;
      for (const Conflict& c : info(v.route[k]).conflicts) {
        if (!c.yields || c.kind == ConflictKind::kDiverge) continue;
        for (std::size_t xi = 0; xi < vehicles.size(); ++xi) {
          if (xi == vi) continue;
          const Vehicle& x = vehicles[xi];
          // Only vehicles that can reach the conflict next: those in the junction and the
          // first of each queue (the ones behind it cannot pass it).
          // A queue head standing at its line needs its own permission first, which the
          // shared zones then deny while this vehicle crosses.
          if (!in_junction(x) &&
              (committed_only || x.v < 0.5 || !(x.index == 0 && first_uncommitted(xi)))) {
            continue;
          }
          const auto d = route_distance(x, c.other, c.other_s_m);
          if (!d || *d < -(x.dim.length / 2.0 + c.half_zone_m)) continue;
          const double t_x = time_to_cover(*d - x.dim.length / 2.0 - c.half_zone_m, x.v,
                                           x.idm.max_accel_mps2, x.idm.desired_speed_mps);
          if (t_x < needed + t_v) return false;
        }
      }
    }
    return true;
  }

  // Crossing zones are shared in time: the window in which this vehicle (starting now)
  // would occupy a crossing zone of its route must not overlap, with a margin, the window
  // of any vehicle already committed to the crossing lane. This vehicle's times assume it
  // drives off at full acceleration (it is about to); the other's arrival is estimated
  // early (full acceleration) and its clearance late (kClearAccelShare of it).
  bool zones_free(std::size_t vi, double dist_line) const {
    const Vehicle& v = vehicles[vi];
    const double half = v.dim.length / 2.0;
    double offset = dist_line + half + len(v.route[0]) - *lane(v.route[0]).stop_line_s_m;
    for (std::size_t k = 1; k < v.route.size() && info(v.route[k]).role == LaneRole::kInternal;
         ++k) {
      const double v_max =
          std::min(v.idm.desired_speed_mps,
                   curve_speed_limit_mps(info(v.route[k]).min_radius_m, v.lateral_accel));
      for (const Conflict& c : info(v.route[k]).conflicts) {
        if (c.kind != ConflictKind::kCrossing) continue;
        const double v_in =
            time_to_cover(offset + c.s_m - c.half_zone_m - half, v.v, v.idm.max_accel_mps2, v_max);
        const double v_out =
            time_to_cover(offset + c.s_m + c.half_zone_m + half, v.v, v.idm.max_accel_mps2, v_max);
        for (std::size_t xi = 0; xi < vehicles.size(); ++xi) {
          const Vehicle& x = vehicles[xi];
          if (xi == vi || !in_junction(x)) continue;
          const auto d = route_distance(x, c.other, c.other_s_m);
          const double x_half = x.dim.length / 2.0;
          if (!d || *d < -(x_half + c.half_zone_m)) continue;
          const double x_in = time_to_cover(*d - x_half - c.half_zone_m, x.v, x.idm.max_accel_mps2,
                                            x.idm.desired_speed_mps);
          const double x_out =
              time_to_cover(*d + x_half + c.half_zone_m, x.v,
                            kClearAccelShare * x.idm.max_accel_mps2, x.idm.desired_speed_mps);
          const bool v_first = v_out + kZoneMarginS < x_in;
          const bool x_first = x_out + kZoneMarginS < v_in;
          if (!v_first && !x_first) return false;
        }
      }
      offset += len(v.route[k]);
    }
    return true;
  }

  bool exit_has_room(std::size_t vi) const {
    if (layout.config.kind == LayoutKind::kRoundabout) return true;
    const Vehicle& v = vehicles[vi];
    const LaneId exit = v.route.back();
    double room = std::min(len(exit), 60.0);
    for (const Entry& e : occupancy[static_cast<std::size_t>(exit)]) {
      const Vehicle& o = vehicles[e.vehicle];
      if (o.v > 3.0) break;
      room = std::min(room, e.s - o.dim.length / 2.0);
      break;
    }
    double needed = v.dim.length + 3.0;
    for (std::size_t xi = 0; xi < vehicles.size(); ++xi) {
      const Vehicle& x = vehicles[xi];
      if (xi != vi && x.committed && x.route.back() == exit && x.index + 1 < x.route.size()) {
        needed += x.dim.length + 3.0;
      }
    }
    return needed <= room;
  }

  bool all_way_stop_turn(std::size_t vi) const {
    const Vehicle& v = vehicles[vi];
    for (std::size_t wi = 0; wi < vehicles.size(); ++wi) {
      const Vehicle& w = vehicles[wi];
      if (wi == vi || w.committed || w.stopped_since < 0.0 || w.index != 0) continue;
      const bool earlier =
          w.stopped_since < v.stopped_since || (w.stopped_since == v.stopped_since && w.id < v.id);
      if (earlier && conflicting(v.route[1], w.route[1])) return false;
    }
    return true;
  }

  // Whether the vehicle on its approach may continue past the stop line; commits it when
  // it can no longer stop comfortably. Only called for the first uncommitted vehicle.
  bool may_enter(std::size_t vi) {
    Vehicle& v = vehicles[vi];
    const LaneId approach = v.route[0];
    const double stop_s = *lane(approach).stop_line_s_m;
    const double dist_line = stop_s - (v.s + v.dim.length / 2.0);
    const double braking = v.v * v.v / (2.0 * v.idm.comfort_decel_mps2);
    const Arm& arm = layout.arms[static_cast<std::size_t>(info(approach).arm)];
    const LayoutConfig& lc = layout.config;
    const bool stop_sign =
        (lc.kind == LayoutKind::kCrossroad && lc.control == JunctionControl::kAllWayStop) ||
        (lc.kind == LayoutKind::kTJunction && arm.minor);
    bool signal_ok = true;
    bool sneaking = false;
    if (lc.kind == LayoutKind::kCrossroad && lc.control == JunctionControl::kSignal) {
      switch (signal_state(lc.signal, arm.phase, t)) {
        case SignalState::kGreen:
          break;
        case SignalState::kYellow:
          // Go if it cannot stop comfortably, or if it is a left turner already waiting
          // at the line (it clears during yellow and all-red).
          sneaking = v.v < 0.5 && dist_line < 2.0 && lane(v.route[1]).turn == map::TurnType::kLeft;
          signal_ok = dist_line < braking || sneaking;
          break;
        case SignalState::kRed:
          signal_ok = false;
          break;
      }
    }
    if (!signal_ok) return false;
    if (stop_sign) {
      if (!v.stop_done) {
        if (v.v < 0.3 && dist_line < 2.5) {
          if (v.stopped_since < 0.0) v.stopped_since = t;
          if (t - v.stopped_since >= cfg.stop_sign_wait_s) v.stop_done = true;
        }
        if (!v.stop_done) return false;
      }
      if (lc.kind == LayoutKind::kCrossroad && !all_way_stop_turn(vi)) return false;
    }
    // Far from the line the checks do not matter yet: the vehicle re-checks every step.
    if (dist_line > braking + 40.0) return true;
    if (!gaps_accepted(vi, std::max(dist_line, 0.0), sneaking) ||
        !zones_free(vi, std::max(dist_line, 0.0)) || !exit_has_room(vi))
      return false;
    if (dist_line <= braking + 3.0 || (v.v < 1.0 && dist_line < 5.0)) v.committed = true;
    return true;
  }

  // Half width of the band of a lane a pedestrian on a crosswalk occupies or is about to.
  double pedestrian_band() const { return layout.config.lane_width_m / 2.0 + 0.8; }

  // A walking pedestrian who is on the lane's band, or will be within about 2 s.
  bool pedestrian_blocks(std::size_t crossing_index) const {
    const CrosswalkCrossing& cc = layout.crosswalk_crossings[crossing_index];
    const double band = pedestrian_band();
    for (const Pedestrian& p : pedestrians) {
      if (!p.walking || layout.graph.crosswalks()[p.crosswalk].id != cc.crosswalk) continue;
      const double along = (p.s - cc.crosswalk_s_m) * p.dir;  // < 0 before the lane centre
      if (along > -(band + kPedestrianWarningM) && along < band) return true;
    }
    return false;
  }

  // ---- one vehicle's acceleration -------------------------------------------------------

  double acceleration(std::size_t vi) {
    Vehicle& v = vehicles[vi];
    const double half = v.dim.length / 2.0;
    const double lookahead = std::max(50.0, v.v * v.v / 2.0 + 30.0);
    IdmParams p = v.idm;
    std::vector<Candidate> leaders;
    double a_curve = kInf;
    bool leader_found = false;
    double offset = -v.s;  // distance from the centre to the start of route[k]
    for (std::size_t k = v.index; k < v.route.size() && offset < lookahead; ++k) {
      const LaneId id = v.route[k];
      const LaneInfo& li = info(id);
      const double front_to_start = offset - half;
      // Curves: the driver's lateral-acceleration cap, on the lane or ahead of it.
      const double v_curve = curve_speed_limit_mps(li.min_radius_m, v.lateral_accel);
      if (front_to_start <= 0.0) {
        p.desired_speed_mps = std::min(p.desired_speed_mps, std::max(v_curve, 0.5));
      } else if (v.v > v_curve) {
        a_curve = std::min(a_curve,
                           (v_curve * v_curve - v.v * v.v) / (2.0 * std::max(front_to_start, 0.5)));
      }
      // The nearest vehicle ahead along the route.
      if (!leader_found) {
        for (const Entry& e : occupancy[static_cast<std::size_t>(id)]) {
          if (e.vehicle == vi) continue;
          if (k == v.index && (e.s < v.s || (e.s == v.s && vehicles[e.vehicle].id < v.id)))
            continue;
          const Vehicle& o = vehicles[e.vehicle];
          leaders.push_back({offset + e.s - half - o.dim.length / 2.0, o.v});
          leader_found = true;
          break;
        }
      }
      // The stop line.
      if (li.role == LaneRole::kApproach && !v.committed && k == v.index && v.route.size() > 1) {
        if (!v.external && first_uncommitted(vi) && !may_enter(vi)) {
          leaders.push_back({*lane(id).stop_line_s_m - v.s - half, 0.0});
        }
      }
      // Pedestrians on crosswalks ahead.
      for (std::size_t ci : crossings_of_lane[static_cast<std::size_t>(id)]) {
        const double gap = offset + layout.crosswalk_crossings[ci].lane_s_m -
                           layout.config.crosswalk_width_m / 2.0 - 1.0 - half;
        if (gap > 0.0 && gap < lookahead && pedestrian_blocks(ci)) leaders.push_back({gap, 0.0});
      }
      if (li.role == LaneRole::kInternal) add_conflict_leaders(vi, k, offset, leaders);
      offset += len(id);
    }
    // A CAV stops at the end of its route instead of leaving the map.
    if (!v.agent_id.empty() && offset < lookahead) leaders.push_back({offset - half - 1.0, 0.0});

    double a = idm_acceleration(p, v.v, std::nullopt);
    for (const Candidate& c : leaders) {
      a = std::min(a, idm_acceleration(p, v.v, Leader{c.gap, c.speed}));
    }
    a = std::max(std::min(a, a_curve), -kMaxBrakingMps2);
    // Drivers dawdle while cruising, not while pulling away from a stop (one draw either
    // way keeps the random stream independent of the traffic state).
    const double dawdled = imperfect_acceleration(a, v.idm, cfg.imperfection_sigma, rng);
    return v.v > kDawdleMinSpeedMps ? dawdled : a;
  }

  // Inside the junction: occupied crossing zones, vehicles merging ahead, vehicles just
  // ahead on a lane that leaves the same point.
  void add_conflict_leaders(std::size_t vi, std::size_t k, double offset,
                            std::vector<Candidate>& out) const {
    const Vehicle& v = vehicles[vi];
    const double half = v.dim.length / 2.0;
    const LaneId id = v.route[k];
    for (const Conflict& c : info(id).conflicts) {
      switch (c.kind) {
        case ConflictKind::kCrossing: {
          const double gap = offset + c.s_m - c.half_zone_m - half;
          if (gap <= 0.0) break;  // already in the zone: clear it
          for (const Entry& e : occupancy[static_cast<std::size_t>(c.other)]) {
            const Vehicle& o = vehicles[e.vehicle];
            if (e.vehicle != vi &&
                std::abs(e.s - c.other_s_m) < c.half_zone_m + o.dim.length / 2.0) {
              out.push_back({gap, 0.0});
              break;
            }
          }
          break;
        }
        case ConflictKind::kMerge: {
          const double d_v = offset + c.s_m;  // centre to the merge point
          if (d_v <= 0.0) break;
          double best = -kInf;
          const Vehicle* ahead = nullptr;
          for (std::size_t xi = 0; xi < vehicles.size(); ++xi) {
            const Vehicle& x = vehicles[xi];
            if (xi == vi || !in_junction(x)) continue;
            const auto d = route_distance(x, c.other, c.other_s_m);
            if (!d || *d < 0.0) continue;
            const bool closer = *d < d_v || (*d == d_v && x.id < v.id);
            if (closer && *d > best) {
              best = *d;
              ahead = &x;
            }
          }
          if (ahead != nullptr)
            out.push_back({d_v - best - half - ahead->dim.length / 2.0, ahead->v});
          break;
        }
        case ConflictKind::kDiverge: {
          const double pos = -offset;  // centre past the start of both lanes
          for (const Entry& e : occupancy[static_cast<std::size_t>(c.other)]) {
            const Vehicle& o = vehicles[e.vehicle];
            if (e.vehicle == vi || e.s <= pos || e.s - o.dim.length / 2.0 > c.half_zone_m) continue;
            out.push_back({e.s - pos - half - o.dim.length / 2.0, o.v});
            break;
          }
          break;
        }
      }
    }
  }

  // ---- motion -----------------------------------------------------------------------

  void place(Vehicle& v) {
    const map::Polyline& c = lane(v.route[v.index]).centre;
    const double s = std::clamp(v.s, 0.0, c.length_m());
    const map::Point2 p = c.point_at(s);
    const map::Point2 ahead = c.point_at(std::min(s + 1.0, c.length_m()));
    const map::Point2 behind = c.point_at(std::max(s - 1.0, 0.0));
    v.yaw = std::atan2(ahead.y_m - behind.y_m, ahead.x_m - behind.x_m);
    v.x = p.x_m - std::sin(v.yaw) * v.lateral;
    v.y = p.y_m + std::cos(v.yaw) * v.lateral;
  }

  // Returns false when the vehicle has left the map.
  bool advance(Vehicle& v, double dt) {
    double ds;
    if (v.v + v.a * dt < 0.0) {
      ds = v.a < 0.0 ? -v.v * v.v / (2.0 * v.a) : 0.0;
      v.v = 0.0;
    } else {
      ds = v.v * dt + 0.5 * v.a * dt * dt;
      v.v += v.a * dt;
    }
    v.s += ds;
    while (v.s > len(v.route[v.index]) && v.index + 1 < v.route.size()) {
      const LaneId left = v.route[v.index];
      if (info(left).role == LaneRole::kApproach && !v.committed) {
        ++counters.stop_line_overruns;
        v.committed = true;
      }
      v.s -= len(left);
      ++v.index;
    }
    if (info(v.route[v.index]).role == LaneRole::kApproach && !v.committed &&
        v.s + v.dim.length / 2.0 > *lane(v.route[v.index]).stop_line_s_m + 0.5 &&
        v.route.size() > 1) {
      ++counters.stop_line_overruns;
      v.committed = true;
    }
    if (v.s > len(v.route.back()) && v.index + 1 == v.route.size()) {
      if (v.agent_id.empty()) return false;
      v.s = len(v.route.back());
      v.v = 0.0;
    }
    place(v);
    return true;
  }

  // ---- pedestrians ------------------------------------------------------------------

  void place(Pedestrian& p) const {
    const map::Polyline& c = layout.graph.crosswalks()[p.crosswalk].centre;
    const double s = std::clamp(p.s, 0.0, c.length_m());
    const map::Point2 q = c.point_at(s);
    const double heading = c.heading_at(s) + (p.dir > 0 ? 0.0 : std::numbers::pi);
    p.yaw = std::remainder(heading, 2 * std::numbers::pi);
    // Keep right: 0.7 m to the right of the walking direction.
    p.x = q.x_m + std::sin(p.yaw) * 0.7;
    p.y = q.y_m - std::cos(p.yaw) * 0.7;
  }

  // No vehicle on the lane of crossing `cc` is too close to stop for a pedestrian.
  bool lane_safe_for_pedestrian(const CrosswalkCrossing& cc) const {
    const double cw_half = layout.config.crosswalk_width_m / 2.0;
    for (const Vehicle& x : vehicles) {
      const auto d = route_distance(x, cc.lane, cc.lane_s_m);
      if (!d) continue;
      const double half = x.dim.length / 2.0;
      if (*d < -(half + cw_half + 0.5)) continue;  // rear already past
      const double front_gap = *d - half - cw_half - 1.0;
      // Standing before the crosswalk: it sees the pedestrian and can stay standing.
      if (x.v < 0.5 && front_gap > -0.5) continue;
      if (front_gap < x.v * x.v / (2.0 * 2.5) + 4.0) return false;
    }
    return true;
  }

  // Signalised crossroads: a crosswalk is walked while the traffic it crosses has red and
  // the parallel traffic has green long enough left to get across.
  bool walk_signal(const Pedestrian& p) const {
    const LayoutConfig& lc = layout.config;
    if (lc.kind != LayoutKind::kCrossroad || lc.control != JunctionControl::kSignal) return true;
    const int crossed_phase = layout.arms[p.crosswalk].phase;  // crosswalk i crosses arm i
    const double crossing_s = layout.graph.crosswalks()[p.crosswalk].centre.length_m() / p.speed;
    return signal_state(lc.signal, crossed_phase, t) == SignalState::kRed &&
           signal_state(lc.signal, 1 - crossed_phase, t + crossing_s) == SignalState::kGreen &&
           signal_state(lc.signal, 1 - crossed_phase, t) == SignalState::kGreen;
  }

  bool safe_to_start(const Pedestrian& p) const {
    if (!walk_signal(p)) return false;
    const map::CrosswalkId cw = layout.graph.crosswalks()[p.crosswalk].id;
    for (const CrosswalkCrossing& cc : layout.crosswalk_crossings) {
      if (cc.crosswalk == cw && !lane_safe_for_pedestrian(cc)) return false;
    }
    return true;
  }

  // Before stepping onto the band of the next lane, a walking pedestrian checks it again.
  bool may_walk_on(const Pedestrian& p, double next_s) const {
    const map::CrosswalkId cw = layout.graph.crosswalks()[p.crosswalk].id;
    const double band = pedestrian_band();
    for (const CrosswalkCrossing& cc : layout.crosswalk_crossings) {
      if (cc.crosswalk != cw) continue;
      const double along_now = (p.s - cc.crosswalk_s_m) * p.dir;
      const double along_next = (next_s - cc.crosswalk_s_m) * p.dir;
      if (along_now <= -band && along_next > -band && !lane_safe_for_pedestrian(cc)) return false;
    }
    return true;
  }

  void step_pedestrians(double dt) {
    for (Pedestrian& p : pedestrians) {
      if (!p.walking) {
        p.walking = t >= p.ready_at && safe_to_start(p);
        continue;
      }
      double speed = p.speed;
      for (const Pedestrian& o : pedestrians) {
        if (&o == &p || !o.walking || o.crosswalk != p.crosswalk || o.dir != p.dir) continue;
        const double ahead = (o.s - p.s) * p.dir;
        if (ahead > 0.0 && ahead < 1.2)
          speed = std::min(speed, o.speed * (ahead > 0.8 ? 1.0 : 0.0));
      }
      const double next_s = p.s + p.dir * speed * dt;
      if (may_walk_on(p, next_s)) p.s = next_s;
    }
    const auto before = pedestrians.size();
    std::erase_if(pedestrians, [&](const Pedestrian& p) {
      const double l = layout.graph.crosswalks()[p.crosswalk].centre.length_m();
      return p.dir > 0 ? p.s > l - 0.5 : p.s < 0.5;
    });
    counters.pedestrians_finished += before - pedestrians.size();
    for (Pedestrian& p : pedestrians) place(p);
  }

  bool spot_free(std::size_t crosswalk, int dir, double s) const {
    for (const Pedestrian& o : pedestrians) {
      if (o.crosswalk == crosswalk && o.dir == dir && std::abs(o.s - s) < 1.2) return false;
    }
    return true;
  }

  void spawn_pedestrian() {
    const auto& cws = layout.graph.crosswalks();
    if (cws.empty()) return;
    const auto ci =
        static_cast<std::size_t>(uniform(0.0, static_cast<double>(cws.size()))) % cws.size();
    const int dir = uniform(0.0, 1.0) < 0.5 ? 1 : -1;
    const double s = dir > 0 ? 0.5 : cws[ci].centre.length_m() - 0.5;
    const double speed =
        std::clamp(std::normal_distribution<double>(cfg.pedestrian_speed_mps,
                                                    cfg.pedestrian_speed_stddev_mps)(rng),
                   0.6, 2.2);
    const double height = uniform(1.55, 1.9);
    if (!spot_free(ci, dir, s)) return;
    const double dwell = uniform(kKerbDwellMinS, kKerbDwellMaxS);
    Pedestrian p{next_id++, ci, dir, s, speed, false, t + dwell, {0.6, 0.6, height}, 0, 0, 0};
    place(p);
    pedestrians.push_back(p);
    ++counters.pedestrians_spawned;
  }

  // ---- spawning ---------------------------------------------------------------------

  // Room on `lane_id` for a vehicle centred at s moving at `speed` (IDM-safe gaps to the
  // vehicles ahead and behind).
  std::optional<double> safe_speed_at(LaneId lane_id, double s, const Vehicle& v,
                                      double speed) const {
    for (const Vehicle& o : vehicles) {
      const auto d = route_distance(o, lane_id, s);  // o's centre to the spot (negative: o ahead)
      if (!d) {
        continue;
      }
      const double gap_ahead = -*d - (o.dim.length + v.dim.length) / 2.0;
      if (*d < 0.0) {
        if (gap_ahead < v.idm.min_gap_m + 1.0) return std::nullopt;
        speed = std::min(speed, o.v);
        if (gap_ahead < desired_gap_m(v.idm, speed, speed - o.v) + 2.0) {
          speed = std::max(0.0, (gap_ahead - v.idm.min_gap_m - 2.0) / v.idm.time_headway_s);
        }
      } else {
        const double gap_behind = *d - (o.dim.length + v.dim.length) / 2.0;
        if (gap_behind < desired_gap_m(o.idm, o.v, o.v - speed) + 2.0) return std::nullopt;
      }
    }
    return speed;
  }

  bool insert(Vehicle v, std::vector<LaneId> route, std::size_t index, double s, double speed) {
    v.route = std::move(route);
    v.index = index;
    v.s = s;
    const auto ok = safe_speed_at(v.route[index], s, v, speed);
    if (!ok) return false;
    v.v = *ok;
    place(v);
    vehicles.push_back(std::move(v));
    ++counters.vehicles_spawned;
    return true;
  }

  std::vector<LaneId> full_route(int from, int to) const {
    std::vector<LaneId> r{layout.arms[static_cast<std::size_t>(from)].approach_lane};
    for (LaneId id : layout.route(from, to)) r.push_back(id);
    return r;
  }

  void spawn_vehicles(double dt) {
    for (std::size_t a = 0; a < layout.arms.size(); ++a) {
      const double draw = uniform(0.0, 1.0);
      if (static_cast<int>(vehicles.size()) >= vehicle_target) continue;
      if (draw >= cfg.arrival_rate_per_arm_hz * dt) continue;
      Vehicle v = make_vehicle(draw_vehicle_class());
      const int to = draw_destination(static_cast<int>(a));
      const double s = v.dim.length / 2.0 + 0.5;
      const double speed = v.idm.desired_speed_mps;
      if (!insert(std::move(v), full_route(static_cast<int>(a), to), 0, s, speed)) {
        --next_id;  // the id was never used
      }
    }
  }

  void populate() {
    const LaneId none = 0;
    // Slots on every approach (well behind the stop line) and exit, round robin by arm.
    std::vector<std::pair<LaneId, double>> cursor;  // lane, next free centre s (decreasing)
    for (const Arm& arm : layout.arms) {
      cursor.push_back({arm.approach_lane, *lane(arm.approach_lane).stop_line_s_m - 40.0});
      cursor.push_back({arm.exit_lane, len(arm.exit_lane) - 8.0});
    }
    bool progress = true;
    while (static_cast<int>(vehicles.size()) < vehicle_target && progress) {
      progress = false;
      for (auto& [lane_id, next_s] : cursor) {
        if (static_cast<int>(vehicles.size()) >= vehicle_target || lane_id == none) continue;
        Vehicle v = make_vehicle(draw_vehicle_class());
        const double speed = v.idm.desired_speed_mps * uniform(0.7, 1.0);
        const double headway = uniform(1.6, 4.0);
        const double s = next_s - v.dim.length / 2.0;
        if (s < v.dim.length / 2.0 + 1.0) {
          lane_id = none;
          --next_id;
          continue;
        }
        const double used = v.dim.length + v.idm.min_gap_m + speed * headway;
        const LaneInfo& li = info(lane_id);
        std::vector<LaneId> route = li.role == LaneRole::kApproach
                                        ? full_route(li.arm, draw_destination(li.arm))
                                        : std::vector<LaneId>{lane_id};
        if (insert(std::move(v), std::move(route), 0, s, speed)) {
          progress = true;
        } else {
          --next_id;
        }
        next_s -= used;
      }
    }
    std::sort(vehicles.begin(), vehicles.end(),
              [](const Vehicle& a, const Vehicle& b) { return a.id < b.id; });
    for (int i = 0; i < pedestrian_target; ++i) spawn_pedestrian();
    rebuild_occupancy();
  }

  void step() {
    const double dt = cfg.step_s;
    rebuild_occupancy();
    for (std::size_t i = 0; i < vehicles.size(); ++i) {
      if (!vehicles[i].external) vehicles[i].a = acceleration(i);
    }
    std::vector<Vehicle> kept;
    kept.reserve(vehicles.size());
    for (Vehicle& v : vehicles) {
      if (v.external || advance(v, dt)) {
        kept.push_back(std::move(v));
      } else {
        ++counters.vehicles_finished;
      }
    }
    vehicles = std::move(kept);
    step_pedestrians(dt);
    t += dt;
    spawn_vehicles(dt);
    if (static_cast<int>(pedestrians.size()) < pedestrian_target &&
        uniform(0.0, 1.0) < 0.5 * dt * static_cast<double>(layout.graph.crosswalks().size())) {
      spawn_pedestrian();
    }
  }
};

TrafficSim::TrafficSim(const Layout& layout, TrafficConfig config, std::uint64_t seed)
    : impl_(std::make_unique<Impl>(layout, std::move(config), seed)) {}
TrafficSim::~TrafficSim() = default;

void TrafficSim::populate() { impl_->populate(); }
void TrafficSim::step() { impl_->step(); }
void TrafficSim::run_until(double t_s) {
  while (impl_->t < t_s - 1e-9) impl_->step();
}
double TrafficSim::time_s() const { return impl_->t; }
const TrafficCounters& TrafficSim::counters() const { return impl_->counters; }
const Layout& TrafficSim::layout() const { return impl_->layout; }

std::optional<std::uint32_t> TrafficSim::add_vehicle(const VehicleRequest& r, std::string* error) {
  Impl& m = *impl_;
  auto fail = [&](std::string msg) -> std::optional<std::uint32_t> {
    if (error != nullptr) *error = std::move(msg);
    return std::nullopt;
  };
  const int from = m.layout.arm_index(r.from_arm);
  const int to = m.layout.arm_index(r.to_arm);
  std::string arms;
  for (const Arm& a : m.layout.arms) arms += (arms.empty() ? "" : ", ") + a.name;
  if (from < 0)
    return fail(concat("from_arm: unknown arm \"", r.from_arm, "\" (this layout has ", arms, ")"));
  if (to < 0)
    return fail(concat("to_arm: unknown arm \"", r.to_arm, "\" (this layout has ", arms, ")"));
  if (m.layout.route(from, to).empty()) {
    return fail(concat("to_arm: no route from ", r.from_arm, " to ", r.to_arm));
  }
  const LaneId approach = m.layout.arms[static_cast<std::size_t>(from)].approach_lane;
  const double stop_s = *m.lane(approach).stop_line_s_m;
  if (!(r.distance_to_stop_line_m > 0.0 && r.distance_to_stop_line_m + r.length_m < stop_s)) {
    return fail(concat("distance_to_stop_line_m: must be in (0, ", stop_s - r.length_m, "] (got ",
                       r.distance_to_stop_line_m, ")"));
  }
  for (double d : {r.length_m, r.width_m, r.height_m}) {
    if (!(std::isfinite(d) && d > 0.0 && d < 30.0))
      return fail("length_m/width_m/height_m: must be in (0, 30)");
  }
  Impl::Vehicle v = m.make_vehicle(msg::ObjectClass::kCar);
  v.agent_id = r.agent_id;
  v.dim = {r.length_m, r.width_m, r.height_m};
  const double s = stop_s - r.distance_to_stop_line_m - r.length_m / 2.0;
  // Clear the spot: remove the vehicles on the approach from kClearBehindM behind it to
  // kClearAheadM ahead of it (followers close behind could not brake for it).
  std::erase_if(m.vehicles, [&](const Impl::Vehicle& o) {
    if (!o.agent_id.empty() || o.route[o.index] != approach) return false;
    return o.s > s - kClearBehindM && o.s < s + kClearAheadM;
  });
  const std::vector<LaneId> route = m.full_route(from, to);
  const double speed = r.speed_mps.value_or(v.idm.desired_speed_mps);
  if (!m.insert(std::move(v), route, 0, s, speed)) return fail("no safe room on the approach");
  std::sort(m.vehicles.begin(), m.vehicles.end(),
            [](const Impl::Vehicle& a, const Impl::Vehicle& b) { return a.id < b.id; });
  m.rebuild_occupancy();
  return m.next_id - 1;
}

bool TrafficSim::set_external_state(std::uint32_t id, double x_m, double y_m, double yaw_rad,
                                    double speed_mps) {
  Impl& m = *impl_;
  for (Impl::Vehicle& v : m.vehicles) {
    if (v.id != id) continue;
    const std::size_t last = std::min(v.index + 2, v.route.size() - 1);
    for (std::size_t k = v.index; k <= last; ++k) {
      const map::Projection p = m.lane(v.route[k]).centre.project({x_m, y_m});
      if (p.s_m >= 0.0 && p.s_m <= m.len(v.route[k]) + 1e-6) {
        v.index = k;
        v.s = p.s_m;
        break;
      }
    }
    if (v.index > 0 || m.info(v.route[v.index]).role != LaneRole::kApproach) v.committed = true;
    v.a = (speed_mps - v.v) / m.cfg.step_s;
    v.v = speed_mps;
    v.x = x_m;
    v.y = y_m;
    v.yaw = yaw_rad;
    v.external = true;
    return true;
  }
  return false;
}

std::vector<ParticipantState> TrafficSim::participants() const {
  const Impl& m = *impl_;
  std::vector<ParticipantState> out;
  out.reserve(m.vehicles.size() + m.pedestrians.size());
  for (const Impl::Vehicle& v : m.vehicles) {
    out.push_back({v.id, v.cls, v.agent_id, v.x, v.y, v.yaw, v.v, v.a, v.dim.length, v.dim.width,
                   v.dim.height, v.route[v.index], v.s, v.lateral});
  }
  for (const Impl::Pedestrian& p : m.pedestrians) {
    out.push_back({p.id,
                   msg::ObjectClass::kPedestrian,
                   {},
                   p.x,
                   p.y,
                   p.yaw,
                   p.walking ? p.speed : 0.0,
                   0.0,
                   p.dim.length,
                   p.dim.width,
                   p.dim.height,
                   0,
                   p.s,
                   0.0});
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  return out;
}

}  // namespace cooperrisk::sim
