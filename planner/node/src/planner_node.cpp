#include "cooperrisk/planner/planner_node.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "cooperrisk/planner/analytic_risk.hpp"
#include "cooperrisk/planner/risk_map_field.hpp"
#include "cooperrisk/sim/world_node.hpp"

namespace cooperrisk::planner {
namespace {

constexpr double kNsPerS = 1e9;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// A risk source read `offset_s` later: inputs are built once on arrival (at their own
/// stamp) and read at each tick's time after it.
class Shifted final : public RiskSource {
 public:
  Shifted(const RiskSource& inner, double offset_s) : inner_(inner), offset_s_(offset_s) {}
  [[nodiscard]] RiskSample evaluate(const EgoPose& ego, double t_s) const override {
    return inner_.evaluate(ego, t_s + offset_s_);
  }

 private:
  const RiskSource& inner_;
  double offset_s_;
};

std::optional<std::string> positive(const char* key, double value) {
  if (value > 0.0 && std::isfinite(value)) return std::nullopt;
  return std::string(key) + " = " + std::to_string(value) + ", expected a finite number > 0";
}

}  // namespace

std::optional<std::string> validate(const PlannerNodeConfig& config) {
  if (config.node_name.empty()) return "node_name: must not be empty";
  if (config.ego_id.empty()) return "ego_id: must not be empty";
  for (const auto& [key, topic] : {std::pair{"risk_map_topic", &config.risk_map_topic},
                                   std::pair{"predictions_topic", &config.predictions_topic},
                                   std::pair{"plan_topic", &config.plan_topic}}) {
    if (!bus::is_portable_topic_name(*topic)) {
      return std::string(key) + " = \"" + *topic +
             "\", expected a topic name [A-Za-z_/][A-Za-z0-9_/]*";
    }
  }
  if (auto e = positive("max_input_age_s", config.max_input_age_s)) return e;
  if (auto e = positive("fallback_decel_mps2", config.fallback_decel_mps2)) return e;
  if (auto e = positive("route_distance_m", config.route_distance_m)) return e;
  if (auto e = positive("wait_timeout_s", config.wait_timeout_s)) return e;
  if (!(config.await_input_s >= 0.0 && std::isfinite(config.await_input_s)))
    return "await_input_s = " + std::to_string(config.await_input_s) +
           ", expected a finite number >= 0";
  if (const std::string e = validate(config.mpc); !e.empty()) return "mpc." + e;
  if (auto e = risk::validate(config.risk)) return e;  // "risk.<key> ..."
  return std::nullopt;
}

/// The input the MPC reads, built when it arrived.
struct PlannerNode::Input {
  std::int64_t stamp_ns = 0;
  std::int64_t capture_stamp_ns = 0;
  std::unique_ptr<RiskSource> source;  // null: the newest input was malformed
};

PlannerNode::PlannerNode(bus::Bus& bus, const PlannerNodeConfig& config,
                         const map::LaneGraph* lanes, std::set<map::LaneId> preferred_lanes)
    : bus_(bus),
      config_((validate(config) ? throw std::invalid_argument(*validate(config)) : 0, config)),
      lanes_(lanes),
      preferred_lanes_(std::move(preferred_lanes)),
      mpc_(config.mpc),
      // In the partition of the ego's id: permissions grant a planner only its own.
      plan_pub_(bus.advertise<msg::Plan>(config.plan_topic,
                                         bus::QoS::latched(1).in_partition(config.ego_id))),
      status_pub_(bus.advertise<msg::Status>("v2x/status", bus::QoS::reliable())),
      map_sub_(bus.subscribe<msg::RiskMap>(
          config.risk_map_topic, bus::QoS::reliable(2),
          [this](const msg::RiskMap& m, const bus::SampleInfo&) { on_map(m); })),
      predictions_sub_(bus.subscribe<msg::PredictionSet>(
          config.predictions_topic, bus::QoS::reliable(),
          [this](const msg::PredictionSet& p, const bus::SampleInfo&) { on_predictions(p); })),
      truth_sub_(bus.subscribe<msg::GroundTruth>(
          "v2x/ground_truth", bus::QoS::reliable(),
          [this](const msg::GroundTruth& g, const bus::SampleInfo&) { on_ground_truth(g); })),
      status_sub_(bus.subscribe<msg::Status>(
          "v2x/status", bus::QoS::reliable(100),
          [this](const msg::Status& s, const bus::SampleInfo&) { on_status(s); })) {}

PlannerNode::~PlannerNode() = default;

void PlannerNode::note_problem(std::string problem) {
  if (problem_.empty()) problem_ = std::move(problem);
}

void PlannerNode::on_map(const msg::RiskMap& map) {
  if (config_.risk_input != RiskInput::kMap || map.ego_id != config_.ego_id) return;
  if (input_ && map.stamp_ns < input_->stamp_ns) return;  // an older one, late
  ++counters_.inputs;
  auto input = std::make_unique<Input>();
  input->stamp_ns = map.stamp_ns;
  input->capture_stamp_ns = map.capture_stamp_ns;
  try {
    auto field = std::make_unique<RiskMapField>(map, map.ego_pose, 0.0);
    counters_.non_finite_cells += field->non_finite_cells();
    input->source = std::move(field);
  } catch (const std::invalid_argument& e) {
    ++counters_.inputs_rejected;
    note_problem(e.what());
  }
  input_ = std::move(input);
  report_if_ready();
}

void PlannerNode::on_predictions(const msg::PredictionSet& set) {
  if (config_.risk_input != RiskInput::kAnalytic || set.ego_id != config_.ego_id) return;
  if (input_ && set.stamp_ns < input_->stamp_ns) return;
  ++counters_.inputs;
  auto input = std::make_unique<Input>();
  input->stamp_ns = set.stamp_ns;
  input->capture_stamp_ns = set.capture_stamp_ns;
  try {
    auto query = std::make_shared<const risk::RiskQuery>(config_.risk, set);
    if (!query->rejected().empty()) note_problem(query->rejected().front());
    input->source = std::make_unique<AnalyticRisk>(std::move(query), set.ego_pose, 0.0);
  } catch (const std::invalid_argument& e) {
    ++counters_.inputs_rejected;
    note_problem(e.what());
  }
  input_ = std::move(input);
  report_if_ready();
}

bool PlannerNode::has_input_of(std::int64_t stamp_ns) const {
  return input_ && input_->stamp_ns >= stamp_ns;
}

std::optional<msg::Plan> PlannerNode::plan_tick(const msg::GroundTruth& truth) {
  const msg::GroundTruthObject* me = nullptr;
  for (const msg::GroundTruthObject& o : truth.objects) {
    if (o.agent_id == config_.ego_id) me = &o;
  }
  if (me == nullptr) {
    ++counters_.ego_missing;
    note_problem("ego " + config_.ego_id + " is not in the ground truth");
    return std::nullopt;
  }
  const auto started = std::chrono::steady_clock::now();
  const double yaw = me->box.yaw_rad;
  const EgoPose ego{me->box.x_m, me->box.y_m, yaw,
                    std::max(0.0, me->vx_mps * std::cos(yaw) + me->vy_mps * std::sin(yaw))};

  // Route candidates; without a map (or off it) a straight path along the heading.
  std::vector<RouteCandidate> routes;
  if (lanes_ != nullptr) {
    std::string why;
    routes = route_candidates(*lanes_, ego, {config_.route_distance_m, 4.0}, &why);
    if (routes.empty()) note_problem("ego " + config_.ego_id + ": " + why);
  }
  if (routes.empty()) {
    ++counters_.no_route;
    const double d = config_.route_distance_m;
    std::string why;
    auto path = ReferencePath::create(
        {{ego.x_m, ego.y_m}, {ego.x_m + d * std::cos(yaw), ego.y_m + d * std::sin(yaw)}}, &why);
    if (!path) throw std::logic_error("straight path: " + why);  // finite ground truth
    routes.push_back({"straight", {}, std::move(*path)});
  }
  const std::size_t chosen = *choose_route(routes, config_.route, preferred_lanes_);

  const MpcConfig& mc = config_.mpc;
  msg::Plan plan;
  plan.ego_id = config_.ego_id;
  plan.stamp_ns = truth.stamp_ns;
  plan.capture_stamp_ns = truth.stamp_ns;
  plan.route = routes[chosen].name;
  const double age_s =
      input_ ? static_cast<double>(truth.stamp_ns - input_->stamp_ns) / kNsPerS : 0.0;
  const bool fresh = input_ && input_->source && age_s <= config_.max_input_age_s;
  MpcSolution solution;
  if (!fresh) {
    ++counters_.fallbacks;
    plan.status = msg::PlanStatus::kFallback;
    solution = stop_plan(mc, MpcPlanner::path_state(routes[chosen].path, ego), routes[chosen].path,
                         config_.fallback_decel_mps2);
    warm_.clear();
  } else {
    plan.capture_stamp_ns = input_->capture_stamp_ns;
    const Shifted risk(*input_->source, age_s);
    const double since_s = static_cast<double>(truth.stamp_ns - warm_stamp_ns_) / kNsPerS;
    std::map<std::string, std::vector<Control>> warm;
    for (std::size_t i = 0; i < routes.size(); ++i) {
      if (!config_.plan_all_routes && i != chosen) continue;
      const RouteCandidate& r = routes[i];
      const auto previous = warm_.find(r.name);
      const std::vector<Control> start =
          previous == warm_.end()
              ? std::vector<Control>{}
              : shift_controls(previous->second, since_s, mc.dt_s, mc.horizon_steps);
      MpcSolution s = mpc_.solve(MpcPlanner::path_state(r.path, ego), r.path, &risk, start,
                                 std::nullopt, applied_);
      counters_.iterations += s.iterations;
      plan.costs.push_back({"route." + r.name, s.cost.total()});
      warm[r.name] = s.controls;
      if (i == chosen) solution = std::move(s);
    }
    warm_ = std::move(warm);
    warm_stamp_ns_ = truth.stamp_ns;
    plan.iterations = static_cast<std::uint32_t>(solution.iterations);
  }
  const ReferencePath& path = routes[chosen].path;
  for (std::size_t k = 0; k < solution.states.size(); ++k) {
    const PathState& x = solution.states[k];
    const EgoPose w = MpcPlanner::world_pose(path, x);
    plan.states.push_back({static_cast<double>(k) * mc.dt_s, x.s_m, x.v_mps, x.l_m, x.phi_rad,
                           w.x_m, w.y_m, w.yaw_rad});
  }
  for (const Control& u : solution.controls) plan.controls.push_back({u.accel_mps2, u.steer_rad});
  applied_ =
      solution.controls.empty() ? std::nullopt : std::optional<Control>(solution.controls[0]);
  plan.costs.insert(plan.costs.begin(), {{"risk", solution.cost.risk},
                                         {"tracking", solution.cost.tracking},
                                         {"effort", solution.cost.effort},
                                         {"total", solution.cost.total()}});
  plan.solve_time_s = seconds_since(started);
  last_solve_s_ = plan.solve_time_s;
  counters_.solve_s_sum += plan.solve_time_s;
  counters_.solve_s_max = std::max(counters_.solve_s_max, plan.solve_time_s);
  ++counters_.plans;
  plan_pub_.publish(plan);
  return plan;
}

void PlannerNode::on_ground_truth(const msg::GroundTruth& truth) {
  if (last_tick_ && truth.frame <= *last_tick_) {
    status_pub_.publish(last_status_);  // a re-sent tick: answer the lock-step again
    return;
  }
  if (pending_ && truth.frame <= pending_->truth.frame) return;  // re-sent while we wait
  if (pending_) {  // a newer tick overtook the one we waited for: plan that one now
    ++counters_.wait_timeouts;
    finish(pending_->truth);
  }
  pending_ = Pending{truth, std::chrono::steady_clock::now()};
  report_if_ready();
}

void PlannerNode::on_status(const msg::Status& status) {
  if (std::find(config_.wait_for.begin(), config_.wait_for.end(), status.node_name) ==
      config_.wait_for.end())
    return;
  const auto tick = sim::reported_tick(status);
  if (!tick) return;
  std::uint64_t& newest = awaited_[status.node_name];
  newest = std::max(newest, *tick);
  report_if_ready();
}

void PlannerNode::report_if_ready() {
  if (!pending_) return;
  for (const std::string& name : config_.wait_for) {
    const auto it = awaited_.find(name);
    if (it == awaited_.end() || it->second < pending_->truth.frame) return;
  }
  if (!config_.wait_for.empty() && config_.await_input_s > 0.0 &&
      !has_input_of(pending_->truth.stamp_ns)) {
    if (!pending_->reports_in) pending_->reports_in = std::chrono::steady_clock::now();
    return;  // poll() plans it when the input does not come in time
  }
  const msg::GroundTruth truth = std::move(pending_->truth);
  finish(truth);
}

void PlannerNode::poll() {
  if (!pending_) return;
  if (pending_->reports_in) {
    if (seconds_since(*pending_->reports_in) < config_.await_input_s) return;
    ++counters_.input_wait_timeouts;
  } else {
    if (seconds_since(pending_->since) < config_.wait_timeout_s) return;
    ++counters_.wait_timeouts;
  }
  const msg::GroundTruth truth = std::move(pending_->truth);
  finish(truth);
}

void PlannerNode::finish(const msg::GroundTruth& truth) {
  pending_.reset();
  last_solve_s_ = 0.0;
  (void)plan_tick(truth);
  ++counters_.ticks;
  last_tick_ = truth.frame;
  publish_status(truth.stamp_ns, truth.frame);
}

void PlannerNode::publish_status(std::int64_t stamp_ns, std::uint64_t tick) {
  msg::Status s;
  s.node_name = config_.node_name;
  s.stamp_ns = stamp_ns;
  s.health = problem_.empty() ? msg::Health::kOk : msg::Health::kDegraded;
  s.detail = std::move(problem_);
  problem_.clear();
  s.latencies.push_back({"plan." + config_.ego_id, last_solve_s_});
  const PlannerNodeCounters& c = counters_;
  s.counters = {{"ticks", c.ticks},
                {"plans", c.plans},
                {"fallbacks", c.fallbacks},
                {"inputs", c.inputs},
                {"inputs_rejected", c.inputs_rejected},
                {"non_finite_cells", c.non_finite_cells},
                {"ego_missing", c.ego_missing},
                {"no_route", c.no_route},
                {"wait_timeouts", c.wait_timeouts},
                {"input_wait_timeouts", c.input_wait_timeouts},
                {"iterations", c.iterations}};
  s.counters.push_back({"bus_rejected." + config_.risk_map_topic, map_sub_.status().rejected});
  s.counters.push_back(
      {"bus_rejected." + config_.predictions_topic, predictions_sub_.status().rejected});
  s.counters.push_back({"bus_rejected.v2x/ground_truth", truth_sub_.status().rejected});
  sim::report_tick(s, tick);
  status_pub_.publish(s);
  last_status_ = std::move(s);
}

}  // namespace cooperrisk::planner
