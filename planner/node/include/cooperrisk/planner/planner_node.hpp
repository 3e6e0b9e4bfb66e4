#pragma once
// The planner node: one per CAV. At every world tick it plans the ego's trajectory with
// the risk-aware MPC over the ego's newest risk map (or the analytic field of its newest
// predictions) along each route candidate, and publishes the chosen route's Plan.
//
// Topics in:  v2x/risk_map (RiskMap of this ego; risk_input = map),
//             v2x/predictions (PredictionSet of this ego; risk_input = analytic),
//             v2x/ground_truth (the tick, and the ego's own pose and speed: a vehicle
//             knows its own state; in simulation the world publishes it),
//             v2x/status (the awaited risk nodes' tick reports).
// Topics out: v2x/plan (Plan keyed by ego id), v2x/status (solve time, iterations,
//             counters and the lock-step report of the tick, sim/world_node.hpp).
//
// Plan: stamped with the tick; states every mpc.dt_s from the ego's state at the tick
// (t_s = 0) in the path frame and the world frame, the controls between them, the cost
// terms ("risk", "tracking", "effort", "total") and, with plan_all_routes, the total of
// every candidate route ("route.<name>"). status = PLAN_OK, or PLAN_FALLBACK: no risk
// input newer than max_input_age_s [s, sim time] has arrived (deadline missed, risk
// service down) or the newest one was malformed: a comfortable stop along the route at
// fallback_decel_mps2. Planning resumes with the next fresh input. PLAN_FAILED: the ego
// is not in the ground truth (nothing is published then; counted).
// Maps: the grid's frame is RiskMap::ego_pose; maps hold their last step beyond 3 s
// (planner/mpc README). Non-finite cells count as maximum risk (RiskMapField).
//
// Ticks (lock-step): with `wait_for` listing the risk node(s), tick k is planned once each
// has reported tick k (their input for k has then been published) or wait_timeout_s
// passed (counted); without, as soon as its ground truth arrives. Over DDS a report can
// overtake the input it announces (samples are ordered per topic only): with
// await_input_s > 0 the tick then also waits up to that long for the ego's input stamped
// with the tick (counted in input_wait_timeouts when it does not come). In one process the
// input is delivered before the report, so the default 0 waits for nothing.
// Threading: one thread spins the bus and calls poll(); callbacks do the work.

#include <array>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cooperrisk/bus/acknowledgments.hpp"
#include "cooperrisk/bus/bus.hpp"
#include "cooperrisk/map/lane_graph.hpp"
#include "cooperrisk/msg/messages.hpp"
#include "cooperrisk/planner/mpc.hpp"
#include "cooperrisk/planner/routes.hpp"
#include "cooperrisk/risk/risk_config.hpp"

namespace cooperrisk::planner {

/// What the MPC's risk term reads.
enum class RiskInput : std::uint8_t {
  kMap,       ///< the received RiskMap (the contract between processes)
  kAnalytic,  ///< the risk field at the plan's own points, from the received predictions
};
constexpr auto enum_names(RiskInput /*unused*/) {
  return std::array{std::pair{RiskInput::kMap, std::string_view("map")},
                    std::pair{RiskInput::kAnalytic, std::string_view("analytic")}};
}

struct PlannerNodeConfig {
  std::string node_name = "planner";
  /// The CAV this planner drives (required).
  std::string ego_id;
  /// The scenario file whose lane graph gives the routes, and whose agent entry of
  /// ego_id gives the configured route. Relative to the config file. Empty = no map:
  /// the path is a straight line along the ego's heading.
  std::string scenario;
  /// Route to drive by candidate name ("straight", "left", "right"); empty = the
  /// scenario's route of the ego (else the first candidate).
  std::string route;
  /// Plan every candidate route each tick and report their costs.
  bool plan_all_routes = true;
  RiskInput risk_input = RiskInput::kMap;
  /// Risk input older than this at a tick is stale: fallback [s, sim time].
  double max_input_age_s = 1.0;
  double fallback_decel_mps2 = 2.0;
  /// Path length of the route candidates ahead of the ego [m].
  double route_distance_m = 120.0;
  std::vector<std::string> wait_for;
  double wait_timeout_s = 10.0;
  /// Lock-step over DDS: after the reports, wait this long for the tick's own input [s, wall].
  double await_input_s = 0.0;
  std::string risk_map_topic = "v2x/risk_map";
  std::string predictions_topic = "v2x/predictions";
  std::string plan_topic = "v2x/plan";
  MpcConfig mpc;
  /// The field of risk_input = analytic (the risk service's settings).
  risk::RiskFieldConfig risk;

