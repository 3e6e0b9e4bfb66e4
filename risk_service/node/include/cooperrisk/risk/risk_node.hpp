#pragma once
// The risk node: the risk service's wiring. For every ego view (a FusedObjects from the
// fusion server: tracked objects in the ego frame) it predicts the objects' futures with
// a Predictor over the scenario's lane graph, publishes them as a PredictionSet, builds
// the ego's temporal risk maps (RiskMapBuilder, paper Eq. 10) and publishes them as a
// RiskMap. Both are keyed by ego id and carry the view's stamp and capture stamp.
//
// Topics in:  v2x/fused_objects (the views, one per ego and fusion tick),
//             v2x/ground_truth (the world's tick; the egos' own speed),
//             v2x/status (the fusion node's tick reports, when waiting for them).
// Topics out: v2x/predictions (PredictionSet), v2x/risk_map (RiskMap),
//             v2x/status (timings, counters, the lock-step report of the tick).
//
// Ego state of a map: the ego frame's origin and heading (0 in its own frame) and the
// ego's current speed along its heading: from the ground truth (the ego CAV knows its
// own speed; the world publishes it) when ego_speed = ground_truth and a ground-truth
// sample of the ego is within ego_speed_max_age_s of the view; otherwise from the
// displacement of the ego pose between its last two views; the first view of an ego
// without either gets speed 0 (counted: ego_speed_unknown).
//
// Bad input: views the bus rejects are counted per topic (bus_rejected.<topic>); objects
// the predictor rejects (non-finite fields) are left out and counted, the message goes to
// Status::detail; forecasts the map builder rejects (non-finite or degenerate Gaussians)
// are left out of the published PredictionSet too (a subscriber's bus would drop the
// whole set) and never reach the map. One ego's failure never stops another ego's view.
//
// Ticks and lock-step (the protocol of sim/world_node.hpp): tick k is the world's
// v2x/ground_truth frame k. Views are processed as they arrive; the tick is *reported*
// (Status with the "tick" counter) once the views of tick k have been processed:
// with `wait_for` listing the fusion node(s), once each has reported tick k on v2x/status
// and as many views stamped with tick k's stamp have arrived as those nodes published
// for it (the increase of their cumulative "views" counter since their report of tick
// k-1). The views' own stamps are the barrier, so a view lost long ago never holds up a
// later tick. A wall-clock timeout (wait_timeout_s) reports the tick anyway and is
// counted. Without `wait_for` a tick is reported as soon as its ground truth arrives.
// A ground truth of a tick already reported is answered with the last Status again.
// Threading: one thread spins the bus and calls poll(); callbacks do the work.

#include <array>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cooperrisk/bus/acknowledgments.hpp"
#include "cooperrisk/bus/bus.hpp"
#include "cooperrisk/map/lane_graph.hpp"
#include "cooperrisk/msg/messages.hpp"
#include "cooperrisk/prediction/predictor.hpp"
#include "cooperrisk/risk/risk_config.hpp"
#include "cooperrisk/risk/risk_map_builder.hpp"

namespace cooperrisk::risk {

/// Where the ego's current speed (the severity term of its maps) comes from.
enum class EgoSpeedSource : std::uint8_t {
  kGroundTruth,     ///< the world's ground truth of the ego, else pose differences
  kPoseDifference,  ///< the ego pose's displacement between its last two views
};
constexpr auto enum_names(EgoSpeedSource /*unused*/) {
  return std::array{
      std::pair{EgoSpeedSource::kGroundTruth, std::string_view("ground_truth")},
      std::pair{EgoSpeedSource::kPoseDifference, std::string_view("pose_difference")}};
}

struct RiskNodeConfig {
  std::string node_name = "risk";
  /// The scenario file the world runs; the process loads its lane graph (world frame)
  /// for the predictor. Empty = no map (free motion). Relative to the config file.
  std::string scenario;
  /// Registry name of the predictor the process creates (prediction/registry.hpp).
  std::string predictor = "map";
  /// YAML file with the predictor's settings (its config struct's keys); empty = its
  /// defaults. A path, not a nested mapping, because a config struct cannot hold an
  /// untyped YAML subtree. Relative to the config file.
  std::string predictor_config;
  /// Egos to serve; empty = every ego whose views arrive.
  std::vector<std::string> egos;
  /// Fusion nodes whose tick reports (and views) each tick waits for (lock-step).
  std::vector<std::string> wait_for;
  /// Wall-clock wait for them before reporting the tick anyway [s].
  double wait_timeout_s = 10.0;
  /// Build and publish the risk maps (off: predictions only).
  bool publish_maps = true;
  EgoSpeedSource ego_speed = EgoSpeedSource::kGroundTruth;
  /// A ground-truth speed is used for views stamped within this of it [s, sim time]:
  /// one and a half ticks at 10 Hz.
  double ego_speed_max_age_s = 0.15;
  /// The maps rate each participant's severity (Delta-v, Eq. 5) for an ego at least
  /// this fast [m/s]: the maps are read by a plan that drives up to the planners'
  /// desired speed, so a standing ego must see a standing car ahead as it would hit
  /// it at that speed, not as harmless (Delta-v = 0). The planners' default
  /// mpc.desired_speed_mps (a test keeps them equal); 0 = the measured speed only.
  double severity_min_ego_speed_mps = 10.0;
  std::string fused_objects_topic = "v2x/fused_objects";
  std::string predictions_topic = "v2x/predictions";
  std::string risk_map_topic = "v2x/risk_map";
  RiskFieldConfig risk;
  RiskMapConfig risk_map;

