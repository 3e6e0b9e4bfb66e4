#pragma once
// Microscopic traffic at one built-in junction: vehicles (cars, trucks, buses, cyclists)
// follow lane routes with IDM car following, slow for curves (lateral-acceleration cap),
// obey signals and stop signs, accept gaps before unprotected turns and roundabout
// entries, keep intersection conflict zones exclusive, stop for pedestrians; pedestrians
// cross on crosswalks when no vehicle is too close. Drivers differ (parameter spread) and
// dawdle (SUMO-like imperfection), so the same approach can go straight, turn or yield.
//
// Frame and units: the layout's map frame (metres, x east, y north), seconds, m/s.
// Determinism: the same layout, config and seed give bit-identical states on every run
// (one std::mt19937_64 drives every random draw; participants are updated in id order).
// Threading: not thread-safe; one TrafficSim per thread.

#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "cooperrisk/msg/geometry.hpp"
#include "cooperrisk/sim/idm.hpp"
#include "cooperrisk/sim/layout.hpp"

namespace cooperrisk::sim {

/// Shares of the participant classes (normalised by their sum).
struct TrafficMix {
  double car = 0.81;
  double truck = 0.05;
  double bus = 0.03;
  double cyclist = 0.04;
  double pedestrian = 0.07;

  template <class V>
  void visit_config(V& v) {
    v("car", car, "share of cars");
    v("truck", truck, "share of trucks");
    v("bus", bus, "share of buses");
    v("cyclist", cyclist, "share of cyclists");
    v("pedestrian", pedestrian, "share of pedestrians (on crosswalks)");
  }
};

struct TrafficConfig {
  /// Most participants present at once (vehicles arrive at the map edges with
  /// arrival_rate_per_arm_hz; pedestrians, their share of this, at the crosswalk ends).
  /// Up to 150.
  int target_participants = 40;
  TrafficMix mix;
  DriverSpread drivers;
  /// SUMO-like dawdling sigma in [0, 1] (imperfect_acceleration).
  double imperfection_sigma = 0.5;
  /// Shares of left and right turns where both exist (the rest go straight); where a
  /// movement is missing its share goes to the others.
  double left_turn_share = 0.25;
  double right_turn_share = 0.25;
  /// Lateral acceleration drivers accept in curves, uniform per driver [m/s^2].
  double lateral_accel_min_mps2 = 2.0;
  double lateral_accel_max_mps2 = 3.0;
  /// Critical gap for unprotected left turns, uniform per driver [s].
  double critical_gap_left_min_s = 4.0;
  double critical_gap_left_max_s = 5.0;
  /// Critical gap for the other yielding movements (minor-road right turns, roundabout
  /// entries), uniform per driver [s].
  double critical_gap_other_min_s = 3.0;
  double critical_gap_other_max_s = 3.5;
  /// Time a vehicle stands at a stop sign before it may go [s].
  double stop_sign_wait_s = 1.0;
  /// Pedestrian walking speed N(mean, stddev), clamped to [0.6, 2.2] m/s.
  double pedestrian_speed_mps = 1.3;
  double pedestrian_speed_stddev_mps = 0.15;
  /// Demand: vehicles arriving at the map edge of every arm [1/s] (Poisson; 0.15/s is
  /// 540 veh/h). An arrival is dropped while target_participants are present or while the
  /// arm's entry is occupied (the queue has backed up to the map edge).
  double arrival_rate_per_arm_hz = 0.15;
  /// Integration step [s].
  double step_s = 0.05;