  template <class V>
  void visit_config(V& v) {
    v("node_name", node_name, "name in v2x/status");
    v.required("ego_id", ego_id, "the CAV this planner drives");
    v("scenario", scenario, "scenario file (lane graph, the ego's route); empty = none");
    v("route", route, "candidate to drive (straight, left, right); empty = the scenario's");
    v("plan_all_routes", plan_all_routes, "plan every candidate route and report its cost");
    v("risk_input", risk_input, "map (received RiskMap) or analytic (field of predictions)");
    v("max_input_age_s", max_input_age_s, "older risk input means fallback [s]");
    v("fallback_decel_mps2", fallback_decel_mps2, "fallback stop deceleration [m/s^2]");
    v("route_distance_m", route_distance_m, "route candidates' length ahead [m]");
    v("wait_for", wait_for, "risk nodes whose tick reports each tick waits for (lock-step)");
    v("wait_timeout_s", wait_timeout_s, "wall-clock wait for them [s]");
    v("await_input_s", await_input_s,
      "then wait this long for the tick's own risk input (DDS; 0 = not) [s]");
    v("risk_map_topic", risk_map_topic, "input: RiskMap per ego");
    v("predictions_topic", predictions_topic, "input: PredictionSet per ego (analytic)");
    v("plan_topic", plan_topic, "output: Plan per ego");
    v("mpc", mpc, "the MPC (Eq. 11-20)");
    v("risk", risk, "risk field of risk_input = analytic");
  }
};

/// Checks the whole config; nullopt if fine, else a message naming the key.
[[nodiscard]] std::optional<std::string> validate(const PlannerNodeConfig& config);

struct PlannerNodeCounters {
  std::uint64_t ticks = 0;
  std::uint64_t plans = 0;             ///< Plans published (fallbacks included)
  std::uint64_t fallbacks = 0;         ///< of them PLAN_FALLBACK
  std::uint64_t inputs = 0;            ///< risk maps / prediction sets of this ego received
  std::uint64_t inputs_rejected = 0;   ///< malformed ones (the field names why)
  std::uint64_t non_finite_cells = 0;  ///< map cells taken as maximum risk
  std::uint64_t ego_missing = 0;       ///< ticks without the ego in the ground truth
  std::uint64_t no_route = 0;          ///< ticks planned on the straight fallback path
  std::uint64_t wait_timeouts = 0;
  std::uint64_t input_wait_timeouts = 0;  ///< ticks planned without their own input
  std::uint64_t iterations = 0;  ///< gradient iterations, all routes
  double solve_s_sum = 0.0;
  double solve_s_max = 0.0;
};

class PlannerNode {
 public:
  /// `lanes` (or nullptr) must outlive the node; `preferred_lanes` is the scenario's
  /// route of the ego (route choice). Throws std::invalid_argument for a bad config.
  PlannerNode(bus::Bus& bus, const PlannerNodeConfig& config, const map::LaneGraph* lanes,
              std::set<map::LaneId> preferred_lanes = {});
  ~PlannerNode();
  PlannerNode(const PlannerNode&) = delete;
  PlannerNode& operator=(const PlannerNode&) = delete;

  /// Plans a tick that has waited longer than wait_timeout_s; call after every spin.
  void poll();

  /// Plans for the ego at `truth` (its tick); what the node does once a tick is ready.
  /// Returns the published plan, or nullopt if the ego is not in `truth`.
  std::optional<msg::Plan> plan_tick(const msg::GroundTruth& truth);

  [[nodiscard]] const PlannerNodeCounters& counters() const { return counters_; }
  [[nodiscard]] std::optional<std::uint64_t> last_tick() const { return last_tick_; }
  [[nodiscard]] const PlannerNodeConfig& config() const { return config_; }

  /// Waits until every reliable subscriber acknowledged what the node published (its last
  /// outputs and tick report), at most `timeout`; call before the process exits.
  bool flush(std::chrono::nanoseconds timeout) {
    return bus::wait_for_acknowledgments(timeout, plan_pub_, status_pub_);
  }

 private:
  struct Input;
  struct Pending {
    msg::GroundTruth truth;
    std::chrono::steady_clock::time_point since;
    /// When every awaited report was in (then the tick waits for its own input).
    std::optional<std::chrono::steady_clock::time_point> reports_in;
  };
  [[nodiscard]] bool has_input_of(std::int64_t stamp_ns) const;
  void on_map(const msg::RiskMap& map);
  void on_predictions(const msg::PredictionSet& set);
  void note_problem(std::string problem);
  void on_ground_truth(const msg::GroundTruth& truth);
  void on_status(const msg::Status& status);
  void report_if_ready();
  void finish(const msg::GroundTruth& truth);
  void publish_status(std::int64_t stamp_ns, std::uint64_t tick);

  bus::Bus& bus_;
  PlannerNodeConfig config_;
  const map::LaneGraph* lanes_;
  std::set<map::LaneId> preferred_lanes_;
  MpcPlanner mpc_;
  std::unique_ptr<Input> input_;                      // the newest risk input of the ego
  std::map<std::string, std::vector<Control>> warm_;  // route name -> last controls
  std::int64_t warm_stamp_ns_ = 0;
  std::optional<Control> applied_;  // the first control of the last plan published
  std::map<std::string, std::uint64_t, std::less<>> awaited_;  // node -> newest tick
  std::optional<Pending> pending_;
  std::optional<std::uint64_t> last_tick_;
  std::string problem_;
  double last_solve_s_ = 0.0;
  msg::Status last_status_;
  PlannerNodeCounters counters_;
  bus::Publisher<msg::Plan> plan_pub_;
  bus::Publisher<msg::Status> status_pub_;
  bus::Subscription<msg::RiskMap> map_sub_;
  bus::Subscription<msg::PredictionSet> predictions_sub_;
  bus::Subscription<msg::GroundTruth> truth_sub_;
  bus::Subscription<msg::Status> status_sub_;
};

}  // namespace cooperrisk::planner