  template <class V>
  void visit_config(V& v) {
    v("node_name", node_name, "name in v2x/status");
    v("scenario", scenario, "scenario file whose lane graph the predictor uses; empty = none");
    v("predictor", predictor, "predictor name (cv, map, ...)");
    v("predictor_config", predictor_config,
      "YAML file of the predictor's settings; empty = its defaults");
    v("egos", egos, "egos to serve; empty = every ego whose views arrive");
    v("wait_for", wait_for, "fusion nodes whose tick reports each tick waits for (lock-step)");
    v("wait_timeout_s", wait_timeout_s, "wall-clock wait for them [s]");
    v("publish_maps", publish_maps, "build and publish the risk maps");
    v("ego_speed", ego_speed, "ground_truth (else pose differences) or pose_difference");
    v("ego_speed_max_age_s", ego_speed_max_age_s,
      "largest stamp difference of a ground-truth ego speed and a view [s]");
    v("severity_min_ego_speed_mps", severity_min_ego_speed_mps,
      "the maps rate severity for an ego at least this fast (the planners' desired speed) "
      "[m/s]; 0 = measured speed");
    v("fused_objects_topic", fused_objects_topic, "input: the fusion server's views");
    v("predictions_topic", predictions_topic, "output: PredictionSet per ego");
    v("risk_map_topic", risk_map_topic, "output: RiskMap per ego");
    v("risk", risk, "risk field (Eq. 4-9)");
    v("risk_map", risk_map, "risk map grid, steps and encoding (Eq. 10)");
  }
};

/// Checks the whole config; nullopt if fine, else a message naming the key.
[[nodiscard]] std::optional<std::string> validate(const RiskNodeConfig& config);

struct RiskNodeCounters {
  std::uint64_t ticks = 0;                 ///< ticks reported
  std::uint64_t views = 0;                 ///< views received (after the bus's checks)
  std::uint64_t views_ignored = 0;         ///< of egos not in `egos`
  std::uint64_t predictions = 0;           ///< PredictionSets published
  std::uint64_t maps = 0;                  ///< RiskMaps published
  std::uint64_t objects_predicted = 0;     ///< objects in the published PredictionSets
  std::uint64_t objects_rejected = 0;      ///< left out by the predictor's input check
  std::uint64_t prediction_errors = 0;     ///< views whose predictor reported a problem
  std::uint64_t predictions_rejected = 0;  ///< forecasts the map builder rejected
  std::uint64_t wait_timeouts = 0;         ///< ticks reported without every awaited view
  std::uint64_t ego_speed_from_poses = 0;  ///< views whose ego speed is a pose difference
  std::uint64_t ego_speed_unknown = 0;     ///< views with no ego speed (0 used)
  std::uint64_t publish_failed = 0;        ///< writes the bus refused
};

/// Per ego: what was served, and the stage times of its views [s, wall].
struct EgoCounters {
  std::uint64_t views = 0;
  std::uint64_t predictions = 0;
  std::uint64_t maps = 0;
  double predict_s_sum = 0.0;
  double predict_s_max = 0.0;
  double risk_map_s_sum = 0.0;
  double risk_map_s_max = 0.0;
};

class RiskNode {
 public:
  /// `predictor` makes the forecasts (its name goes to PredictionSet::predictor);
  /// `lanes` is the road network in the world frame, or nullptr, and must outlive the
  /// node. Throws std::invalid_argument with validate()'s message for a bad config, or
  /// for a null predictor.
  RiskNode(bus::Bus& bus, const RiskNodeConfig& config,
           std::unique_ptr<prediction::Predictor> predictor, const map::LaneGraph* lanes);

