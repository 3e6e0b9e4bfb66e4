// Late fusion and the input gate on a realistic tick: four agents (two CAVs, two
// roadside units pitched 6 deg) around a four-arm intersection with about 150 objects,
// each agent reporting the 100 objects nearest to it, so most objects are seen two to
// four times. Shared poses carry 0.2 m / 0.2 deg noise, boxes 0.2 m / 3 deg; cav2's
// frame is 200 ms old and is compensated through a motion lookup, the RSUs' through
// their own velocities. Baseline in the same run: NMS by the O(n^2) greedy loop.
// Run: build/fusion/tests/fusion/cooperrisk_fusion_bench --benchmark_repetitions=5
//        --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "cooperrisk/fusion/bev_nms.hpp"
#include "cooperrisk/fusion/input_gate.hpp"
#include "cooperrisk/fusion/late_fusion.hpp"
#include "cooperrisk/fusion/plausibility.hpp"
#include "cooperrisk/fusion/tracker.hpp"
#include "cooperrisk/geometry/bev_iou.hpp"
#include "cooperrisk/geometry/transform.hpp"

namespace cooperrisk::fusion {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr std::int64_t kTickNs = 1'000'000'000'000;
constexpr std::int64_t kMs = 1'000'000;
constexpr std::size_t kPerAgent = 100;

struct Object {
  msg::Box3 box;  // world
  double vx_mps;
  double vy_mps;
  msg::ObjectClass object_class;
};

// Vehicles in four lanes on each arm, 7-12 m apart, and pedestrians at the corners.
std::vector<Object> intersection(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> gap(7.0, 12.0);
  std::uniform_real_distribution<double> speed(4.0, 14.0);
  std::vector<Object> out;
  const double lanes[] = {-5.25, -1.75, 1.75, 5.25};
  for (const bool along_x : {true, false}) {
    for (const double lane : lanes) {
      const double dir = lane > 0 ? -1.0 : 1.0;  // right-hand traffic
      for (double s = -60.0; s < 60.0; s += gap(rng)) {
        if (std::abs(s) < 9.0) continue;  // the junction box itself
        const double v = dir * speed(rng);
        const double yaw = along_x ? (dir > 0 ? 0.0 : kPi) : (dir > 0 ? kPi / 2 : -kPi / 2);
        Object o{{along_x ? s : -lane, along_x ? lane : s, 0.8, 4.6, 1.9, 1.6, yaw},
                 along_x ? v : 0.0,
                 along_x ? 0.0 : v,
                 msg::ObjectClass::kCar};
        out.push_back(o);
      }
    }
  }
  std::uniform_real_distribution<double> corner(-3.0, 3.0);
  for (int i = 0; i < 24; ++i) {
    const double cx = (i % 2 == 0 ? 1.0 : -1.0) * 10.0;
    const double cy = (i % 4 < 2 ? 1.0 : -1.0) * 10.0;
    out.push_back({{cx + corner(rng), cy + corner(rng), 0.9, 0.6, 0.6, 1.7, 0.0},
                   1.0,
                   0.0,
                   msg::ObjectClass::kPedestrian});
  }
  return out;
}

struct Agent {
  const char* id;
  msg::Pose3 sensor;  // true world pose
  bool own_velocity;
  std::int64_t age_ns;
};

const Agent kAgents[] = {
    {"cav1", {-15, -1.75, 1.9, 0, 0, 0}, false, 0},
    {"cav2", {20, 1.75, 1.9, 0, 0, kPi}, false, 200 * kMs},
    {"rsu1", {12, 12, 6, 0, 6 * kPi / 180, -3 * kPi / 4}, true, 100 * kMs},
    {"rsu2", {-12, -12, 6, 0, 6 * kPi / 180, kPi / 4}, true, 150 * kMs},
};

// The agent's 100 nearest objects, with detection noise, in its sensor frame.
SourceFrame observe(const Agent& agent, const std::vector<Object>& objects, std::mt19937_64& rng) {
  std::normal_distribution<double> pos(0.0, 0.2);
  std::normal_distribution<double> yaw(0.0, 3.0 * kPi / 180);
  std::uniform_real_distribution<float> score(0.25F, 0.95F);
  std::vector<const Object*> seen;
  for (const Object& o : objects) seen.push_back(&o);
  const auto dist = [&](const Object* o) {
    return std::hypot(o->box.x_m - agent.sensor.x_m, o->box.y_m - agent.sensor.y_m);
  };
  std::sort(seen.begin(), seen.end(), [&](auto* a, auto* b) { return dist(a) < dist(b); });
  seen.resize(std::min(kPerAgent, seen.size()));

  const geometry::Transform3 world_from_sensor = geometry::to_transform(agent.sensor);
  SourceFrame f{agent.id, agent.age_ns == 0, agent.sensor, kTickNs - agent.age_ns, {}};
  for (const Object* o : seen) {
    msg::Box3 noisy = o->box;
    noisy.x_m += pos(rng);
    noisy.y_m += pos(rng);
    noisy.yaw_rad += yaw(rng);
    msg::Detection d{
        o->object_class,    score(rng), geometry::box_to_child(noisy, world_from_sensor),
        agent.own_velocity, 0.0,        0.0};
    if (agent.own_velocity) {
      const geometry::Vec3 v = world_from_sensor.rotate_inverse({o->vx_mps, o->vy_mps, 0.0});
      d.vx_mps = v.x;
      d.vy_mps = v.y;
    }
    f.detections.push_back(d);
  }
  // What fusion gets is the shared, noisy pose.
  if (!f.ego_own) {
    f.sensor_pose.x_m += pos(rng);
    f.sensor_pose.y_m += pos(rng);
    f.sensor_pose.yaw_rad += 0.2 * kPi / 180 * (pos(rng) / 0.2);
  }
  return f;
}

struct Scene {
  std::vector<Object> objects;
  std::vector<SourceFrame> frames;
  msg::Pose3 ego;
};

const Scene& scene() {
  static const Scene s = [] {
    std::mt19937_64 rng(2024);
    Scene out;
    out.objects = intersection(rng);
    for (const Agent& a : kAgents) out.frames.push_back(observe(a, out.objects, rng));
    out.ego = kAgents[0].sensor;
    out.ego.z_m = 0.0;
    return out;
  }();
  return s;
}

// Stands in for the tracker: the velocity of the nearest object within 2 m.
MotionLookup nearest_object_lookup(const std::vector<Object>& objects) {
  return [&objects](const msg::Box3& box, std::int64_t) -> std::optional<Velocity2> {
    for (const Object& o : objects) {
      if (std::hypot(o.box.x_m - box.x_m, o.box.y_m - box.y_m) < 2.0) {
        return Velocity2{o.vx_mps, o.vy_mps};
      }
    }
    return std::nullopt;
  };
}

void BM_Fuse4Agents100Detections(benchmark::State& state) {
  const Scene& s = scene();
  const MotionLookup lookup = nearest_object_lookup(s.objects);
  FusionResult r;
  for (auto _ : state) {
    r = fuse(FusionConfig{}, s.ego, s.frames, kTickNs, lookup);
    benchmark::DoNotOptimize(r.detections.data());
  }
  state.counters["objects"] = static_cast<double>(s.objects.size());
  state.counters["in"] = static_cast<double>(r.counts.in);
  state.counters["suppressed"] = static_cast<double>(r.counts.suppressed);
  state.counters["kept"] = static_cast<double>(r.counts.kept);
  state.counters["propagated"] = static_cast<double>(r.counts.propagated);
}
BENCHMARK(BM_Fuse4Agents100Detections)->Unit(benchmark::kMicrosecond);

// The same without the lookup (its linear scan over the objects is the stand-in's cost,
// not fusion's): cav2's stale detections stay where they were seen.
void BM_Fuse4Agents100DetectionsNoLookup(benchmark::State& state) {
  const Scene& s = scene();
  FusionResult r;
  for (auto _ : state) {
    r = fuse(FusionConfig{}, s.ego, s.frames, kTickNs);
    benchmark::DoNotOptimize(r.detections.data());
  }
  state.counters["kept"] = static_cast<double>(r.counts.kept);
  state.counters["propagated"] = static_cast<double>(r.counts.propagated);
}
BENCHMARK(BM_Fuse4Agents100DetectionsNoLookup)->Unit(benchmark::kMicrosecond);

// The misbehaviour check over the same tick's four frames (each agent a witness of the
// others within 50 m, no buildings), once per tick before fusion.
void BM_Plausibility4Agents100Detections(benchmark::State& state) {
  const Scene& s = scene();
  std::vector<PlausibilitySource> sources;
  for (const SourceFrame& f : s.frames) sources.push_back({&f, 100.0});
  PlausibilityConfig config;
  config.max_stamp_gap_s = 1.0;  // every pair of frames compared (the worst case)
  PlausibilityVerdict v;
  for (auto _ : state) {
    v = check_plausibility(config, sources, {});
    benchmark::DoNotOptimize(v.flagged.data());
  }
  state.counters["witnessed"] = static_cast<double>(v.witnessed);
  state.counters["flagged"] = static_cast<double>(v.flagged_count);
}
BENCHMARK(BM_Plausibility4Agents100Detections)->Unit(benchmark::kMicrosecond);

// The NMS input of the tick above: every detection as an ego-frame box.
struct NmsInput {
  std::vector<msg::Box3> boxes;
  std::vector<float> scores;
};

const NmsInput& nms_input() {
  static const NmsInput in = [] {
    NmsInput out;
    FusionConfig keep_all;
    keep_all.nms_iou_threshold = 1.0;  // IoU > 1 never happens: nothing suppressed
    const Scene& s = scene();
    const MotionLookup lookup = nearest_object_lookup(s.objects);
    for (const FusedDetection& d : fuse(keep_all, s.ego, s.frames, kTickNs, lookup).detections) {
      out.boxes.push_back(d.box_ego);
      out.scores.push_back(d.score);
    }
    return out;
  }();
  return in;
}

void BM_BevNms(benchmark::State& state) {
  const NmsInput& in = nms_input();
  std::size_t kept = 0;
  for (auto _ : state) {
    kept = bev_nms(in.boxes, in.scores, 0.15).size();
    benchmark::DoNotOptimize(kept);
  }
  state.counters["boxes"] = static_cast<double>(in.boxes.size());
  state.counters["kept"] = static_cast<double>(kept);
}
BENCHMARK(BM_BevNms)->Unit(benchmark::kMicrosecond);

// Baseline: greedy NMS comparing each candidate with every kept box.
void BM_BevNmsBruteForce(benchmark::State& state) {
  const NmsInput& in = nms_input();
  std::size_t kept_count = 0;
  for (auto _ : state) {
    std::vector<std::size_t> order(in.boxes.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return in.scores[a] > in.scores[b]; });
    std::vector<std::size_t> kept;
    for (const std::size_t i : order) {
      const bool suppressed = std::any_of(kept.begin(), kept.end(), [&](std::size_t k) {
        return geometry::bev_iou(in.boxes[k], in.boxes[i]) > 0.15;
      });
      if (!suppressed) kept.push_back(i);
    }
    kept_count = kept.size();
    benchmark::DoNotOptimize(kept_count);
  }
  state.counters["kept"] = static_cast<double>(kept_count);
}
BENCHMARK(BM_BevNmsBruteForce)->Unit(benchmark::kMicrosecond);

