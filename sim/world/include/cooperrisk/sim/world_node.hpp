#pragma once
// The world node: publishes v2x/clock and v2x/ground_truth from a WorldSource in sim
// time at a fixed rate; optionally in lock-step with other nodes (it waits until each
// has reported the last tick before it publishes the next), and optionally in closed
// loop (CAVs follow their v2x/plan through a kinematic bicycle).
//
// Lock-step protocol: a node that is listed in lock_step_nodes publishes, after it has
// processed the Clock of tick k, a Status with node_name = its name and a counter named
// "tick" with value k (see report_tick()). While waiting, the world publishes the last
// tick again every lock_step_resend_s, so a report is never lost for good.
// Threading: one thread calls publish_next_tick()/run_world() and spins the bus.

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cooperrisk/bus/bus.hpp"
#include "cooperrisk/sim/world_source.hpp"

namespace cooperrisk::sim {

struct WorldNodeConfig {
  std::string node_name = "world";
  /// Ticks per second of sim time.
  double rate_hz = 10.0;
  /// Nodes that must report every tick before the next one is published (lock-step).
  std::vector<std::string> lock_step_nodes;
  /// How long to wait for lock-step reports before giving up [s, wall time].
  double lock_step_timeout_s = 30.0;
  /// While waiting for lock-step reports, publish the last tick again this often [s].
  double lock_step_resend_s = 0.5;
  /// Across processes: before tick 0, wait until the v2x/status writers of as many
  /// participants as there are lock-step nodes have matched, then this long more, so
  /// that the nodes have discovered each other too; data a node writes before a reader
  /// has matched it is not delivered (volatile topics) [s, wall]. 0 = start at once.
  double lock_step_settle_s = 0.0;
  /// CAVs follow their plans (closed loop); otherwise the source moves them (open loop).
  bool closed_loop = false;
  double wheelbase_m = 2.8;
  /// A plan older than this [s, sim time] is stale: the CAV brakes at fallback_decel.
  double plan_timeout_s = 0.5;
  double fallback_decel_mps2 = 3.0;

  template <class V>
  void visit_config(V& v) {
    v("node_name", node_name, "name in v2x/status");
    v("rate_hz", rate_hz, "ticks per second of sim time");
    v("lock_step_nodes", lock_step_nodes, "nodes that must report each tick (lock-step)");
    v("lock_step_timeout_s", lock_step_timeout_s, "wall-time wait for lock-step reports [s]");
    v("lock_step_resend_s", lock_step_resend_s,
      "re-publish the last tick this often while waiting [s]");
    v("lock_step_settle_s", lock_step_settle_s,
      "before tick 0: every node's status writer matched, then wait this long [s]; 0 = no");
    v("closed_loop", closed_loop, "CAVs follow v2x/plan (kinematic bicycle)");
    v("wheelbase_m", wheelbase_m, "closed loop: CAV wheelbase [m]");
    v("plan_timeout_s", plan_timeout_s, "closed loop: plans older than this are stale [s]");
    v("fallback_decel_mps2", fallback_decel_mps2, "closed loop: braking without a fresh plan");
  }
};

/// Checks ranges; empty if fine, else "world.<key>: ...".
[[nodiscard]] std::string validate(const WorldNodeConfig& config);

/// Fills `status` as a lock-step report of tick `tick` (node_name must be set).
void report_tick(msg::Status& status, std::uint64_t tick);
/// The tick a Status reports (its "tick" counter), if it is a lock-step report.
[[nodiscard]] std::optional<std::uint64_t> reported_tick(const msg::Status& status);

struct WorldCounters {
  std::uint64_t ticks = 0;
  std::uint64_t plans_received = 0;
  std::uint64_t plans_applied = 0;     ///< CAV-ticks moved by a fresh plan
  std::uint64_t stale_plan_ticks = 0;  ///< CAV-ticks with no fresh plan (fallback braking)
  std::uint64_t republished = 0;  ///< ticks published again while waiting for peers
};

class WorldNode {
 public:
  WorldNode(bus::Bus& bus, WorldSource& source, WorldNodeConfig config);

  /// Tick 0 publishes the source as it is (t = 0); tick k advances it to k / rate_hz
  /// (in closed loop, first moving the CAVs along their plans) and publishes Clock,
  /// GroundTruth and the node's Status.
  void publish_next_tick();
  /// Publishes the last tick's Clock, GroundTruth and Status again (unchanged). Lock-step
  /// peers that joined late, or whose first sample was lost during discovery, get it.
  void republish_last_tick();
  /// True when every lock-step node has reported the last published tick (always true
  /// without lock-step nodes).
  [[nodiscard]] bool peers_caught_up() const;
  /// v2x/status writers matched by the node's reader (its own may count): how many
  /// participants it has discovered.
  [[nodiscard]] std::uint32_t matched_status_writers() const {
    return status_sub_.status().matched;
  }
  /// Sim time of the next tick [s].
  [[nodiscard]] double next_tick_time_s() const;
  [[nodiscard]] const WorldCounters& counters() const { return counters_; }
  [[nodiscard]] const WorldNodeConfig& config() const { return config_; }

 private:
  void apply_plans(double t_from_s, double t_to_s);

  bus::Bus& bus_;
  WorldSource& source_;
  WorldNodeConfig config_;
  bus::Publisher<msg::Clock> clock_pub_;
  bus::Publisher<msg::GroundTruth> truth_pub_;
  bus::Publisher<msg::Status> status_pub_;
  bus::Subscription<msg::Status> status_sub_;
  bus::Subscription<msg::Plan> plan_sub_;
  std::map<std::string, std::uint64_t> reported_;  // lock-step node -> last tick reported
  std::map<std::string, msg::Plan> plans_;         // ego id -> latest plan
  std::uint64_t next_tick_ = 0;
  msg::Clock last_clock_;
  msg::GroundTruth last_truth_;
  msg::Status last_status_;
  WorldCounters counters_;
};

struct RunOptions {
  /// Sim seconds per wall second; 0 = as fast as the peers allow.
  double real_time_factor = 0.0;
  /// Asked before every tick and while waiting for lock-step peers or the pacing;
  /// return false to stop early (the run is then ok, ending at the last tick published).
  std::function<bool()> keep_running;
};

struct RunResult {
  bool ok = true;
  /// Why the run stopped early, e.g. "lock-step: no tick report from fusion after 30 s".
  std::string error;
  double wall_time_s = 0.0;
};

/// Publishes ticks up to `duration_s` of sim time (or the source's end), spinning the
/// bus between them, waiting for lock-step peers (before tick 0 for lock_step_settle_s,
/// after the last tick for its reports) and pacing to real_time_factor.
[[nodiscard]] RunResult run_world(bus::Bus& bus, WorldNode& node, WorldSource& source,
                                  double duration_s, const RunOptions& options);

}  // namespace cooperrisk::sim
