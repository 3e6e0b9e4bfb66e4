// `cooperrisk demo`: the main job. First the middleware end to end: one message of
// every type (a small intersection scene) sent to an echo process of the other (or same)
// vendor and back, compared field for field, for every bus pair; then the pipeline's
// stages on the embedded default scenario (world, perception, planning) and their
// outputs: metrics.json, a Table-1-style summary, figures and report.md
// (demo_report.hpp).

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "commands.hpp"
#include "cooperrisk/bus/bus_factory.hpp"
#include "cooperrisk/eval/run_metrics.hpp"
#include "demo_perception.hpp"
#include "demo_planning.hpp"
#include "demo_report.hpp"
#include "demo_scene.hpp"
#include "demo_world.hpp"
#include "echo.hpp"
#include "subprocess.hpp"
#include "wire_size.hpp"

namespace cooperrisk::tools {
namespace {

using namespace std::chrono_literals;
using bus::BusKind;

struct PairSpec {
  const char* name;
  BusKind local;   // this process
  BusKind remote;  // the echo process; inproc: echo legs on the same bus, no process
};
constexpr PairSpec kPairs[] = {
    {"inproc", BusKind::kInProcess, BusKind::kInProcess},
    {"fastdds<->fastdds", BusKind::kFastDds, BusKind::kFastDds},
    {"cyclone<->cyclone", BusKind::kCyclone, BusKind::kCyclone},
    {"fastdds<->cyclone", BusKind::kFastDds, BusKind::kCyclone},
    {"cyclone<->fastdds", BusKind::kCyclone, BusKind::kFastDds},
};

struct Crossing {
  std::string pair, type;
  std::size_t sent = 0, received_equal = 0, bytes = 0;
  double max_round_trip_us = 0;
  std::string error;
};

bool spin_until(bus::Bus& b, const std::function<bool()>& done, std::chrono::milliseconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    b.spin_once(5ms);
  }
  return true;
}

// The handshake sample of a type: a copy of a real message carrying the stamp
// kHandshakeStamp (so its echoes are told apart), and for risk maps a single cell.
// It is small on purpose: a Cyclone reader may drop a fragmented first sample that
// arrives before the writer's first heartbeat (decision 0003).
constexpr std::int64_t kHandshakeStamp = -1;

template <class T>
auto& stamp_of(T& m) {  // T may be const
  if constexpr (requires { m.stamp_ns; }) {
    return m.stamp_ns;
  } else if constexpr (requires { m.capture_stamp_ns; }) {
    return m.capture_stamp_ns;
  } else {
    return m.sim_time_ns;
  }
}

template <class T>
T handshake_sample(const T& m) {
  T h = m;
  if constexpr (std::is_same_v<T, msg::RiskMap>) {
    h.cols = h.rows = 1;
    h.step_times_s = {0.0};
    h.cells_f32.assign(1, 0.0F);
    h.cells_u16.clear();
    h.encoding = msg::CellEncoding::kFloat32;
  }
  stamp_of(h) = kHandshakeStamp;
  return h;
}

// Messages of different keys may be taken in any order (DDS orders per instance
// only), so compare per key, keeping the order within a key.
template <class T>
std::size_t count_equal_per_key(std::vector<T> sent, std::vector<T> got) {
  const auto by_key = [](const T& a, const T& b) { return msg::key_of(a) < msg::key_of(b); };
  std::stable_sort(sent.begin(), sent.end(), by_key);
  std::stable_sort(got.begin(), got.end(), by_key);
  std::size_t equal = 0;
  for (std::size_t i = 0; i < std::min(sent.size(), got.size()); ++i)
    equal += sent[i] == got[i] ? 1 : 0;
  return equal;
}

// Sends `messages` to the echo and checks that they come back unchanged.
template <class T>
Crossing cross(bus::Bus& b, const std::string& pair, const std::string& prefix,
               const std::vector<T>& messages) {
  Crossing c;
  c.pair = pair;
  c.type = std::string(msg::MessageTraits<T>::wire_name);
  std::vector<T> got;
  bool handshake_echoed = false;
  double max_rtt = 0;
  auto s = b.subscribe<T>(
      pong_topic<T>(prefix), echo_qos(), [&](const T& m, const bus::SampleInfo& info) {
        if (stamp_of(m) == kHandshakeStamp) {
          handshake_echoed = true;
          return;
        }
        got.push_back(m);
        max_rtt = std::max(max_rtt, (SystemClock::wall_now_ns() - info.source_stamp_ns) * 1e-3);
      });
  auto p = b.advertise<T>(ping_topic<T>(prefix), echo_qos());
  if (!spin_until(
          b, [&] { return p.status().matched > 0 && s.status().matched > 0; }, 20s)) {
    c.error = "never matched the echo";
    return c;
  }
  // Matched here does not mean the echo process has matched us yet: a sample sent
  // before it has is lost for its volatile reader. Repeat the handshake until its
  // echo returns, then wait until our writer's reader acknowledged it (in sync).
  const T handshake = handshake_sample(messages.front());
  const auto give_up = std::chrono::steady_clock::now() + 20s;
  while (!handshake_echoed && std::chrono::steady_clock::now() < give_up) {
    p.publish(handshake);
    spin_until(
        b, [&] { return handshake_echoed; }, 250ms);
  }
  if (!handshake_echoed || !p.wait_for_acknowledgments(5s)) {
    c.error = "no echo of the handshake sample";
    return c;
  }
  for (const auto& m : messages) {
    c.sent += p.publish(m) ? 1 : 0;
    c.bytes += wire_size(m);
  }
  if (!spin_until(
          b, [&] { return got.size() >= messages.size(); }, 20s)) {
    c.error = "echoed " + std::to_string(got.size()) + "/" + std::to_string(messages.size());
  }
  c.received_equal = count_equal_per_key(messages, got);
  if (c.error.empty() && c.received_equal != messages.size()) c.error = "contents changed";
  c.max_round_trip_us = max_rtt;
  return c;
}

std::string human_bytes(std::size_t b) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(b >= 1'000'000 ? 2 : 1);
  if (b >= 1'000'000) {
    o << b / 1e6 << " MB";
  } else if (b >= 1000) {
    o << b / 1e3 << " kB";
  } else {
    o << b << " B";
  }
  return o.str();
}