  template <class V>
  void visit_config(V& v) {
    v("target_participants", target_participants, "most participants present (<= 150)");
    v("mix", mix, "shares of the participant classes");
    v("drivers", drivers, "IDM driver population");
    v("imperfection_sigma", imperfection_sigma, "driver dawdling sigma in [0, 1]");
    v("left_turn_share", left_turn_share, "share of left turns");
    v("right_turn_share", right_turn_share, "share of right turns");
    v("lateral_accel_min_mps2", lateral_accel_min_mps2, "lowest accepted lateral acceleration");
    v("lateral_accel_max_mps2", lateral_accel_max_mps2, "highest accepted lateral acceleration");
    v("critical_gap_left_min_s", critical_gap_left_min_s, "left-turn critical gap, low end [s]");
    v("critical_gap_left_max_s", critical_gap_left_max_s, "left-turn critical gap, high end [s]");
    v("critical_gap_other_min_s", critical_gap_other_min_s, "other yielding gap, low end [s]");
    v("critical_gap_other_max_s", critical_gap_other_max_s, "other yielding gap, high end [s]");
    v("stop_sign_wait_s", stop_sign_wait_s, "standstill time at a stop sign [s]");
    v("pedestrian_speed_mps", pedestrian_speed_mps, "mean walking speed [m/s]");
    v("pedestrian_speed_stddev_mps", pedestrian_speed_stddev_mps, "walking speed std dev [m/s]");
    v("arrival_rate_per_arm_hz", arrival_rate_per_arm_hz, "vehicle arrivals per arm [1/s]");
    v("step_s", step_s, "integration step [s]");
  }
};

/// Checks ranges; empty if fine, else "traffic.<key>: ..." naming the first bad key.
[[nodiscard]] std::string validate(const TrafficConfig& config);

/// One participant as the world sees it.
struct ParticipantState {
  std::uint32_t id = 0;
  msg::ObjectClass object_class = msg::ObjectClass::kCar;
  /// Non-empty for a V2X agent (a CAV).
  std::string agent_id;
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
  double speed_mps = 0.0;
  /// Longitudinal acceleration of the last step [m/s^2].
  double accel_mps2 = 0.0;
  double length_m = 0.0;
  double width_m = 0.0;
  double height_m = 0.0;
  /// Vehicles: the lane the centre is on and the arc length along it; 0 for pedestrians.
  map::LaneId lane_id = 0;
  double s_m = 0.0;
  /// Signed distance of the centre from the lane centre line [m] (cyclists keep right).
  double lateral_m = 0.0;
};

/// A vehicle placed by the scenario, e.g. a CAV on a named route.
struct VehicleRequest {
  std::string agent_id;
  std::string from_arm;
  std::string to_arm;
  /// Distance of the vehicle's front from the approach's stop line [m], > 0.
  double distance_to_stop_line_m = 60.0;
  double length_m = 4.8;
  double width_m = 1.85;
  double height_m = 1.5;
  /// Initial speed; capped by the vehicle ahead. Empty: the driver's desired speed.
  std::optional<double> speed_mps;
};

struct TrafficCounters {
  std::uint64_t vehicles_spawned = 0;
  std::uint64_t pedestrians_spawned = 0;
  std::uint64_t vehicles_finished = 0;
  std::uint64_t pedestrians_finished = 0;
  /// Steps in which a vehicle crossed its stop line without permission (should stay 0).
  std::uint64_t stop_line_overruns = 0;
};

class TrafficSim {
 public:
  /// `config` must pass validate(); `layout` must outlive the simulation.
  TrafficSim(const Layout& layout, TrafficConfig config, std::uint64_t seed);
  ~TrafficSim();
  TrafficSim(const TrafficSim&) = delete;
  TrafficSim& operator=(const TrafficSim&) = delete;

  /// Fills the approach and exit lanes with moving vehicles up to the target (no one in
  /// the junction yet). Call once before stepping.
  void populate();
  /// Advances by config.step_s.
  void step();
  /// Steps until time_s() >= t_s.
  void run_until(double t_s);

  /// Places a vehicle on a route, removing vehicles too close to its spot. Returns its
  /// id, or an error message naming the bad field.
  [[nodiscard]] std::optional<std::uint32_t> add_vehicle(const VehicleRequest& request,
                                                         std::string* error);
  /// Drives vehicle `id` from outside (closed loop): the simulation stops moving it and
  /// maps the given pose onto its route so others can react. False for an unknown id.
  bool set_external_state(std::uint32_t id, double x_m, double y_m, double yaw_rad,
                          double speed_mps);

  [[nodiscard]] double time_s() const;
  /// Every participant, ascending id.
  [[nodiscard]] std::vector<ParticipantState> participants() const;
  [[nodiscard]] const TrafficCounters& counters() const;
  [[nodiscard]] const Layout& layout() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cooperrisk::sim
