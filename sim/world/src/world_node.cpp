#include "cooperrisk/sim/world_node.hpp"

#include <cmath>
#include <sstream>
#include <thread>

#include "cooperrisk/sim/detail/text.hpp"
#include "cooperrisk/sim/kinematic_bicycle.hpp"

namespace cooperrisk::sim {
namespace {

using namespace std::chrono_literals;
constexpr const char* kTickCounter = "tick";

std::int64_t to_ns(double t_s) { return static_cast<std::int64_t>(std::llround(t_s * 1e9)); }

using detail::concat;

}  // namespace

std::string validate(const WorldNodeConfig& c) {
  auto range = [](const char* key, double v, double lo, double hi) {
    return detail::check_range("world", key, v, lo, hi);
  };
  for (const std::string& e : {range("rate_hz", c.rate_hz, 0.1, 1000.0),
                               range("lock_step_timeout_s", c.lock_step_timeout_s, 0.01, 3600.0),
                               range("lock_step_resend_s", c.lock_step_resend_s, 0.001, 60.0),
                               range("lock_step_settle_s", c.lock_step_settle_s, 0.0, 600.0),
                               range("wheelbase_m", c.wheelbase_m, 0.5, 20.0),
                               range("plan_timeout_s", c.plan_timeout_s, 0.0, 60.0),
                               range("fallback_decel_mps2", c.fallback_decel_mps2, 0.0, 12.0)}) {
    if (!e.empty()) return e;
  }
  if (c.node_name.empty()) return "world.node_name: must not be empty";
  return {};
}

void report_tick(msg::Status& status, std::uint64_t tick) {
  for (msg::Counter& c : status.counters) {
    if (c.name == kTickCounter) {
      c.value = tick;
      return;
    }
  }
  status.counters.push_back({kTickCounter, tick});
}

std::optional<std::uint64_t> reported_tick(const msg::Status& status) {
  for (const msg::Counter& c : status.counters) {
    if (c.name == kTickCounter) return c.value;
  }
  return std::nullopt;
}

WorldNode::WorldNode(bus::Bus& bus, WorldSource& source, WorldNodeConfig config)
    : bus_(bus),
      source_(source),
      config_(std::move(config)),
      clock_pub_(bus.advertise<msg::Clock>(
          std::string(msg::MessageTraits<msg::Clock>::default_topic), bus::QoS::reliable())),
      truth_pub_(bus.advertise<msg::GroundTruth>(
          std::string(msg::MessageTraits<msg::GroundTruth>::default_topic), bus::QoS::reliable())),
      status_pub_(bus.advertise<msg::Status>(
          std::string(msg::MessageTraits<msg::Status>::default_topic), bus::QoS::reliable())),
      status_sub_(bus.subscribe<msg::Status>(
          std::string(msg::MessageTraits<msg::Status>::default_topic), bus::QoS::reliable(100),
          [this](const msg::Status& s, const bus::SampleInfo&) {
            if (!reported_.contains(s.node_name)) return;
            if (const auto tick = reported_tick(s))
              reported_[s.node_name] = std::max(reported_[s.node_name], *tick + 1);
          })),
      plan_sub_(bus.subscribe<msg::Plan>(std::string(msg::MessageTraits<msg::Plan>::default_topic),
                                         bus::QoS::reliable().in_partition(bus::kAnyPartition),
                                         [this](const msg::Plan& p, const bus::SampleInfo&) {
                                           ++counters_.plans_received;
                                           plans_[p.ego_id] = p;
                                         })) {
  // reported_ holds "ticks reported + 1" so that 0 means none yet.
  for (const std::string& n : config_.lock_step_nodes) reported_[n] = 0;
}

double WorldNode::next_tick_time_s() const {
  return static_cast<double>(next_tick_) / config_.rate_hz;
}

bool WorldNode::peers_caught_up() const {
  for (const auto& [name, reported] : reported_) {
    if (reported < next_tick_) return false;  // has not reported tick next_tick_ - 1
  }
  return true;
}

void WorldNode::apply_plans(double t_from_s, double t_to_s) {
  const double dt = t_to_s - t_from_s;
  for (const AgentState& a : source_.agents()) {
    if (a.kind != AgentKind::kCav) continue;
    BicycleState s{a.pose.x_m, a.pose.y_m, a.pose.yaw_rad, a.speed_mps};
    double accel = -config_.fallback_decel_mps2, steer = 0.0;
    const auto it = plans_.find(a.agent_id);
    const bool fresh =
        it != plans_.end() && !it->second.controls.empty() &&
        t_from_s - static_cast<double>(it->second.stamp_ns) * 1e-9 <= config_.plan_timeout_s;
    if (fresh) {
      const msg::Plan& plan = it->second;
      // The control of the plan interval that contains t_from (states carry t_s).
      const double elapsed = t_from_s - static_cast<double>(plan.stamp_ns) * 1e-9;
      std::size_t k = 0;
      while (k + 1 < plan.controls.size() && k + 1 < plan.states.size() &&
             plan.states[k + 1].t_s <= elapsed)
        ++k;
      accel = plan.controls[k].accel_mps2;
      steer = plan.controls[k].steer_rad;
      ++counters_.plans_applied;
    } else {
      ++counters_.stale_plan_ticks;
    }
    const BicycleState next = step_bicycle(s, accel, steer, config_.wheelbase_m, dt);
    source_.set_cav_state(a.agent_id, next.x_m, next.y_m, next.yaw_rad, next.speed_mps);
  }
}

void WorldNode::publish_next_tick() {
  const double t = next_tick_time_s();
  if (next_tick_ > 0) {
    const double t_prev = static_cast<double>(next_tick_ - 1) / config_.rate_hz;
    if (config_.closed_loop) apply_plans(t_prev, t);
    source_.advance_to(t);
  }
  const std::int64_t stamp = to_ns(t);
  // Ground truth before the clock: a node that acts on clock k has the truth of tick k.
  msg::GroundTruth& truth = last_truth_;
  truth.stamp_ns = stamp;
  truth.frame = next_tick_;
  truth.objects = source_.objects();
  truth_pub_.publish(truth);
  last_clock_ = {stamp, next_tick_};
  clock_pub_.publish(last_clock_);
  msg::Status& status = last_status_;
  status = {};
  status.node_name = config_.node_name;
  status.stamp_ns = stamp;
  status.health = msg::Health::kOk;
  report_tick(status, next_tick_);
  status.counters.push_back({"objects", truth.objects.size()});
  status.counters.push_back({"plans_applied", counters_.plans_applied});
  status.counters.push_back({"stale_plan_ticks", counters_.stale_plan_ticks});
  status_pub_.publish(status);
  ++next_tick_;
  ++counters_.ticks;
}

void WorldNode::republish_last_tick() {
  if (next_tick_ == 0) return;
  // Ground truth first: a peer that reports on the clock has the truth of its tick.
  truth_pub_.publish(last_truth_);
  clock_pub_.publish(last_clock_);
  status_pub_.publish(last_status_);
  ++counters_.republished;
}

RunResult run_world(bus::Bus& bus, WorldNode& node, WorldSource& source, double duration_s,
                    const RunOptions& options) {
  RunResult result;
  const auto wall_start = std::chrono::steady_clock::now();
  const auto end = source.end_time_s();
  const double last = end ? std::min(duration_s, *end) : duration_s;
  const auto stopping = [&] { return options.keep_running && !options.keep_running(); };
  const WorldNodeConfig& config = node.config();
  if (config.lock_step_settle_s > 0.0 && !config.lock_step_nodes.empty()) {
    const auto deadline = std::chrono::steady_clock::now() +
                          std::chrono::duration<double>(config.lock_step_timeout_s);
    while (node.matched_status_writers() < config.lock_step_nodes.size() && !stopping()) {
      if (std::chrono::steady_clock::now() > deadline) {
        result.ok = false;
        result.error = concat("lock-step: ", node.matched_status_writers(), " of ",
                              config.lock_step_nodes.size(),
                              " nodes' status writers matched within ",
                              config.lock_step_timeout_s, " s");
        return result;
      }
      bus.spin_once(1ms);
    }
    const auto settled = std::chrono::steady_clock::now() +
                         std::chrono::duration<double>(config.lock_step_settle_s);
    while (std::chrono::steady_clock::now() < settled && !stopping()) bus.spin_once(1ms);
  }
  // Lock-step: wait (spinning) until every peer has reported the last tick published.
  const auto wait_for_peers = [&] {
    const auto deadline = std::chrono::steady_clock::now() +
                          std::chrono::duration<double>(config.lock_step_timeout_s);
    auto resend = std::chrono::steady_clock::now() +
                  std::chrono::duration<double>(config.lock_step_resend_s);
    while (!node.peers_caught_up() && !stopping()) {
      if (std::chrono::steady_clock::now() > resend) {
        node.republish_last_tick();
        resend += std::chrono::duration_cast<std::chrono::steady_clock::duration>(
            std::chrono::duration<double>(config.lock_step_resend_s));
      }
      if (std::chrono::steady_clock::now() > deadline) {
        result.ok = false;
        result.error =
            concat("lock-step: not every node in world.lock_step_nodes reported tick ",
                   node.counters().ticks - 1, " within ", config.lock_step_timeout_s, " s");
        return false;
      }
      bus.spin_once(1ms);
    }
    return true;
  };
  while (node.next_tick_time_s() <= last + 1e-9) {
    if (stopping()) break;
    if (!wait_for_peers()) return result;
    if (options.real_time_factor > 0.0) {
      const auto due =
          wall_start +
          std::chrono::duration_cast<std::chrono::steady_clock::duration>(
              std::chrono::duration<double>(node.next_tick_time_s() / options.real_time_factor));
      while (std::chrono::steady_clock::now() < due && !stopping()) bus.spin_once(1ms);
    }
    if (stopping()) break;  // a signal while waiting: no further tick
    node.publish_next_tick();
    bus.spin_once(0ns);
  }
  // The last tick too: a world that left before its peers had it could take the tick
  // with it (its writer gone before delivery), and they would wait for it forever.
  if (!stopping() && !wait_for_peers()) return result;
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace cooperrisk::sim
