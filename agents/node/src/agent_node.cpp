#include "cooperrisk/agents/agent_node.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "cooperrisk/agents/agent_sensor.hpp"
#include "cooperrisk/agents/point_cloud_adapters.hpp"
#include "cooperrisk/geometry/polygon.hpp"
#include "cooperrisk/geometry/transform.hpp"
#include "cooperrisk/sim/world_node.hpp"

namespace cooperrisk::agents {
namespace {

std::int64_t steady_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// FNV-1a: a stable per-agent seed offset (std::hash is not portable).
std::uint64_t stable_hash(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

sim::LidarConfig lidar_for(const AgentNodeConfig& config, msg::AgentKind kind,
                           const msg::Pose3& rsu_mount) {
  sim::LidarConfig c = config.lidar.value_or(
      kind == msg::AgentKind::kRsu ? sim::roadside_lidar_config() : sim::LidarConfig{});
  if (kind == msg::AgentKind::kRsu) c.mount.z_m = rsu_mount.z_m;  // the mast
  if (auto e = sim::check_lidar_config(c)) throw std::invalid_argument("lidar." + *e);
  return c;
}

}  // namespace

bus::QoS frame_qos() { return bus::QoS::latched(1); }

AgentNode::AgentNode(bus::Bus& bus, const AgentNodeConfig& config,
                     const sim::ScenarioConfig& scenario)
    : bus_(bus),
      config_(config),
      lidar_config_(),
      lidar_(sim::LidarConfig{}),
      link_(config.link),
      // In the partition of this agent's id: DDS Security permissions grant each
      // agent only its own (docs/security.md).
      info_pub_(bus.advertise<msg::AgentInfo>("v2x/agent_info",
                                              bus::QoS::latched().in_partition(config.agent_id))),
      detections_pub_(bus.advertise<msg::DetectionFrame>(
          "v2x/detections", frame_qos().in_partition(config.agent_id))),
      ego_pub_(bus.advertise<msg::DetectionFrame>("v2x/ego_detections",
                                                  frame_qos().in_partition(config.agent_id))),
      status_pub_(bus.advertise<msg::Status>("v2x/status", bus::QoS::reliable())),
      truth_sub_(bus.subscribe<msg::GroundTruth>(
          "v2x/ground_truth", bus::QoS::reliable(),
          [this](const msg::GroundTruth& g, const bus::SampleInfo&) { on_ground_truth(g); })) {
  std::string error;
  const auto site = sim::scenario_site(scenario, &error);
  if (!site) throw std::invalid_argument("scenario: " + error);
  const sim::AgentState* me = nullptr;
  std::string ids;
  for (const sim::AgentState& a : site->agents) {
    ids += (ids.empty() ? "" : ", ") + a.agent_id;
    if (a.agent_id == config.agent_id) me = &a;
  }
  if (me == nullptr) {
    throw std::invalid_argument("agent_id: \"" + config.agent_id +
                                "\" is not an agent of scenario " + scenario.name + " (it has " +
                                ids + ")");
  }
  kind_ = me->kind;
  rsu_mount_ = me->pose;
  scene_.occluders = site->occluders;
  lidar_config_ = lidar_for(config, kind_, rsu_mount_);
  lidar_ = sim::LidarSimulator(lidar_config_);
  lidar_rng_.seed(lidar_config_.seed ^ stable_hash(config.agent_id));
  if (config.detector == DetectorKind::kPcl) {
    pcl_.emplace(config.pcl);
  } else {
    DetectorModelConfig m = config.model.value_or(
        kind_ == msg::AgentKind::kRsu ? DetectorModelConfig::roadside() : DetectorModelConfig{});
    m.seed ^= stable_hash(config.agent_id);
    model_.emplace(m);
  }
}

std::vector<msg::Detection> AgentNode::detect(const sim::LidarScene& scene,
                                              const sim::LidarScan& scan, const msg::Pose3& carrier,
                                              const sim::Rigid3& world_from_sensor,
                                              std::string* error) {
  if (pcl_) {
    // The map's static occluders (buildings, parked cars, islands) in the carrier frame:
    // the detector drops the points on them (they are not road users).
    const double c = std::cos(carrier.yaw_rad), sn = std::sin(carrier.yaw_rad);
    std::vector<geometry::Polygon> regions;
    regions.reserve(scene.occluders.size());
    for (const map::Occluder& o : scene.occluders) {
      geometry::Polygon& poly = regions.emplace_back();
      for (const map::Point2& p : o.polygon) {
        const double dx = p.x_m - carrier.x_m, dy = p.y_m - carrier.y_m;
        poly.push_back({c * dx + sn * dy, -sn * dx + c * dy});
      }
    }
    DetectionResult r =
        pcl_->detect(to_point_cloud(scan), mount_pose(lidar_config_.mount), regions);
    if (!r.ok()) *error = r.error;
    return std::move(r.detections);
  }
  // The error model sees every participant in range with its points on target.
  geometry::Transform3 world_from_sensor_t;
  world_from_sensor_t.rotation = world_from_sensor.rotation;
  world_from_sensor_t.translation = {world_from_sensor.translation.x,
                                     world_from_sensor.translation.y,
                                     world_from_sensor.translation.z};
  // Partly hidden participants (9 sample rays, sim/lidar_visibility.hpp): the model's
  // detection odds and box errors depend on it, as calibrated against the PCL detector.
  sim::participant_visibility(scene, world_from_sensor, lidar_config_, visibility_);
  std::vector<VisibleObject> visible;
  for (std::size_t i = 0; i < scene.participants.size(); ++i) {
    const sim::ParticipantBox& p = scene.participants[i];
    const msg::Box3 world_box{p.x_m, p.y_m, p.z_m, p.length_m, p.width_m, p.height_m, p.yaw_rad};
    const msg::Box3 box = geometry::box_to_child(world_box, world_from_sensor_t);
    if (std::hypot(box.x_m, box.y_m) > lidar_config_.max_range_m) continue;
    const std::uint32_t points = scan.participant_points[i];
    visible.push_back({participant_class_[i], box, points, visibility_[i].occluded()});
  }
  ModelDetections out;
  model_->detect(visible, out, error);
  return std::move(out.detections);
}

void AgentNode::publish_status(std::int64_t stamp_ns, std::uint64_t tick, double detect_s,
                               const std::string& detail) {
  msg::Status s;
  s.node_name = config_.agent_id;
  s.stamp_ns = stamp_ns;
  s.health = detail.empty() ? msg::Health::kOk : msg::Health::kDegraded;
  s.detail = detail;
  s.latencies = {{"scan_and_detect", detect_s}};
  const LinkCounters& l = link_.counters();
  s.counters = {{"frames_shared", counters_.frames_shared},
                {"ego_frames", counters_.ego_frames},
                {"last_shared_sequence", counters_.last_shared_sequence},
                {"last_ego_sequence", counters_.last_ego_sequence},
                {"detections", counters_.detections},
                {"rejected_inputs", counters_.rejected_inputs},
                {"not_in_ground_truth", counters_.not_in_ground_truth},
                {"link_submitted", l.submitted},
                {"link_delivered", l.delivered},
                {"link_dropped", l.dropped},
                {"link_rejected", l.rejected}};
  sim::report_tick(s, tick);
  status_pub_.publish(s);
  last_status_ = std::move(s);
}

void AgentNode::on_ground_truth(const msg::GroundTruth& truth) {
  // The world re-sends a tick while it waits for lock-step reports: answer it again,
  // but process (scan, detect, share) every tick once.
  if (last_tick_ && truth.frame <= *last_tick_) {
    status_pub_.publish(last_status_);
    return;
  }
  ++counters_.ticks;
  last_tick_ = truth.frame;
  const std::int64_t t = truth.stamp_ns;
  // Where the carrier is: a CAV is in the ground truth, an RSU stands on its mast.
  msg::Pose3 carrier;
  std::optional<sim::ParticipantId> self;
  if (kind_ == msg::AgentKind::kCav) {
    const msg::GroundTruthObject* me = nullptr;
    for (const msg::GroundTruthObject& o : truth.objects) {
      if (o.agent_id == config_.agent_id) me = &o;
    }
    if (me == nullptr) {
      ++counters_.not_in_ground_truth;
      publish_status(t, truth.frame, 0.0, "not in the ground truth of this tick");
      return;
    }
    carrier = {me->box.x_m, me->box.y_m, 0.0, 0.0, 0.0, me->box.yaw_rad};
    self = me->object_id;
  } else {
    carrier = {rsu_mount_.x_m, rsu_mount_.y_m, 0.0, 0.0, 0.0, rsu_mount_.yaw_rad};
  }
  const auto started = std::chrono::steady_clock::now();
  sim::LidarScene& scene = scene_;  // the occluders are set once; participants per tick
  scene.participants.clear();
  participant_class_.clear();
  for (const msg::GroundTruthObject& o : truth.objects) {
    if (self && o.object_id == *self) continue;
    scene.participants.push_back({o.object_id, o.box.x_m, o.box.y_m, o.box.z_m, o.box.length_m,
                                  o.box.width_m, o.box.height_m, o.box.yaw_rad});
    participant_class_.push_back(o.object_class);
  }
  const sim::Pose3 carrier_sim{carrier.x_m, carrier.y_m, carrier.z_m, 0.0, 0.0, carrier.yaw_rad};
  const sim::Rigid3 world_from_sensor = sim::sensor_in_world(carrier_sim, lidar_config_.mount);
  lidar_.scan(scene, world_from_sensor, lidar_rng_, scan_);
  std::string error;
  std::vector<msg::Detection> detections = detect(scene, scan_, carrier, world_from_sensor, &error);
  const double detect_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  if (!error.empty()) ++counters_.rejected_inputs;
  counters_.detections += detections.size();

  const msg::Pose3 mount = mount_pose(lidar_config_.mount);
  LinkFrame frame;
  frame.info = {config_.agent_id, kind_, t, carrier, mount, lidar_config_.max_range_m};
  frame.detections.agent_id = config_.agent_id;
  frame.detections.sequence_number = sequence_++;
  frame.detections.capture_stamp_ns = t;
  frame.detections.publish_stamp_ns = t;
  frame.detections.sensor_pose = sensor_pose_in_world(carrier, mount);
  frame.detections.detections = std::move(detections);
  if (kind_ == msg::AgentKind::kCav) {  // the ego's own view
    ego_pub_.publish(frame.detections);
    ++counters_.ego_frames;
    counters_.last_ego_sequence = std::uint64_t{frame.detections.sequence_number} + 1;
  }
  const SubmitResult submitted = link_.submit(frame);
  if (submitted.status == SubmitStatus::kRejected) {
    ++counters_.rejected_inputs;
    if (error.empty()) error = "link: " + submitted.error;
  }
  if (config_.timing == LinkTiming::kSim) {
    publish_due(t);
  } else {
    // The sweep is "captured" now on the wall clock: the link's latency runs from here.
    data_minus_steady_ns_ = t - steady_now_ns();
    release_due();
  }
  publish_status(t, truth.frame, detect_s, error);
}

void AgentNode::publish_due(std::int64_t now_ns) {
  for (LinkFrame& due : link_.pop_due(now_ns)) {
    due.detections.publish_stamp_ns = now_ns;
    info_pub_.publish(due.info);
    detections_pub_.publish(due.detections);
    ++counters_.frames_shared;
    counters_.last_shared_sequence = std::uint64_t{due.detections.sequence_number} + 1;
  }
}

std::int64_t AgentNode::data_clock_now_ns() const {
  return steady_now_ns() + data_minus_steady_ns_;
}

void AgentNode::release_due() {
  if (config_.timing != LinkTiming::kWall || !last_tick_) return;
  publish_due(data_clock_now_ns());
}

std::optional<std::chrono::nanoseconds> AgentNode::time_to_next_release() const {
  if (config_.timing != LinkTiming::kWall) return std::nullopt;
  const std::optional<std::int64_t> next = link_.next_delivery_ns();
  if (!next) return std::nullopt;
  return std::chrono::nanoseconds(std::max<std::int64_t>(0, *next - data_clock_now_ns()));
}

}  // namespace cooperrisk::agents