// All message types of the scene over one pair; the echo side as a process or,
// for inproc, as legs on the same bus.
std::vector<Crossing> check_pair(const PairSpec& pair, const DemoScene& scene,
                                 const bus::DdsConfig& dds, const Clock& clock) {
  const std::string prefix =
      "demo/" + std::to_string(::getpid()) + "/" + std::to_string(&pair - kPairs);
  std::unique_ptr<Subprocess> echo_process;
  if (pair.remote != BusKind::kInProcess) {
    echo_process = std::make_unique<Subprocess>(
        echo_command(pair.remote, dds.domain_id, prefix, bus::Delivery::kSpin, ""),
        Subprocess::Options{.extra_env = {}, .capture_stdout = false, .discard_output = false});
  }
  auto b = bus::make_bus(pair.local, dds, "demo", clock);
  std::unique_ptr<EchoLegs> local_echo;
  if (pair.remote == BusKind::kInProcess)
    local_echo = std::make_unique<EchoLegs>(*b, prefix, bus::Delivery::kSpin);
  return {
      cross(*b, pair.name, prefix, std::vector{scene.clock}),
      cross(*b, pair.name, prefix, std::vector{scene.ground_truth}),
      cross(*b, pair.name, prefix, scene.agents),
      cross(*b, pair.name, prefix, scene.detections),
      cross(*b, pair.name, prefix, std::vector{scene.fused}),
      cross(*b, pair.name, prefix, std::vector{scene.predictions}),
      cross(*b, pair.name, prefix, std::vector{scene.risk_map}),
      cross(*b, pair.name, prefix, std::vector{scene.plan}),
      cross(*b, pair.name, prefix, std::vector{scene.status}),
  };
}

