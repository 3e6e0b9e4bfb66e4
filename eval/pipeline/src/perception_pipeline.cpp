#include "cooperrisk/eval/perception_pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "cooperrisk/bus/inproc_bus.hpp"
#include "cooperrisk/core/config.hpp"
#include "cooperrisk/geometry/bev_iou.hpp"
#include "cooperrisk/geometry/transform.hpp"

namespace cooperrisk::eval {

using fusion::FusionNode;
using fusion::to_ego_frame;

std::vector<msg::Box3> ground_truth_in_view(const msg::GroundTruth& truth,
                                            const std::string& ego_id, const msg::Pose3& ego_pose,
                                            const EvaluationRange& range) {
  std::vector<msg::Box3> boxes;
  for (const msg::GroundTruthObject& o : truth.objects) {
    if (o.agent_id == ego_id) continue;
    const msg::Box3 b = to_ego_frame(o.box, ego_pose);
    if (b.x_m >= range.min_x_m && b.x_m <= range.max_x_m && b.y_m >= range.min_y_m &&
        b.y_m <= range.max_y_m)
      boxes.push_back(b);
  }
  return boxes;
}

namespace {

// Lock-step over DDS: before each tick, wait (spinning) until every node reported the
// last one, resending it while a report is missing; then the last tick's reports and
// what is still in flight.
void run_over_dds(bus::Bus& bus, sim::WorldNode& world, int ticks, double drain_s) {
  using std::chrono::steady_clock;
  const auto seconds = [](double s) {
    return std::chrono::duration_cast<steady_clock::duration>(std::chrono::duration<double>(s));
  };
  const auto wait_for_peers = [&] {
    const auto deadline = steady_clock::now() + seconds(world.config().lock_step_timeout_s);
    auto resend = steady_clock::now() + seconds(world.config().lock_step_resend_s);
    while (!world.peers_caught_up()) {
      if (steady_clock::now() > deadline)
        throw std::runtime_error("lock-step over DDS: a node did not report tick " +
                                 std::to_string(world.counters().ticks - 1) + " within " +
                                 std::to_string(world.config().lock_step_timeout_s) + " s");
      if (steady_clock::now() > resend) {
        world.republish_last_tick();
        resend += seconds(world.config().lock_step_resend_s);
      }
      bus.spin_once(std::chrono::milliseconds(1));
    }
  };
  for (int k = 0; k < ticks; ++k) {
    if (k > 0) wait_for_peers();
    world.publish_next_tick();
    bus.spin_once(std::chrono::nanoseconds(0));
  }
  wait_for_peers();
  const auto drained = steady_clock::now() + seconds(drain_s);
  while (steady_clock::now() < drained) bus.spin_once(std::chrono::milliseconds(1));
}

}  // namespace

PipelineNodeConfigs pipeline_node_configs(const PipelineSettings& settings,
                                          const sim::ScenarioConfig& scenario) {
  std::string error;
  const auto site = sim::scenario_site(scenario, &error);
  if (!site) throw std::runtime_error(error);
  PipelineNodeConfigs nodes;
  std::vector<std::string> agent_ids;
  for (const sim::AgentState& a : site->agents) {
    agents::AgentNodeConfig c;
    c.agent_id = a.agent_id;
    c.scenario = settings.scenario_file;
    c.detector = settings.detector;
    c.link = settings.link;
    nodes.agents.push_back(std::move(c));
    agent_ids.push_back(a.agent_id);
  }
  nodes.world.lock_step_nodes = agent_ids;
  nodes.world.closed_loop = settings.closed_loop;
  for (FusionNodeConfig f : settings.fusions) {
    f.wait_for = agent_ids;
    f.scenario = settings.scenario_file;  // its buildings block views (plausibility)
    nodes.world.lock_step_nodes.push_back(f.node_name);
    nodes.fusions.push_back(std::move(f));
  }
  return nodes;
}

PipelineResult run_pipeline(const PipelineSettings& settings) {
  PipelineResult result;
  const sim::ScenarioConfig scenario =
      settings.scenario_file.empty()
          ? settings.scenario
          : config::load_file<sim::ScenarioConfig>(settings.scenario_file);
  std::string error;
  std::unique_ptr<sim::WorldSource> world = sim::make_generated_world(scenario, &error);
  if (!world) throw std::runtime_error(error);
  const PipelineNodeConfigs nodes = pipeline_node_configs(settings, scenario);

  SystemClock clock;
  const std::unique_ptr<bus::Bus> owned_bus =
      settings.bus == bus::BusKind::kInProcess
          ? std::make_unique<bus::InProcessBus>(clock)
          : bus::make_bus(settings.bus, settings.dds, "pipeline", clock);
  bus::Bus& bus = *owned_bus;
  auto* const inproc = dynamic_cast<bus::InProcessBus*>(&bus);
  std::vector<std::unique_ptr<agents::AgentNode>> agent_nodes;
  for (const agents::AgentNodeConfig& c : nodes.agents) {
    agent_nodes.push_back(std::make_unique<agents::AgentNode>(bus, c, scenario));
    result.agent_ids.push_back(c.agent_id);
  }
  std::vector<std::unique_ptr<FusionNode>> fusion_nodes;
  sim::WorldNodeConfig world_config = nodes.world;
  // The buildings block views in fusion's plausibility check (as cooperrisk-fusion
  // does with its `scenario`).
  const auto site = sim::scenario_site(scenario, &error);
  const std::vector<geometry::Polygon> blockers =
      site ? fusion::view_blockers_of(site->occluders) : std::vector<geometry::Polygon>{};
  for (const FusionNodeConfig& f : nodes.fusions)
    fusion_nodes.push_back(std::make_unique<FusionNode>(bus, f, blockers));
  AddedNodes added = settings.add_nodes ? settings.add_nodes(bus, *world) : AddedNodes{};
  for (const std::string& name : added.lock_step_names)
    world_config.lock_step_nodes.push_back(name);

  // Collectors: every message of interest, filed under its tick.
  msg::GroundTruth current;
  std::vector<bus::Subscription<msg::DetectionFrame>> detection_subs;
  std::vector<bus::Subscription<msg::FusedObjects>> object_subs;
  std::map<std::string, ViewRecord> open;  // per fusion node: this tick's record
  for (const FusionNodeConfig& f : settings.fusions) {
    const std::string name = f.node_name;
    detection_subs.push_back(bus.subscribe<msg::DetectionFrame>(
        f.fused_detections_topic, bus::QoS::reliable(100),
        [&open, name](const msg::DetectionFrame& d, const bus::SampleInfo&) {
          open[name].detections[d.agent_id] = d;
        }));
    object_subs.push_back(bus.subscribe<msg::FusedObjects>(
        f.fused_objects_topic, bus::QoS::reliable(100),
        [&open, name](const msg::FusedObjects& o, const bus::SampleInfo&) {
          open[name].objects[o.ego_id] = o;
        }));
  }
  auto own_sub =
      bus.subscribe<msg::DetectionFrame>("v2x/ego_detections",
                                         bus::QoS::reliable(100).in_partition(bus::kAnyPartition),
                                         [&](const msg::DetectionFrame& d, const bus::SampleInfo&) {
                                           result.own_frames[current.stamp_ns].push_back(d);
                                         });
  auto shared_sub =
      bus.subscribe<msg::DetectionFrame>("v2x/detections",
                                         bus::QoS::reliable(100).in_partition(bus::kAnyPartition),
                                         [&](const msg::DetectionFrame& d, const bus::SampleInfo&) {
                                           result.shared_frames[current.stamp_ns].push_back(d);
                                         });
  auto truth_sub = bus.subscribe<msg::GroundTruth>(
      "v2x/ground_truth", bus::QoS::reliable(10),
      [&](const msg::GroundTruth& g, const bus::SampleInfo&) { current = g; });

  sim::WorldNode world_node(bus, *world, world_config);
  const auto started = std::chrono::steady_clock::now();
  const int ticks = static_cast<int>(std::lround(settings.duration_s * world_config.rate_hz));
  if (inproc != nullptr) {
    for (int k = 0; k < ticks; ++k) {
      world_node.publish_next_tick();
      inproc->spin_until_idle();
      if (!world_node.peers_caught_up()) throw std::runtime_error("lock-step broken");
      for (auto& [name, record] : open) {
        record.truth = current;
        result.ticks[name].push_back(std::move(record));
      }
      open.clear();
    }
  } else {
    run_over_dds(bus, world_node, ticks, settings.dds_drain_s);
    result.own_frames.clear();
    result.shared_frames.clear();
  }
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  for (std::size_t i = 0; i < fusion_nodes.size(); ++i) {
    result.fusion_counters[settings.fusions[i].node_name] = fusion_nodes[i]->counters();
  }
  return result;
}

/// AP@0.5 and centre error of one fusion node's fused detections over a run, all egos.
ViewScore score_detections(const std::vector<ViewRecord>& ticks, const EvaluationRange& range,
                           std::size_t skip_ticks) {
  ViewScore score;
  std::vector<eval::ApFrame> frames;
  double error_sum = 0.0;
  for (std::size_t k = skip_ticks; k < ticks.size(); ++k) {
    const ViewRecord& r = ticks[k];
    for (const auto& [ego, frame] : r.detections) {
      eval::ApFrame f;
      f.detections = frame.detections;
      f.ground_truth = ground_truth_in_view(r.truth, ego, frame.sensor_pose, range);
      // Centre error: greedy by score, each GT box used once, within 2 m.
      std::vector<bool> used(f.ground_truth.size(), false);
      for (const msg::Detection& d : f.detections) {
        double best = 2.0;
        std::size_t best_i = f.ground_truth.size();
        for (std::size_t i = 0; i < f.ground_truth.size(); ++i) {
          const double dist =
              std::hypot(d.box.x_m - f.ground_truth[i].x_m, d.box.y_m - f.ground_truth[i].y_m);
          if (!used[i] && dist <= best) {
            best = dist;
            best_i = i;
          }
        }
        if (best_i < f.ground_truth.size()) {
          used[best_i] = true;
          error_sum += best;
          ++score.position_matches;
        }
      }
      frames.push_back(std::move(f));
      ++score.views;
    }
  }
  score.ap = eval::average_precision(frames);
  if (score.position_matches > 0) score.mean_position_error_m = error_sum / score.position_matches;
  return score;
}

FusionNodeConfig fusion_named(const std::string& name, PerceptionMode mode) {
  FusionNodeConfig c;
  c.node_name = name;
  c.mode = mode;
  c.fused_objects_topic = name + "/fused_objects";
  c.fused_detections_topic = name + "/fused_detections";
  return c;
}

}  // namespace cooperrisk::eval
