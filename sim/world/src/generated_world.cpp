// The generated world: a built-in junction, its traffic, and the scenario's agents.
#include <cmath>
#include <sstream>

#include "cooperrisk/core/random.hpp"
#include "cooperrisk/sim/detail/text.hpp"
#include "cooperrisk/sim/scenario.hpp"

namespace cooperrisk::sim {
namespace {

constexpr std::uint64_t kLayoutStream = 1;
constexpr std::uint64_t kTrafficStream = 2;

using detail::concat;

class GeneratedWorld final : public WorldSource {
 public:
  struct Agent {
    GeneratedAgentConfig config;
    std::uint32_t object_id = 0;  // CAVs
    msg::Pose3 rsu;               // RSUs: the sensor mount
  };

  GeneratedWorld(Layout layout, const ScenarioConfig& config)
      : layout_(std::move(layout)),
        sim_(layout_, config.traffic, derive_seed(config.seed, kTrafficStream)),
        warmup_s_(config.warmup_s) {}

  bool setup(const ScenarioConfig& config, std::string* error) {
    sim_.populate();
    sim_.run_until(warmup_s_);
    for (std::size_t i = 0; i < config.agents.size(); ++i) {
      const GeneratedAgentConfig& a = config.agents[i];
      const std::string key = concat("agents[", i, "].");
      for (std::size_t j = 0; j < i; ++j) {
        if (config.agents[j].id == a.id)
          return fail(error, key + "id: duplicate agent id \"" + a.id + "\"");
      }
      if (a.id.empty()) return fail(error, key + "id: must not be empty");
      Agent agent{a, 0, {}};
      if (a.kind == AgentKind::kCav) {
        VehicleRequest request;
        request.agent_id = a.id;
        request.from_arm = a.from_arm;
        request.to_arm = a.to_arm;
        request.distance_to_stop_line_m = a.distance_to_stop_line_m;
        request.speed_mps = a.speed_mps;
        std::string why;
        const auto id = sim_.add_vehicle(request, &why);
        if (!id) return fail(error, key + why);
        agent.object_id = *id;
      } else {
        std::string why;
        const auto pose = rsu_pose(layout_, a, &why);
        if (!pose) return fail(error, key + why);
        agent.rsu = *pose;
      }
      agents_.push_back(std::move(agent));
    }
    return true;
  }

  void advance_to(double t_s) override { sim_.run_until(warmup_s_ + t_s); }
  [[nodiscard]] double time_s() const override { return sim_.time_s() - warmup_s_; }

  [[nodiscard]] std::vector<msg::GroundTruthObject> objects() const override {
    std::vector<msg::GroundTruthObject> out;
    for (const ParticipantState& p : sim_.participants()) out.push_back(to_ground_truth(p));
    return out;
  }

  [[nodiscard]] std::vector<AgentState> agents() const override {
    const auto participants = sim_.participants();
    std::vector<AgentState> out;
    for (const Agent& a : agents_) {
      AgentState s;
      s.agent_id = a.config.id;
      s.kind = a.config.kind;
      if (a.config.kind == AgentKind::kCav) {
        s.object_id = a.object_id;
        for (const ParticipantState& p : participants) {
          if (p.id != a.object_id) continue;
          s.pose = {p.x_m, p.y_m, 0.0, 0.0, 0.0, p.yaw_rad};
          s.speed_mps = p.speed_mps;
        }
      } else {
        s.pose = a.rsu;
      }
      out.push_back(std::move(s));
    }
    return out;
  }

  [[nodiscard]] const map::LaneGraph* lane_graph() const override { return &layout_.graph; }

  bool set_cav_state(const std::string& agent_id, double x_m, double y_m, double yaw_rad,
                     double speed_mps) override {
    for (const Agent& a : agents_) {
      if (a.config.id == agent_id && a.config.kind == AgentKind::kCav) {
        return sim_.set_external_state(a.object_id, x_m, y_m, yaw_rad, speed_mps);
      }
    }
    return false;
  }

  [[nodiscard]] std::optional<double> end_time_s() const override { return std::nullopt; }

 private:
  static bool fail(std::string* error, std::string message) {
    if (error != nullptr) *error = std::move(message);
    return false;
  }

  Layout layout_;
  TrafficSim sim_;
  double warmup_s_;
  std::vector<Agent> agents_;
};

}  // namespace

std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream) {
  return random::splitmix64(seed + 0x9E3779B97F4A7C15ull * stream);
}

std::uint64_t layout_seed(const ScenarioConfig& config) {
  return derive_seed(config.seed, kLayoutStream);
}

std::optional<msg::Pose3> rsu_pose(const Layout& layout, const GeneratedAgentConfig& agent,
                                   std::string* error) {
  const CornerPose* found = nullptr;
  std::string names;
  for (const CornerPose& c : layout.corners) {
    names += (names.empty() ? "" : ", ") + c.name;
    if (c.name == agent.corner) found = &c;
  }
  if (found == nullptr) {
    if (error != nullptr) {
      *error =
          concat("corner: unknown corner \"", agent.corner, "\" (this layout has ", names, ")");
    }
    return std::nullopt;
  }
  if (!(agent.mast_height_m >= 4.0 && agent.mast_height_m <= 30.0)) {
    if (error != nullptr)
      *error = concat("mast_height_m: must be in [4, 30] (got ", agent.mast_height_m, ")");
    return std::nullopt;
  }
  return msg::Pose3{found->x_m, found->y_m, agent.mast_height_m, 0.0, 0.0, found->yaw_rad};
}

msg::GroundTruthObject to_ground_truth(const ParticipantState& p) {
  msg::GroundTruthObject o;
  o.object_id = p.id;
  o.agent_id = p.agent_id;
  o.object_class = p.object_class;
  o.box = {p.x_m, p.y_m, p.height_m / 2.0, p.length_m, p.width_m, p.height_m, p.yaw_rad};
  o.vx_mps = p.speed_mps * std::cos(p.yaw_rad);
  o.vy_mps = p.speed_mps * std::sin(p.yaw_rad);
  return o;
}

std::unique_ptr<WorldSource> make_generated_world(const ScenarioConfig& config,
                                                  std::string* error) {
  auto fail = [&](std::string m) -> std::unique_ptr<WorldSource> {
    if (error != nullptr) *error = std::move(m);
    return nullptr;
  };
  if (config.world != WorldKind::kGenerated)
    return fail("world: make_generated_world needs world: generated");
  if (!(config.duration_s > 0.0 && std::isfinite(config.duration_s))) {
    return fail(concat("duration_s: must be positive (got ", config.duration_s, ")"));
  }
  if (!(config.warmup_s >= 0.0 && config.warmup_s <= 3600.0)) {
    return fail(concat("warmup_s: must be in [0, 3600] (got ", config.warmup_s, ")"));
  }
  if (std::string e = validate(config.traffic); !e.empty()) return fail(e);
  LayoutResult layout = build_layout(config.layout, layout_seed(config));
  if (!layout.ok()) return fail(layout.error);
  auto world = std::make_unique<GeneratedWorld>(std::move(*layout.layout), config);
  std::string why;
  if (!world->setup(config, &why)) return fail(why);
  return world;
}

}  // namespace cooperrisk::sim