// The wire frames of the scene, as the gate receives them.
std::vector<msg::DetectionFrame> wire_frames() {
  std::vector<msg::DetectionFrame> out;
  for (const SourceFrame& f : scene().frames) {
    out.push_back({f.agent_id, 1, f.capture_stamp_ns, kTickNs, f.sensor_pose, f.detections});
  }
  return out;
}

// One 100-detection frame through the gate (every rule checked, the frame copied).
void BM_GateOneFrame(benchmark::State& state) {
  InputGate gate;
  (void)gate.on_agent_info({"rsu1", msg::AgentKind::kRsu, kTickNs, {}, {}, 120.0}, kTickNs);
  msg::DetectionFrame f = wire_frames()[2];
  std::int64_t now = kTickNs;
  for (auto _ : state) {
    ++f.sequence_number;
    f.capture_stamp_ns = now;
    now += 100 * kMs;
    const FrameVerdict v = gate.on_frame(f, now);
    benchmark::DoNotOptimize(v.detections_accepted);
  }
  const GateCounters totals = gate.totals();
  state.counters["frames_rejected"] =
      static_cast<double>(totals.frames_received - totals.frames_accepted);
  state.counters["detections"] = static_cast<double>(f.detections.size());
}
BENCHMARK(BM_GateOneFrame)->Unit(benchmark::kMicrosecond);