  /// Reports a tick that has waited longer than wait_timeout_s; call after every spin.
  void poll();

  /// Predicts one view and publishes its PredictionSet and RiskMap: what the
  /// subscription calls for every received view. Public so recorded views can be served
  /// without a bus, and so tests can hand it input the bus's checks would have dropped.
  void process_view(const msg::FusedObjects& view);

  [[nodiscard]] const RiskNodeCounters& counters() const { return counters_; }
  [[nodiscard]] const std::map<std::string, EgoCounters, std::less<>>& ego_counters() const {
    return ego_counters_;
  }
  /// The last tick reported, if any.
  [[nodiscard]] std::optional<std::uint64_t> last_tick() const { return last_tick_; }

  /// Waits until every reliable subscriber acknowledged what the node published (its last
  /// outputs and tick report), at most `timeout`; call before the process exits.
  bool flush(std::chrono::nanoseconds timeout) {
    return bus::wait_for_acknowledgments(timeout, predictions_pub_, maps_pub_, status_pub_);
  }

 private:
  struct PendingTick {
    std::uint64_t tick = 0;
    std::int64_t stamp_ns = 0;
    std::chrono::steady_clock::time_point since;
  };
  /// What an awaited node reported at one tick: its cumulative views and ticks.
  struct TickReport {
    std::uint64_t views = 0;
    std::uint64_t ticks = 0;
  };
  struct AwaitedNode {
    std::uint64_t tick = 0;  // newest tick reported
    std::map<std::uint64_t, TickReport> reports;
  };
  struct EgoMotion {
    std::int64_t truth_stamp_ns = 0;  // the ground truth's speed and its stamp
    std::optional<double> truth_speed_mps;
    std::int64_t view_stamp_ns = 0;  // the last view's pose and the speed used then
    std::optional<msg::Pose3> view_pose;
    double speed_mps = 0.0;
  };
  struct Timing {
    double predict_s = 0.0;
    double risk_map_s = 0.0;
  };

  void on_ground_truth(const msg::GroundTruth& truth);
  void on_status(const msg::Status& status);
  /// Predicts, screens and publishes one view of a served ego; may throw (caught by
  /// process_view, so one ego's failure stays with that ego).
  void serve(const msg::FusedObjects& view, EgoCounters& ego, Timing& timing);
  [[nodiscard]] double ego_speed_of(const msg::FusedObjects& view);
  /// Views the awaited nodes published for `tick`; nullopt while one has not reported it.
  [[nodiscard]] std::optional<std::uint64_t> awaited_views(std::uint64_t tick) const;
  void report_pending_if_ready();
  void report_tick(PendingTick tick);  // by value: it clears pending_
  void publish_status(std::int64_t stamp_ns, std::uint64_t tick);
  void note_problem(std::string problem);
  template <class T>
  void publish(bus::Publisher<T>& publisher, const T& message);

  bus::Bus& bus_;
  RiskNodeConfig config_;
  std::unique_ptr<prediction::Predictor> predictor_;
  const map::LaneGraph* lanes_;
  RiskMapBuilder builder_;
  std::map<std::string, AwaitedNode, std::less<>> awaited_;
  std::map<std::int64_t, std::uint64_t> views_at_stamp_;  // views received, by stamp
  std::uint64_t bus_rejected_at_last_tick_ = 0;           // unattributable views
  std::map<std::string, EgoMotion, std::less<>> motion_;
  std::map<std::string, EgoCounters, std::less<>> ego_counters_;
  std::map<std::string, Timing, std::less<>> tick_timings_;  // views since the last Status
  std::optional<PendingTick> pending_;
  std::optional<std::uint64_t> last_tick_;
  std::string tick_problem_;  // the first problem since the last Status
  msg::Status last_status_;
  RiskNodeCounters counters_;
  bus::Publisher<msg::PredictionSet> predictions_pub_;
  bus::Publisher<msg::RiskMap> maps_pub_;
  bus::Publisher<msg::Status> status_pub_;
  bus::Subscription<msg::FusedObjects> views_sub_;
  bus::Subscription<msg::GroundTruth> truth_sub_;
  bus::Subscription<msg::Status> status_sub_;
};

}  // namespace cooperrisk::risk