int run_demo(const std::string& output_dir) {
  const DemoScene scene = make_demo_scene(1.0);
  const auto dds = bus::loopback_dds_config(100 + static_cast<std::uint32_t>(::getpid()) % 100);
  SystemClock clock;

  std::cout << "cooperrisk demo: every message type sent to an echo process and back, over every\n"
            << "bus pair (scene: 4-way crossing, 2 CAVs + 2 roadside units, "
            << scene.ground_truth.objects.size() << " participants; DDS on loopback, domain "
            << dds.domain_id << ")\n\n";
  std::cout << std::left << std::setw(20) << "bus pair" << std::setw(22) << "message"
            << std::setw(9) << "samples" << std::setw(11) << "size" << std::setw(16)
            << "max round trip"
            << "result\n";
  std::vector<Crossing> all;
  bool ok = true;
  for (const auto& pair : kPairs) {
    std::vector<Crossing> rows;
    try {
      rows = check_pair(pair, scene, dds, clock);
    } catch (const std::exception& e) {
      std::cout << std::setw(20) << pair.name << "cannot run: " << e.what() << "\n";
      ok = false;
      continue;
    }
    for (const auto& r : rows) {
      std::ostringstream rtt;
      rtt << std::fixed << std::setprecision(0) << r.max_round_trip_us << " us";
      std::cout << std::setw(20) << r.pair << std::setw(22) << r.type << std::setw(9)
                << (std::to_string(r.received_equal) + "/" + std::to_string(r.sent))
                << std::setw(11) << human_bytes(r.bytes) << std::setw(16) << rtt.str()
                << (r.error.empty() ? "ok" : "FAILED: " + r.error) << "\n";
      ok = ok && r.error.empty();
      all.push_back(r);
    }
  }

  std::filesystem::create_directories(output_dir);
  nlohmann::json j;
  j["scene"] = {{"participants", scene.ground_truth.objects.size()},
                {"agents", scene.agents.size()}};
  for (const auto& r : all) {
    j["crossings"].push_back({{"pair", r.pair},
                              {"type", r.type},
                              {"sent", r.sent},
                              {"received_equal", r.received_equal},
                              {"bytes", r.bytes},
                              {"max_round_trip_us", r.max_round_trip_us},
                              {"error", r.error}});
  }
  j["ok"] = ok;
  const auto path = std::filesystem::path(output_dir) / "bus_check.json";
  std::ofstream(path) << j.dump(2) << "\n";
  std::cout << "\n"
            << (ok ? "all messages crossed every bus intact" : "SOME CROSSINGS FAILED")
            << "; wrote " << path.string() << "\n";

  // The world: the embedded default scenario, published by the world node.
  constexpr double kWorldSeconds = 10.0;
  nlohmann::json world;
  try {
    world = run_demo_world(output_dir, kWorldSeconds);
  } catch (const std::exception& e) {
    world = {{"ok", false}, {"error", e.what()}};
  }
  std::ofstream(std::filesystem::path(output_dir) / "world.json") << world.dump(2) << "\n";
  if (world.value("ok", false)) {
    std::cout << "\nworld: scenario " << world["scenario"].get<std::string>() << ", "
              << world["ticks"] << " ticks (" << kWorldSeconds << " s of sim time) in "
              << std::fixed << std::setprecision(3) << world["wall_seconds"].get<double>()
              << " s wall, up to " << world["most_participants"] << " participants, "
              << world["agents"] << " V2X agents; picture: " << world["picture"].get<std::string>()
              << "\n";
  } else {
    std::cout << "\nworld: FAILED: " << world.value("error", std::string("ground truth lost"))
              << "\n";
    ok = false;
  }

  // Perception to risk maps: agents, fusion (v2x and single side by side), risk service.
  nlohmann::json perception;
  try {
    perception = run_demo_perception(output_dir, kWorldSeconds);
  } catch (const std::exception& e) {
    perception = {{"ok", false}, {"error", e.what()}};
  }
  std::ofstream(std::filesystem::path(output_dir) / "perception.json")
      << perception.dump(2) << "\n";
  if (perception.value("ok", false)) {
    std::cout << "perception: 4 agents -> fusion -> risk service, " << perception["ticks"]
              << " ticks in " << std::setprecision(2) << perception["wall_seconds"].get<double>()
              << " s wall; AP@0.5 v2x " << std::setprecision(3)
              << perception["ap_v2x"].get<double>() << " vs ego alone "
              << perception["ap_single"].get<double>() << "; " << perception["predictions"]
              << " predictions and " << perception["risk_maps"]
              << " risk maps (2 egos); picture: " << perception["picture"].get<std::string>()
              << "\n";
  } else {
    std::cout << "perception: FAILED: " << perception.value("error", std::string("incomplete"))
              << "\n";
    ok = false;
  }

  // Planning: the risk-aware MPC and its risk-blind baseline per CAV, open loop with V2X
  // and with single-agent perception, and closed loop (V2X).
  constexpr double kPlanningSeconds = 20.0;
  constexpr double kFigureSeconds = 8.0;
  nlohmann::json planning;
  std::optional<DemoPlanning> runs;
  try {
    runs = run_demo_planning(kPlanningSeconds, kFigureSeconds);
    planning = runs->summary;
  } catch (const std::exception& e) {
    planning = {{"ok", false}, {"error", e.what()}};
  }
  std::ofstream(std::filesystem::path(output_dir) / "planning.json") << planning.dump(2) << "\n";
  if (planning.value("ok", false)) {
    std::cout << "planning: 2 CAVs x (risk-aware MPC + risk-blind baseline), " << planning["ticks"]
              << " ticks; open-loop CR " << std::setprecision(3)
              << planning["cr_risk_aware"].get<double>() << " risk-aware vs "
              << planning["cr_risk_blind"].get<double>() << " risk-blind; solve "
              << std::setprecision(2) << planning["solve_ms_mean"].get<double>()
              << " ms mean; closed loop (CAVs drive the risk-aware plans): "
              << planning["closed_loop_collisions"] << " collisions\n";
  } else {
    std::cout << "planning: FAILED: " << planning.value("error", std::string("incomplete")) << "\n";
    ok = false;
  }

  // The outputs over the runs: metrics.json, the summary table, figures, report.md.
  if (runs) {
    try {
      const nlohmann::json metrics = demo_metrics(*runs);
      std::ofstream(std::filesystem::path(output_dir) / "metrics.json") << metrics.dump(2) << "\n";
      const std::vector<DemoFigure> figures =
          write_figure3_panels(output_dir, runs->settings, runs->open.at("v2x"));
      write_demo_report(output_dir, metrics, figures);
      std::cout << "\nsummary (Table 1 style; " << std::setprecision(0) << kPlanningSeconds
                << " s open loop per perception mode, predictor "
                << metrics["config"]["predictor"].get<std::string>() << "):\n"
                << eval::summary_table(metrics, false) << "wrote "
                << (std::filesystem::path(output_dir) / "metrics.json").string() << ", "
                << (std::filesystem::path(output_dir) / "report.md").string() << " and "
                << figures.size() << " figures\n";
    } catch (const std::exception& e) {
      std::cout << "report: FAILED: " << e.what() << "\n";
      ok = false;
    }
  }
  return ok ? 0 : 1;
}

}  // namespace

void add_demo_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("demo", "Run the main job on the embedded default scenario");
  auto output = std::make_shared<std::string>("out/demo");
  cmd->add_option("-o,--output", *output, "output directory")->capture_default_str();
  cmd->callback([output, &exit_code] { exit_code = run_demo(*output); });
}

}  // namespace cooperrisk::tools
