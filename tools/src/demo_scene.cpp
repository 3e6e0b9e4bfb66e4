#include "demo_scene.hpp"

#include <cmath>

namespace cooperrisk::tools {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Mover {
  const char* agent_id;  // "" for non-agents
  msg::ObjectClass cls;
  double x0, y0, yaw, speed, length, width, height;
};

// A four-way crossing at the origin: two CAVs approaching, crossing traffic, a
// pedestrian on a crosswalk. Roadside units stand at two corners.
constexpr Mover kMovers[] = {
    {"cav1", msg::ObjectClass::kCar, -40, -1.75, 0, 10, 4.8, 1.9, 1.6},
    {"cav2", msg::ObjectClass::kCar, 1.75, -45, kPi / 2, 9, 4.8, 1.9, 1.6},
    {"", msg::ObjectClass::kCar, 35, 1.75, kPi, 11, 4.6, 1.8, 1.5},
    {"", msg::ObjectClass::kTruck, -1.75, 50, -kPi / 2, 7, 9.0, 2.5, 3.2},
    {"", msg::ObjectClass::kCyclist, -25, -5.0, 0, 5, 1.8, 0.7, 1.7},
    {"", msg::ObjectClass::kPedestrian, 8, -9, kPi / 2, 1.3, 0.6, 0.6, 1.8},
};

msg::Box3 box_at(const Mover& m, double t) {
  return {m.x0 + std::cos(m.yaw) * m.speed * t,
          m.y0 + std::sin(m.yaw) * m.speed * t,
          m.height / 2,
          m.length,
          m.width,
          m.height,
          m.yaw};
}

// World -> frame of `pose` (planar).
msg::Box3 to_frame(const msg::Box3& b, const msg::Pose3& pose) {
  const double dx = b.x_m - pose.x_m, dy = b.y_m - pose.y_m;
  const double c = std::cos(-pose.yaw_rad), s = std::sin(-pose.yaw_rad);
  msg::Box3 out = b;
  out.x_m = c * dx - s * dy;
  out.y_m = s * dx + c * dy;
  out.z_m = b.z_m - pose.z_m;
  out.yaw_rad = std::remainder(b.yaw_rad - pose.yaw_rad, 2 * kPi);
  return out;
}

}  // namespace

