#include "cooperrisk/risk/risk_node.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <set>
#include <stdexcept>

#include "cooperrisk/sim/world_node.hpp"

namespace cooperrisk::risk {
namespace {

constexpr double kNsPerS = 1e9;
// Pose differences over longer gaps than this say nothing about the current speed.
constexpr double kMaxPoseGapS = 1.0;
// Reports of awaited nodes kept per node: the barrier looks at ticks k and k - 1 only,
// a few more absorb reports that arrive before their tick's ground truth.
constexpr std::size_t kReportsKept = 16;

std::optional<std::uint64_t> counter(const msg::Status& status, std::string_view name) {
  for (const msg::Counter& c : status.counters) {
    if (c.name == name) return c.value;
  }
  return std::nullopt;
}

std::optional<std::string> finite_positive(const char* key, double value) {
  if (value > 0.0 && std::isfinite(value)) return std::nullopt;
  return std::string(key) + " = " + std::to_string(value) + ", expected a finite number > 0";
}

// Speed along the heading `yaw` of a displacement or velocity (dx, dy) per `dt_s`.
double along(double dx, double dy, double yaw, double dt_s) {
  return (dx * std::cos(yaw) + dy * std::sin(yaw)) / dt_s;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

std::optional<std::string> validate(const RiskNodeConfig& config) {
  if (config.node_name.empty()) return "node_name: must not be empty";
  if (config.predictor.empty()) return "predictor: must not be empty";
  for (const auto& [key, topic] : {std::pair{"fused_objects_topic", &config.fused_objects_topic},
                                   std::pair{"predictions_topic", &config.predictions_topic},
                                   std::pair{"risk_map_topic", &config.risk_map_topic}}) {
    if (!bus::is_portable_topic_name(*topic)) {
      return std::string(key) + " = \"" + *topic +
             "\", expected a topic name [A-Za-z_/][A-Za-z0-9_/]*";
    }
  }
  if (auto e = finite_positive("wait_timeout_s", config.wait_timeout_s)) return e;
  if (!(config.ego_speed_max_age_s >= 0.0 && config.ego_speed_max_age_s <= 10.0)) {
    return "ego_speed_max_age_s = " + std::to_string(config.ego_speed_max_age_s) +
           ", expected in [0, 10] s";
  }
  if (!(config.severity_min_ego_speed_mps >= 0.0 && config.severity_min_ego_speed_mps <= 70.0)) {
    return "severity_min_ego_speed_mps = " + std::to_string(config.severity_min_ego_speed_mps) +
           ", expected in [0, 70] m/s";
  }
  if (auto e = validate(config.risk)) return e;      // "risk.<key> ..."
  if (auto e = validate(config.risk_map)) return e;  // "risk_map.<key> ..."
  return std::nullopt;
}

RiskNode::RiskNode(bus::Bus& bus, const RiskNodeConfig& config,
                   std::unique_ptr<prediction::Predictor> predictor, const map::LaneGraph* lanes)
    : bus_(bus),
      config_((validate(config) ? throw std::invalid_argument(*validate(config)) : 0, config)),
      predictor_(predictor ? std::move(predictor)
                           : throw std::invalid_argument("predictor: none was given")),
      lanes_(lanes),
      builder_(config.risk, config.risk_map),
      predictions_pub_(
          bus.advertise<msg::PredictionSet>(config.predictions_topic, bus::QoS::reliable())),
      // A map stack is 1.26 MB: keep the latest two per ego, a subscriber wants the newest.
      maps_pub_(bus.advertise<msg::RiskMap>(config.risk_map_topic, bus::QoS::reliable(2))),
      status_pub_(bus.advertise<msg::Status>("v2x/status", bus::QoS::reliable())),
      views_sub_(bus.subscribe<msg::FusedObjects>(
          // Transient-local like the fusion node's writer: the newest view of every ego
          // reaches us even when we matched after it was published. KEEP_LAST 1 per ego:
          // a node behind its views (wall time, overloaded) serves each ego's newest view,
          // not a backlog of older ones (lock-step runs publish one view per ego and tick
          // and wait for the node).
          config.fused_objects_topic, bus::QoS::latched(1),
          [this](const msg::FusedObjects& v, const bus::SampleInfo&) { process_view(v); })),
      truth_sub_(bus.subscribe<msg::GroundTruth>(
          "v2x/ground_truth", bus::QoS::reliable(),
          [this](const msg::GroundTruth& g, const bus::SampleInfo&) { on_ground_truth(g); })),
      status_sub_(bus.subscribe<msg::Status>(
          "v2x/status", bus::QoS::reliable(100),
          [this](const msg::Status& s, const bus::SampleInfo&) { on_status(s); })) {}

void RiskNode::note_problem(std::string problem) {
  if (tick_problem_.empty()) tick_problem_ = std::move(problem);
}

template <class T>
void RiskNode::publish(bus::Publisher<T>& publisher, const T& message) {
  if (!publisher.publish(message)) ++counters_.publish_failed;
}

void RiskNode::process_view(const msg::FusedObjects& view) {
  ++counters_.views;
  ++views_at_stamp_[view.stamp_ns];
  const bool served = config_.egos.empty() || std::find(config_.egos.begin(), config_.egos.end(),
                                                        view.ego_id) != config_.egos.end();
  if (!served) {
    ++counters_.views_ignored;
  } else {
    EgoCounters& ego = ego_counters_[view.ego_id];
    ++ego.views;
    Timing& timing = tick_timings_[view.ego_id];
    try {
      serve(view, ego, timing);
    } catch (const std::exception& e) {  // bad_alloc and the like: this ego's view only
      ++counters_.prediction_errors;
      note_problem("ego " + view.ego_id + ": " + e.what());
    }
  }
  report_pending_if_ready();
}

void RiskNode::serve(const msg::FusedObjects& view, EgoCounters& ego, Timing& timing) {
  // The ego frame's origin, at the speed the maps rate severity for.
  const EgoState ego_state{0.0, 0.0, 0.0,
                           std::max(ego_speed_of(view), config_.severity_min_ego_speed_mps)};
  prediction::PredictionInput input;
  input.ego_id = view.ego_id;
  input.stamp_ns = view.stamp_ns;
  input.ego_pose = view.ego_pose;
  input.objects = view.objects;
  input.lanes = lanes_;
  auto started = std::chrono::steady_clock::now();
  prediction::PredictionResult result = predictor_->predict(input);
  timing.predict_s = seconds_since(started);
  msg::PredictionSet& set = result.set;
  set.ego_id = view.ego_id;
  set.stamp_ns = view.stamp_ns;
  set.capture_stamp_ns = view.capture_stamp_ns;
  set.ego_pose = view.ego_pose;
  set.predictor = std::string(predictor_->name());
  if (set.objects.size() < view.objects.size())
    counters_.objects_rejected += view.objects.size() - set.objects.size();
  if (!result.error.empty()) {
    ++counters_.prediction_errors;
    note_problem("ego " + view.ego_id + ": " + result.error);
  }
  // The checks the map applies, before publishing: a non-finite forecast would make every
  // subscriber's bus drop the whole set, and it must never reach the map.
  const ModeTracks tracks = make_mode_tracks(set, config_.risk);
  if (!tracks.rejected.empty()) {
    counters_.predictions_rejected += tracks.rejected.size();
    note_problem("ego " + view.ego_id + ": " + tracks.rejected.front());
    std::set<int> usable;
    for (const ModeTrack& m : tracks.modes) usable.insert(m.object_index);
    std::vector<msg::ObjectPrediction> kept;
    for (std::size_t i = 0; i < set.objects.size(); ++i) {
      if (usable.contains(static_cast<int>(i))) kept.push_back(std::move(set.objects[i]));
    }
    set.objects = std::move(kept);
  }
  publish(predictions_pub_, set);
  ++counters_.predictions;
  ++ego.predictions;
  counters_.objects_predicted += set.objects.size();
  ego.predict_s_sum += timing.predict_s;
  ego.predict_s_max = std::max(ego.predict_s_max, timing.predict_s);
  if (!config_.publish_maps) return;

  started = std::chrono::steady_clock::now();
  const RiskMapResult map = builder_.build(set, ego_state);
  timing.risk_map_s = seconds_since(started);
  publish(maps_pub_, map.map);
  ++counters_.maps;
  ++ego.maps;
  ego.risk_map_s_sum += timing.risk_map_s;
  ego.risk_map_s_max = std::max(ego.risk_map_s_max, timing.risk_map_s);
}

double RiskNode::ego_speed_of(const msg::FusedObjects& view) {
  EgoMotion& m = motion_[view.ego_id];
  const double dt_s = static_cast<double>(view.stamp_ns - m.view_stamp_ns) / kNsPerS;
  const double truth_age_s =
      std::abs(static_cast<double>(view.stamp_ns - m.truth_stamp_ns)) / kNsPerS;
  if (config_.ego_speed == EgoSpeedSource::kGroundTruth && m.truth_speed_mps &&
      truth_age_s <= config_.ego_speed_max_age_s) {
    m.speed_mps = *m.truth_speed_mps;
  } else if (m.view_pose && dt_s > 0.0 && dt_s <= kMaxPoseGapS) {
    // The displacement along the current heading: a signed speed, like the predictors'.
    m.speed_mps = along(view.ego_pose.x_m - m.view_pose->x_m, view.ego_pose.y_m - m.view_pose->y_m,
                        view.ego_pose.yaw_rad, dt_s);
    ++counters_.ego_speed_from_poses;
  } else if (!m.view_pose) {
    ++counters_.ego_speed_unknown;  // the first view: speed 0
  }  // else a repeated or much later view: keep the speed used last time
  if (dt_s > 0.0 || !m.view_pose) {
    m.view_stamp_ns = view.stamp_ns;
    m.view_pose = view.ego_pose;
  }
  return m.speed_mps;
}

void RiskNode::on_ground_truth(const msg::GroundTruth& truth) {
  for (const msg::GroundTruthObject& o : truth.objects) {
    if (o.agent_id.empty()) continue;
    EgoMotion& m = motion_[o.agent_id];
    if (m.truth_speed_mps && truth.stamp_ns < m.truth_stamp_ns) continue;
    m.truth_stamp_ns = truth.stamp_ns;
    m.truth_speed_mps = along(o.vx_mps, o.vy_mps, o.box.yaw_rad, 1.0);
  }
  if (last_tick_ && truth.frame <= *last_tick_) {
    publish(status_pub_, last_status_);  // a re-sent tick: answer the lock-step again
    return;
  }
  if (pending_ && truth.frame <= pending_->tick) return;  // re-sent while we wait
  if (pending_) {  // a newer tick overtook the one we waited for: report that one now
    ++counters_.wait_timeouts;
    report_tick(*pending_);
  }
  pending_ = PendingTick{truth.frame, truth.stamp_ns, std::chrono::steady_clock::now()};
  report_pending_if_ready();
}

void RiskNode::on_status(const msg::Status& status) {
  if (status.node_name == config_.node_name) return;
  if (std::find(config_.wait_for.begin(), config_.wait_for.end(), status.node_name) ==
      config_.wait_for.end())
    return;
  const auto tick = sim::reported_tick(status);
  if (!tick) return;
  AwaitedNode& node = awaited_[status.node_name];
  node.tick = std::max(node.tick, *tick);
  node.reports[*tick] = {counter(status, "views").value_or(0),
                         counter(status, "ticks").value_or(0)};
  while (node.reports.size() > kReportsKept) node.reports.erase(node.reports.begin());
  report_pending_if_ready();
}

std::optional<std::uint64_t> RiskNode::awaited_views(std::uint64_t tick) const {
  std::uint64_t views = 0;
  for (const std::string& name : config_.wait_for) {
    const auto node = awaited_.find(name);
    if (node == awaited_.end() || node->second.tick < tick) return std::nullopt;
    const auto& reports = node->second.reports;
    const auto now = reports.find(tick);
    if (now == reports.end()) continue;  // its report of this tick was lost: not countable
    const auto before = tick > 0 ? reports.find(tick - 1) : reports.end();
    if (before != reports.end()) {
      views += now->second.views - std::min(now->second.views, before->second.views);
    } else if (now->second.ticks == 1) {  // its first tick: every view it published
      views += now->second.views;
    }  // else its previous report was lost (we joined late): the report alone counts
  }
  return views;
}

void RiskNode::report_pending_if_ready() {
  if (!pending_) return;
  const std::optional<std::uint64_t> expected = awaited_views(pending_->tick);
  if (!expected) return;
  const auto received = views_at_stamp_.find(pending_->stamp_ns);
  // Views the bus dropped (malformed) cannot be attributed to a stamp: count them as
  // arrived, so a broken view is not waited for until the timeout.
  const std::uint64_t dropped = views_sub_.status().rejected - bus_rejected_at_last_tick_;
  const std::uint64_t got = (received == views_at_stamp_.end() ? 0 : received->second) + dropped;
  if (got < *expected) return;
  report_tick(*pending_);
}

void RiskNode::poll() {
  if (!pending_ || seconds_since(pending_->since) < config_.wait_timeout_s) return;
  ++counters_.wait_timeouts;
  report_tick(*pending_);
}

void RiskNode::report_tick(PendingTick tick) {
  pending_.reset();
  ++counters_.ticks;
  last_tick_ = tick.tick;
  bus_rejected_at_last_tick_ = views_sub_.status().rejected;
  views_at_stamp_.erase(views_at_stamp_.begin(), views_at_stamp_.lower_bound(tick.stamp_ns));
  publish_status(tick.stamp_ns, tick.tick);
}

void RiskNode::publish_status(std::int64_t stamp_ns, std::uint64_t tick) {
  msg::Status s;
  s.node_name = config_.node_name;
  s.stamp_ns = stamp_ns;
  s.health = tick_problem_.empty() ? msg::Health::kOk : msg::Health::kDegraded;
  s.detail = std::move(tick_problem_);
  tick_problem_.clear();
  for (const auto& [ego_id, t] : tick_timings_) {
    s.latencies.push_back({"predict." + ego_id, t.predict_s});
    if (config_.publish_maps) s.latencies.push_back({"risk_map." + ego_id, t.risk_map_s});
  }
  tick_timings_.clear();
  const RiskNodeCounters& c = counters_;
  s.counters = {{"ticks", c.ticks},
                {"views", c.views},
                {"views_ignored", c.views_ignored},
                {"predictions", c.predictions},
                {"maps", c.maps},
                {"objects_predicted", c.objects_predicted},
                {"objects_rejected", c.objects_rejected},
                {"prediction_errors", c.prediction_errors},
                {"predictions_rejected", c.predictions_rejected},
                {"wait_timeouts", c.wait_timeouts},
                {"ego_speed_from_poses", c.ego_speed_from_poses},
                {"ego_speed_unknown", c.ego_speed_unknown},
                {"publish_failed", c.publish_failed}};
  // Samples the bus's validation dropped before they reached us, per topic.
  s.counters.push_back(
      {"bus_rejected." + config_.fused_objects_topic, views_sub_.status().rejected});
  s.counters.push_back({"bus_rejected.v2x/ground_truth", truth_sub_.status().rejected});
  s.counters.push_back({"bus_rejected.v2x/status", status_sub_.status().rejected});
  for (const auto& [ego_id, e] : ego_counters_) {
    s.counters.push_back({"ego." + ego_id + ".views", e.views});
    s.counters.push_back({"ego." + ego_id + ".maps", e.maps});
  }
  sim::report_tick(s, tick);
  publish(status_pub_, s);
  last_status_ = std::move(s);
}

}  // namespace cooperrisk::risk