// A whole tick: four frames through the gate, the active set, and fusion.
void BM_GateAndFuseTick(benchmark::State& state) {
  const Scene& s = scene();
  const MotionLookup lookup = nearest_object_lookup(s.objects);
  std::vector<msg::DetectionFrame> frames = wire_frames();
  InputGate gate;
  std::int64_t tick = kTickNs;
  FusionResult r;
  for (auto _ : state) {
    for (std::size_t a = 0; a < frames.size(); ++a) {
      ++frames[a].sequence_number;
      frames[a].capture_stamp_ns = tick - kAgents[a].age_ns;
      (void)gate.on_frame(frames[a], tick);
    }
    const std::vector<SourceFrame> active = gate.active_frames(tick, "cav1");
    r = fuse(FusionConfig{}, s.ego, active, tick, lookup);
    benchmark::DoNotOptimize(r.detections.data());
    tick += 100 * kMs;
  }
  state.counters["kept"] = static_cast<double>(r.counts.kept);
  state.counters["agents"] = static_cast<double>(r.counts.agents_used);
}
BENCHMARK(BM_GateAndFuseTick)->Unit(benchmark::kMicrosecond);

// The fusion server's whole per-ego tick as the node runs it (issue target: <= 2 ms):
// four frames through the gate, fusion with the tracker as the motion lookup, the
// tracker update, and the confirmed tracks with their histories. The scene is the same
// every tick (objects do not move), so after the first ticks every track is confirmed
// and associated: the steady state of ~130 tracks.
void BM_GateFuseAndTrackTick(benchmark::State& state) {
  const Scene& s = scene();
  std::vector<msg::DetectionFrame> frames = wire_frames();
  InputGate gate;
  Tracker tracker(TrackerConfig{});
  const MotionLookup lookup = [&tracker](const msg::Box3& box, std::int64_t stamp_ns)
      -> std::optional<Velocity2> {
    const auto v = tracker.velocity_at(box, stamp_ns);
    if (!v) return std::nullopt;
    return Velocity2{v->vx_mps, v->vy_mps};
  };
  std::int64_t tick = kTickNs;
  std::vector<TrackInput> inputs;
  std::size_t confirmed = 0;
  for (auto _ : state) {
    for (std::size_t a = 0; a < frames.size(); ++a) {
      ++frames[a].sequence_number;
      frames[a].capture_stamp_ns = tick - kAgents[a].age_ns;
      (void)gate.on_frame(frames[a], tick);
    }
    const std::vector<SourceFrame> active = gate.active_frames(tick, "cav1");
    const FusionResult r = fuse(FusionConfig{}, s.ego, active, tick, lookup);
    inputs.clear();
    for (const FusedDetection& d : r.detections) {
      inputs.push_back({d.object_class, d.score, d.box_world, false, 0.0, 0.0});
    }
    (void)tracker.update(tick, inputs);
    const std::vector<Track> tracks = tracker.confirmed_tracks();
    confirmed = tracks.size();
    benchmark::DoNotOptimize(tracks.data());
    tick += 100 * kMs;
  }
  state.counters["tracks"] = static_cast<double>(confirmed);
}
BENCHMARK(BM_GateFuseAndTrackTick)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace cooperrisk::fusion

BENCHMARK_MAIN();