DemoScene make_demo_scene(double t_s) {
  DemoScene s;
  const auto stamp = static_cast<std::int64_t>(std::llround(t_s * 1e9));
  s.clock = {stamp, static_cast<std::uint64_t>(std::llround(t_s * 10))};
  s.ground_truth.stamp_ns = stamp;
  s.ground_truth.frame = s.clock.tick;
  std::uint32_t id = 1;
  for (const auto& m : kMovers) {
    const auto b = box_at(m, t_s);
    s.ground_truth.objects.push_back(
        {id++, m.agent_id, m.cls, b, std::cos(m.yaw) * m.speed, std::sin(m.yaw) * m.speed});
  }

  const auto agent = [&](const char* name, msg::AgentKind kind, msg::Pose3 pose) {
    msg::AgentInfo a{name,
                     kind,
                     stamp,
                     pose,
                     {0, 0, kind == msg::AgentKind::kCav ? 1.9 : 0.0, 0, 0, 0},
                     kind == msg::AgentKind::kCav ? 120.0 : 100.0};
    s.agents.push_back(a);
  };
  for (const auto& o : s.ground_truth.objects) {
    if (!o.agent_id.empty()) {
      agent(o.agent_id.c_str(), msg::AgentKind::kCav,
            {o.box.x_m, o.box.y_m, 0, 0, 0, o.box.yaw_rad});
    }
  }
  agent("rsu1", msg::AgentKind::kRsu, {12, 12, 5.0, 0, 0, -3 * kPi / 4});
  agent("rsu2", msg::AgentKind::kRsu, {-12, -12, 5.0, 0, 0, kPi / 4});

  std::uint32_t seq = static_cast<std::uint32_t>(s.clock.tick);
  for (const auto& a : s.agents) {
    msg::Pose3 sensor = a.shared_pose;
    sensor.z_m += a.sensor_extrinsics.z_m;
    msg::DetectionFrame f{a.agent_id, seq, stamp, stamp + 100'000'000, sensor, {}};
    for (const auto& o : s.ground_truth.objects) {
      if (o.agent_id == a.agent_id) continue;  // an agent does not detect itself
      const auto local = to_frame(o.box, sensor);
      if (std::hypot(local.x_m, local.y_m) > a.sensor_range_m) continue;
      f.detections.push_back({o.object_class, 0.9F, local, true, o.vx_mps, o.vy_mps});
    }
    s.detections.push_back(std::move(f));
  }

  const msg::Pose3 ego = s.agents.front().shared_pose;
  s.fused = {"cav1", stamp, stamp, ego, "gt", 1, {}};
  s.predictions = {"cav1", stamp, stamp, ego, false, "demo_constant_velocity", {}};
  for (const auto& o : s.ground_truth.objects) {
    if (o.agent_id == "cav1") continue;
    const auto local = to_frame(o.box, ego);
    const double c = std::cos(-ego.yaw_rad), sn = std::sin(-ego.yaw_rad);
    const double vx = c * o.vx_mps - sn * o.vy_mps, vy = sn * o.vx_mps + c * o.vy_mps;
    msg::TrackedObject t;
    t.track_id = o.object_id;
    t.object_class = o.object_class;
    t.score = 1.0F;
    t.box = local;
    t.vx_mps = vx;
    t.vy_mps = vy;
    for (int k = 0; k < 4; ++k) t.covariance[static_cast<std::size_t>(k * 5)] = 0.25;
    for (int h = 4; h >= 1; --h) {
      t.history.push_back({stamp - h * 500'000'000LL, local.x_m - vx * 0.5 * h,
                           local.y_m - vy * 0.5 * h, local.yaw_rad, vx, vy});
    }
    s.fused.objects.push_back(t);
    msg::PredictedMode mode{1.0, {}};
    for (int k = 1; k <= 6; ++k) {
      const double dt = 0.5 * k;
      mode.steps.push_back({dt, local.x_m + vx * dt, local.y_m + vy * dt, 0.3 + 0.2 * dt,
                            0.3 + 0.2 * dt, 0.0, local.yaw_rad, std::hypot(vx, vy)});
    }
    s.predictions.objects.push_back({o.object_id, o.object_class, {mode}});
  }

  // Risk map on the paper's ego grid: x in [-70.4, 70.4], y in [-40, 40], 0.5 m.
  auto& r = s.risk_map;
  r = {"cav1", stamp, stamp, ego, -70.4, -40.0, 0.5, 282, 160, {}, msg::CellEncoding::kFloat32,
       1.0,    {},    {}};
  for (int k = 0; k <= 6; ++k) r.step_times_s.push_back(0.5 * k);
  r.cells_f32.assign(r.declared_cells(), 0.0F);
  for (std::size_t k = 0; k < r.step_times_s.size(); ++k) {
    for (const auto& o : s.predictions.objects) {
      const auto& step = k == 0 ? o.modes[0].steps[0] : o.modes[0].steps[k - 1];
      const double sigma = step.sigma_x_m + 1.5;
      for (std::uint32_t row = 0; row < r.rows; ++row) {
        const double y = r.origin_y_m + (row + 0.5) * r.cell_size_m - step.y_m;
        if (std::abs(y) > 4 * sigma) continue;
        for (std::uint32_t col = 0; col < r.cols; ++col) {
          const double x = r.origin_x_m + (col + 0.5) * r.cell_size_m - step.x_m;
          if (std::abs(x) > 4 * sigma) continue;
          r.cells_f32[(k * r.rows + row) * r.cols + col] +=
              static_cast<float>(std::exp(-(x * x + y * y) / (2 * sigma * sigma)));
        }
      }
    }
  }

  s.plan = {"cav1", stamp, stamp, msg::PlanStatus::kOk, "straight", 0, 0.0, {}, {}, {}};
  for (int k = 0; k <= 30; ++k) {
    const double t = 0.1 * k, v = 10.0, sm = v * t;
    s.plan.states.push_back({t, sm, v, 0, 0, ego.x_m + sm * std::cos(ego.yaw_rad),
                             ego.y_m + sm * std::sin(ego.yaw_rad), ego.yaw_rad});
    if (k < 30) s.plan.controls.push_back({0.0, 0.0});
  }
  s.plan.costs = {{"risk", 0.0}, {"tracking", 0.0}};
  s.status = {
      "demo", stamp, msg::Health::kOk, "bus check", {{"scene", 0.0}}, {{"frames", s.clock.tick}}};
  return s;
}

}  // namespace cooperrisk::tools
