#pragma once
// Test fixtures: one fully populated sample of every message type. Every field is
// set to a distinct non-default value derived from `seed`, so a conversion that
// drops or swaps a field fails the defaulted operator== of the round-trip tests.

#include <cstdint>
#include <string>

#include "cooperrisk/msg/messages.hpp"

namespace cooperrisk::test {

inline double v(int seed, int field) { return seed * 100.0 + field + 0.25; }

inline msg::Pose3 sample_pose(int seed, int base) {
  return {v(seed, base), v(seed, base + 1), v(seed, base + 2),
          0.01 * (base + 3), -0.02 * (base + 4), 0.03 * (base + 5)};
}
inline msg::Box3 sample_box(int seed, int base) {
  return {v(seed, base), -v(seed, base + 1), 0.5 + base, 4.5, 1.8, 1.6, -0.01 * (base + 1)};
}

inline msg::AgentInfo sample_agent_info(int seed, std::string id = "cav1") {
  return {std::move(id), msg::AgentKind::kRsu, 1'000'000'007LL * seed + 3, sample_pose(seed, 1),
          sample_pose(seed, 7), 120.5};
}

inline msg::DetectionFrame sample_detection_frame(int seed, std::string id = "cav1") {
  msg::DetectionFrame f;
  f.agent_id = std::move(id);
  f.sequence_number = 4000000000U - static_cast<unsigned>(seed);
  f.capture_stamp_ns = 1'700'000'000'123'456'789LL + seed;
  f.publish_stamp_ns = f.capture_stamp_ns + 150'000'000;
  f.sensor_pose = sample_pose(seed, 3);
  for (int i = 0; i < 3; ++i) {
    msg::Detection d;
    d.object_class = i == 0 ? msg::ObjectClass::kTruck : msg::ObjectClass::kPedestrian;
    d.score = 0.25F + 0.25F * static_cast<float>(i);
    d.box = sample_box(seed, 10 * i);
    d.has_velocity = i != 1;
    d.vx_mps = v(seed, i) * 0.01;
    d.vy_mps = -v(seed, i) * 0.02;
    f.detections.push_back(d);
  }
  return f;
}

inline msg::FusedObjects sample_fused_objects(int seed, std::string ego = "cav1") {
  msg::FusedObjects m;
  m.ego_id = std::move(ego);
  m.stamp_ns = 5'000'000'000LL + seed;
  m.capture_stamp_ns = 4'900'000'000LL + seed;
  m.ego_pose = sample_pose(seed, 2);
  m.perception_mode = "v2x";
  m.agents_fused = 3;
  for (int i = 0; i < 2; ++i) {
    msg::TrackedObject o;
    o.track_id = 70000U + static_cast<unsigned>(i);
    o.object_class = msg::ObjectClass::kCyclist;
    o.box = sample_box(seed, 5 + i);
    o.vx_mps = 3.5 + i;
    o.vy_mps = -1.25;
    o.score = 0.75F - 0.125F * static_cast<float>(i);
    o.ax_mps2 = 0.5 * (i + 1);
    o.ay_mps2 = -0.25;
    o.yaw_rate_radps = 0.0625 * (i + 1);
    for (int k = 0; k < 16; ++k) o.covariance[k] = 0.1 * (k + 1) + i;
    for (int h = 0; h < 5; ++h) {
      o.history.push_back({m.stamp_ns - 500'000'000LL * (5 - h), v(seed, h), -v(seed, h), 0.1 * h,
                           1.0 + h, -2.0 - h});
    }
    m.objects.push_back(std::move(o));
  }
  return m;
}

inline msg::PredictionSet sample_prediction_set(int seed, std::string ego = "cav1") {
  msg::PredictionSet p;
  p.ego_id = std::move(ego);
  p.stamp_ns = 6'000'000'000LL + seed;
  p.capture_stamp_ns = 5'900'000'000LL + seed;
  p.ego_pose = sample_pose(seed, 4);
  p.joint_modes = true;
  p.predictor = "map";
  for (int i = 0; i < 2; ++i) {
    msg::ObjectPrediction o;
    o.track_id = 12U + static_cast<unsigned>(i);
    o.object_class = msg::ObjectClass::kBus;
    for (int j = 0; j < 3; ++j) {
      msg::PredictedMode mode;
      mode.weight = j == 0 ? 0.5 : 0.25;
      for (int k = 1; k <= 6; ++k) {
        mode.steps.push_back({0.5 * k, v(seed, k), v(seed, j), 0.1 * k, 0.2 * k, -0.3 + 0.1 * j,
                              0.05 * k, 8.0 + j});
      }
      o.modes.push_back(std::move(mode));
    }
    p.objects.push_back(std::move(o));
  }
  return p;
}

/// A risk map on the paper's grid (282 x 160, 7 steps): float cells are 1.26 MB,
/// uint16 cells 0.63 MB. Smaller grids via `cols`/`rows`.
inline msg::RiskMap sample_risk_map(int seed, std::string ego = "cav1",
                                    msg::CellEncoding encoding = msg::CellEncoding::kFloat32,
                                    std::uint32_t cols = 282, std::uint32_t rows = 160) {
  msg::RiskMap r;
  r.ego_id = std::move(ego);
  r.stamp_ns = 7'000'000'000LL + seed;
  r.capture_stamp_ns = 6'900'000'000LL + seed;
  r.ego_pose = sample_pose(seed, 5);
  r.origin_x_m = -70.4;
  r.origin_y_m = -40.0;
  r.cell_size_m = 0.5;
  r.cols = cols;
  r.rows = rows;
  for (int k = 0; k < 7; ++k) r.step_times_s.push_back(0.5 * k);
  r.encoding = encoding;
  const std::size_t n = r.declared_cells();
  if (encoding == msg::CellEncoding::kFloat32) {
    r.scale = 1.0;
    r.cells_f32.resize(n);
    for (std::size_t i = 0; i < n; ++i) r.cells_f32[i] = static_cast<float>((i * 7 + seed) % 1000) * 0.01F;
  } else {
    r.scale = 1e-3;
    r.cells_u16.resize(n);
    for (std::size_t i = 0; i < n; ++i) r.cells_u16[i] = static_cast<std::uint16_t>((i * 13 + seed) % 65535);
  }
  return r;
}

inline msg::Plan sample_plan(int seed, std::string ego = "cav1") {
  msg::Plan p;
  p.ego_id = std::move(ego);
  p.stamp_ns = 8'000'000'000LL + seed;
  p.capture_stamp_ns = 7'900'000'000LL + seed;
  p.status = msg::PlanStatus::kFallback;
  p.route = "left_turn";
  p.iterations = 150;
  p.solve_time_s = 0.0042;
  for (int k = 0; k < 30; ++k) {
    p.states.push_back({0.1 * k, v(seed, k), 10.0 - 0.1 * k, 0.01 * k, -0.001 * k, v(seed, k) + 1,
                        -v(seed, k), 0.02 * k});
    p.controls.push_back({-0.5 + 0.01 * k, 0.002 * k});
  }
  p.costs = {{"risk", 12.5 + seed}, {"tracking", 3.25}};
  return p;
}

inline msg::Status sample_status(int seed, std::string node = "fusion_server") {
  return {std::move(node), 9'000'000'000LL + seed, msg::Health::kDegraded, "agent rsu2 stale",
          {{"fusion", 0.0021}, {"tracking", 0.0007 + seed * 1e-6}},
          {{"rejected_frames", 3U + static_cast<unsigned>(seed)}, {"frames", 18446744073709551615ULL}}};
}

inline msg::Clock sample_clock(int seed) {
  return {123'456'789'012LL + seed, 987654321ULL + static_cast<unsigned>(seed)};
}

inline msg::GroundTruth sample_ground_truth(int seed) {
  msg::GroundTruth g;
  g.stamp_ns = 10'000'000'000LL + seed;
  g.frame = 42U + static_cast<unsigned>(seed);
  for (int i = 0; i < 4; ++i) {
    g.objects.push_back({static_cast<std::uint32_t>(i + 1), i == 0 ? "cav1" : "",
                         msg::ObjectClass::kMotorcycle, sample_box(seed, i), 1.5 * i, -0.5 * i});
  }
  return g;
}

/// sample<T>(seed): the fixture of message type T.
template <class T>
T sample(int seed);
template <> inline msg::AgentInfo sample(int s) { return sample_agent_info(s); }
template <> inline msg::DetectionFrame sample(int s) { return sample_detection_frame(s); }
template <> inline msg::FusedObjects sample(int s) { return sample_fused_objects(s); }
template <> inline msg::PredictionSet sample(int s) { return sample_prediction_set(s); }
template <> inline msg::RiskMap sample(int s) { return sample_risk_map(s, "cav1", msg::CellEncoding::kUint16, 40, 20); }
template <> inline msg::Plan sample(int s) { return sample_plan(s); }
template <> inline msg::Status sample(int s) { return sample_status(s); }
template <> inline msg::Clock sample(int s) { return sample_clock(s); }
template <> inline msg::GroundTruth sample(int s) { return sample_ground_truth(s); }

}  // namespace cooperrisk::test
