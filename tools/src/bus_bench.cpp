#include "bus_bench.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "cooperrisk/bus/cyclone_bus.hpp"
#include "cooperrisk/bus/fastdds_native_bench.hpp"
#include "cooperrisk/core/clock.hpp"
#include "echo.hpp"
#include "subprocess.hpp"

namespace cooperrisk::tools {
namespace {

using namespace std::chrono_literals;

// The payload is a RiskMap with one row of float cells: the pipeline's biggest type.
constexpr std::size_t kRiskMapOverheadBytes = 112;

msg::RiskMap make_payload(std::size_t payload_bytes) {
  msg::RiskMap m;
  m.ego_id = "bench";
  m.cell_size_m = 0.5;
  m.step_times_s = {0.0};
  const std::size_t cells = payload_bytes > kRiskMapOverheadBytes
                                ? (payload_bytes - kRiskMapOverheadBytes) / sizeof(float)
                                : 1;
  m.cols = static_cast<std::uint32_t>(cells);
  m.rows = 1;
  m.cells_f32.assign(cells, 0.25F);
  return m;
}

std::string topic_prefix_for_this_run() {
  return "bench/" + std::to_string(SystemClock::wall_now_ns());
}

}  // namespace

LatencyStats summarize(const std::vector<double>& values_us, std::size_t lost) {
  LatencyStats s;
  s.samples = values_us.size();
  s.lost = lost;
  s.p50_us = percentile(values_us, 0.50);
  s.p99_us = percentile(values_us, 0.99);
  s.mean_us = values_us.empty() ? 0
                                : std::accumulate(values_us.begin(), values_us.end(), 0.0) /
                                      static_cast<double>(values_us.size());
  return s;
}

LatencyStats run_ping_pong(const PingPongSpec& spec) {
  const std::string prefix = topic_prefix_for_this_run();
  Subprocess echo(echo_command(spec.remote, spec.dds.domain_id, prefix, spec.delivery,
                               spec.dds_config_path),
                  {.extra_env = {}, .capture_stdout = false, .discard_output = true});

  SystemClock clock;
  auto b = bus::make_bus(spec.local, spec.dds, "bench_ping", clock);
  std::atomic<std::int64_t> last_pong{-1};
  auto pongs = b->subscribe<msg::RiskMap>(
      pong_topic<msg::RiskMap>(prefix), echo_qos(),
      [&last_pong](const msg::RiskMap& m, const bus::SampleInfo&) { last_pong = m.stamp_ns; },
      spec.delivery);
  auto pings = b->advertise<msg::RiskMap>(ping_topic<msg::RiskMap>(prefix), echo_qos());

  const auto match_deadline = std::chrono::steady_clock::now() + 30s;
  while (pings.status().matched == 0 || pongs.status().matched == 0) {
    if (std::chrono::steady_clock::now() > match_deadline) {
      throw std::runtime_error("bench: the echo process (" + std::string(bus::to_string(spec.remote)) +
                               ") never matched");
    }
    if (echo.wait_for(0ms)) throw std::runtime_error("bench: the echo process exited early");
    b->spin_once(10ms);
  }

  msg::RiskMap payload = make_payload(spec.payload_bytes);
  std::vector<double> per_hop_us;
  per_hop_us.reserve(spec.round_trips);
  std::size_t lost = 0;
  for (std::size_t i = 0; i < spec.warmup + spec.round_trips; ++i) {
    payload.stamp_ns = static_cast<std::int64_t>(i);
    const auto start = std::chrono::steady_clock::now();
    pings.publish(payload);
    const auto give_up = start + 1s;
    bool answered = false;
    while (std::chrono::steady_clock::now() < give_up) {
      if (last_pong.load() == payload.stamp_ns) {
        answered = true;
        break;
      }
      if (spec.delivery == bus::Delivery::kSpin) {
        b->spin_once(1ms);
      } else {
        std::this_thread::yield();
      }
    }
    const auto rtt = std::chrono::steady_clock::now() - start;
    if (i < spec.warmup) continue;
    if (!answered) {
      ++lost;
      continue;
    }
    per_hop_us.push_back(std::chrono::duration<double, std::micro>(rtt).count() / 2.0);
  }
  echo.terminate();
  return summarize(per_hop_us, lost);
}

bus::NativeMode native_mode_of(bus::Delivery delivery) {
  return delivery == bus::Delivery::kSpin ? bus::NativeMode::kWaitSet : bus::NativeMode::kListener;
}

std::vector<std::string> native_fastdds_echo_command(std::uint32_t domain_id,
                                                     const std::string& topic_prefix,
                                                     bus::NativeMode mode,
                                                     const std::string& dds_config_path) {
  std::vector<std::string> argv = {self_executable(), "echo-native-fastdds", "--domain",
                                   std::to_string(domain_id), "--topic-prefix", topic_prefix};
  if (mode == bus::NativeMode::kWaitSet) argv.emplace_back("--waitset");
  if (!dds_config_path.empty()) {
    argv.emplace_back("--dds-config");
    argv.push_back(dds_config_path);
  }
  return argv;
}

LatencyStats run_native_fastdds_ping_pong(const PingPongSpec& spec) {
  const std::string prefix = topic_prefix_for_this_run();
  const bus::NativeMode mode = native_mode_of(spec.delivery);
  Subprocess echo(native_fastdds_echo_command(spec.dds.domain_id, prefix, mode, spec.dds_config_path),
                  {.extra_env = {}, .capture_stdout = false, .discard_output = true});
  const auto r = bus::fastdds_native_ping(spec.dds, prefix, spec.payload_bytes, spec.round_trips,
                                          spec.warmup, mode);
  if (echo.wait_for(0ms)) throw std::runtime_error("bench: the native pong process exited early");
  echo.terminate();
  return summarize(r.per_hop_us, r.lost);
}

std::optional<DdsperfLine> parse_ddsperf_line(std::string_view line) {
  // Tokens come in "<name> <value>" pairs after the peer name; values carry "us".
  std::istringstream in{std::string(line)};
  std::string token;
  DdsperfLine out;
  bool has_size = false, has_p50 = false, has_p99 = false;
  auto number = [](const std::string& s) { return std::stod(s); };  // stod stops at "us"
  try {
    while (in >> token) {
      std::string value;
      if (token == "size" && in >> value) {
        out.size = static_cast<std::size_t>(number(value));
        has_size = true;
      } else if (token == "50%" && in >> value) {
        out.p50_us = number(value);
        has_p50 = true;
      } else if (token == "99%" && in >> value) {
        out.p99_us = number(value);
        has_p99 = true;
      } else if (token == "cnt" && in >> value) {
        out.count = static_cast<std::size_t>(number(value));
      }
    }
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (!(has_size && has_p50 && has_p99)) return std::nullopt;
  return out;
}

DdsperfResult run_ddsperf(std::size_t payload_bytes, const std::string& mode, double seconds,
                          const bus::DdsConfig& dds) {
  DdsperfResult result{mode, payload_bytes, std::nullopt, {}};
  const std::string duration = std::to_string(static_cast<int>(std::ceil(seconds)));
  const std::string domain = std::to_string(dds.domain_id);
  const Subprocess::Options env{.extra_env = {"CYCLONEDDS_URI=" + bus::cyclone_config_xml(dds)},
                                .capture_stdout = false,
                                .discard_output = true};
  try {
    Subprocess pong({"ddsperf", "-i", domain, "-D", std::to_string(std::stoi(duration) + 3), "pong", mode},
                    env);
    Subprocess ping({"ddsperf", "-i", domain, "-D", duration, "ping", "size",
                     std::to_string(payload_bytes), mode},
                    {.extra_env = env.extra_env, .capture_stdout = true, .discard_output = false});
    const auto code = ping.wait_for(std::chrono::milliseconds(static_cast<int>(seconds * 1000) + 15000));
    const std::string out = ping.read_all_stdout();
    pong.terminate();
    if (!code) {
      result.error = "ddsperf ping did not finish";
      return result;
    }
    std::vector<double> p50s, p99s;
    std::istringstream lines(out);
    std::string line;
    bool first = true;
    while (std::getline(lines, line)) {
      auto parsed = parse_ddsperf_line(line);
      if (!parsed) continue;
      if (first) {  // warm-up second
        first = false;
        continue;
      }
      p50s.push_back(parsed->p50_us);
      p99s.push_back(parsed->p99_us);
    }
    if (p50s.empty()) {
      result.error = "no ddsperf summary lines (exit code " + std::to_string(*code) + ")";
      return result;
    }
    LatencyStats s;
    s.samples = p50s.size();
    s.p50_us = percentile(p50s, 0.5);
    s.p99_us = percentile(p99s, 0.5);
    result.per_hop = s;
  } catch (const std::exception& e) {
    result.error = e.what();
  }
  return result;
}

}  // namespace cooperrisk::tools
