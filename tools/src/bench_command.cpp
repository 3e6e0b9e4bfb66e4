// `cooperrisk bench bus`: per-hop latency p50/p99 of every vendor pair at 1 KiB and
// 1 MiB, next to Cyclone's ddsperf measured in the same run on the same settings.
// `cooperrisk bench`: the pipeline's stages on the fixed scene (stage_bench.hpp), then
// the bus measurement, as one JSON object or two tables.

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <iomanip>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "bus_bench.hpp"
#include "cooperrisk/bus/fastdds_native_bench.hpp"
#include "cooperrisk/core/config.hpp"
#include "commands.hpp"
#include "echo.hpp"
#include "progress_bar.hpp"
#include "stage_bench.hpp"

namespace cooperrisk::tools {
namespace {

using bus::BusKind;
using bus::Delivery;

struct BenchOptions {
  std::vector<std::size_t> sizes = {1024, 1024 * 1024};
  std::size_t round_trips_small = 2000;
  std::size_t round_trips_large = 200;
  std::string delivery = "both";
  double ddsperf_seconds = 5;
  bool skip_ddsperf = false;
  bool skip_native = false;
  bool json = false;
  /// Progress lines on stderr even with --json (`cooperrisk bench`).
  bool progress = false;
  std::uint32_t domain_id = 0;  // 0: derived from the process id
  std::string dds_config_path;  // empty: loopback settings
};

struct EchoOptions {
  std::string bus = "cyclone";
  std::uint32_t domain_id = 0;
  std::string topic_prefix;
  bool receive_thread = false;
  std::string dds_config_path;
};

struct NativeEchoOptions {
  std::uint32_t domain_id = 0;
  std::string topic_prefix;
  std::string dds_config_path;
  bool waitset = false;
};

std::atomic<bool> g_native_stop{false};
extern "C" void on_native_stop_signal(int) { g_native_stop = true; }

// Loopback settings, or the DdsConfig YAML file; the domain id always from `domain`.
bus::DdsConfig bench_dds(const std::string& config_path, std::uint32_t domain) {
  bus::DdsConfig c = config_path.empty() ? bus::loopback_dds_config(domain)
                                         : config::load_file<bus::DdsConfig>(config_path);
  c.domain_id = domain;
  return c;
}

std::string fmt(double v) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(v < 100 ? 1 : 0) << v;
  return o.str();
}

/// The ping/pong of one payload size and delivery with the options' round trips.
PingPongSpec ping_pong_spec(const BenchOptions& o, const bus::DdsConfig& dds, std::size_t size,
                            Delivery delivery) {
  PingPongSpec spec;
  spec.payload_bytes = size;
  spec.round_trips = size >= 100'000 ? o.round_trips_large : o.round_trips_small;
  spec.warmup = size >= 100'000 ? 10 : 100;
  spec.delivery = delivery;
  spec.dds = dds;
  spec.dds_config_path = o.dds_config_path;
  return spec;
}

// The whole measurement: {"settings", "ddsperf": [...], "bus": [...], "fastdds_native": [...]}.
nlohmann::json measure_bus(const BenchOptions& o) {
  const bool progress = o.progress || !o.json;
  const std::uint32_t domain = o.domain_id != 0 ? o.domain_id
                                                : 150 + static_cast<std::uint32_t>(::getpid()) % 80;
  const auto dds = bench_dds(o.dds_config_path, domain);
  struct Pair {
    const char* name;
    BusKind local, remote;
  };
  const Pair pairs[] = {{"fastdds->fastdds", BusKind::kFastDds, BusKind::kFastDds},
                        {"cyclone->cyclone", BusKind::kCyclone, BusKind::kCyclone},
                        {"fastdds->cyclone", BusKind::kFastDds, BusKind::kCyclone},
                        {"cyclone->fastdds", BusKind::kCyclone, BusKind::kFastDds}};
  std::vector<std::pair<Delivery, std::string>> deliveries;
  if (o.delivery != "receive-thread") deliveries.emplace_back(Delivery::kSpin, "spin");
  if (o.delivery != "spin") deliveries.emplace_back(Delivery::kReceiveThread, "receive-thread");

  nlohmann::json out;
  out["settings"] = {{"domain_id", domain}, {"interface", dds.network_interface},
                     {"per_hop", "round trip / 2 between two processes"}};
  std::map<std::pair<std::size_t, std::string>, double> ddsperf_p50;  // (size, mode) -> us
  if (!o.skip_ddsperf) {
    for (std::size_t size : o.sizes) {
      for (const char* mode : {"waitset", "listener"}) {
        if (progress) std::cerr << "ddsperf " << mode << " " << size << " B ...\n";
        auto r = run_ddsperf(size, mode, o.ddsperf_seconds, dds);
        nlohmann::json row = {{"mode", mode}, {"payload_bytes", size}};
        if (r.per_hop) {
          row["p50_us"] = r.per_hop->p50_us;
          row["p99_us"] = r.per_hop->p99_us;
          ddsperf_p50[{size, mode}] = r.per_hop->p50_us;
        } else {
          row["p50_us"] = nullptr;
          row["p99_us"] = nullptr;
          row["error"] = r.error;
        }
        out["ddsperf"].push_back(row);
      }
    }
  }
  for (const auto& [delivery, delivery_name] : deliveries) {
    // Our spin delivery hops threads like ddsperf's waitset; receive-thread like its listener.
    const std::string twin = bus::to_string(native_mode_of(delivery));
    for (std::size_t size : o.sizes) {
      for (const auto& p : pairs) {
        PingPongSpec spec = ping_pong_spec(o, dds, size, delivery);
        spec.local = p.local;
        spec.remote = p.remote;
        if (progress) std::cerr << p.name << " " << delivery_name << " " << size << " B ...\n";
        nlohmann::json row = {{"pair", p.name}, {"delivery", delivery_name}, {"payload_bytes", size}};
        try {
          const auto s = run_ping_pong(spec);
          row.update({{"p50_us", s.p50_us}, {"p99_us", s.p99_us}, {"samples", s.samples}, {"lost", s.lost}});
          if (auto it = ddsperf_p50.find({size, twin}); it != ddsperf_p50.end() && it->second > 0) {
            row["ratio_to_ddsperf_" + twin] = s.p50_us / it->second;
          }
        } catch (const std::exception& e) {
          row.update({{"p50_us", nullptr}, {"p99_us", nullptr}, {"error", e.what()}});
        }
        out["bus"].push_back(row);
      }
    }
  }

  // Fast DDS on its own API, same participant/transport/QoS as our adapter, both ends
  // taking and answering like ddsperf in the mode that matches the delivery: the
  // floor under our Fast DDS rows.
  if (!o.skip_native) {
    for (const auto& [delivery, delivery_name] : deliveries) {
      const char* mode = bus::to_string(native_mode_of(delivery));
      for (std::size_t size : o.sizes) {
        const PingPongSpec spec = ping_pong_spec(o, dds, size, delivery);
        if (progress) std::cerr << "fastdds native " << mode << " " << size << " B ...\n";
        nlohmann::json row = {{"pair", "fastdds native"}, {"delivery", mode}, {"payload_bytes", size}};
        try {
          const auto s = run_native_fastdds_ping_pong(spec);
          row.update({{"p50_us", s.p50_us}, {"p99_us", s.p99_us}, {"samples", s.samples}, {"lost", s.lost}});
          if (auto it = ddsperf_p50.find({size, mode}); it != ddsperf_p50.end() && it->second > 0) {
            row[std::string("ratio_to_ddsperf_") + mode] = s.p50_us / it->second;
          }
        } catch (const std::exception& e) {
          row.update({{"p50_us", nullptr}, {"p99_us", nullptr}, {"error", e.what()}});
        }
        out["fastdds_native"].push_back(row);
      }
    }
  }

  return out;
}

void print_bus(const nlohmann::json& out) {
  std::cout << "\nper-hop latency, microseconds (ping/pong between two processes, RTT/2)\n";
  std::cout << std::left << std::setw(20) << "pair" << std::setw(16) << "delivery" << std::setw(10)
            << "payload" << std::setw(10) << "p50" << std::setw(10) << "p99" << std::setw(8) << "lost"
            << "p50 / ddsperf\n";
  const nlohmann::json no_rows = nlohmann::json::array();
  const nlohmann::json& native_rows = out.contains("fastdds_native") ? out["fastdds_native"] : no_rows;
  std::vector<const nlohmann::json*> rows;
  for (const auto& r : out["bus"]) rows.push_back(&r);
  for (const auto& r : native_rows) rows.push_back(&r);
  for (const nlohmann::json* row : rows) {
    const nlohmann::json& r = *row;
    std::string ratio = "-";
    for (auto& [k, v] : r.items()) {
      if (k.rfind("ratio_to_ddsperf_", 0) == 0) ratio = fmt(v.get<double>()) + "x (" + k.substr(17) + ")";
    }
    const auto num = [&r](const char* key) {
      return r[key].is_null() ? std::string("n/a") : fmt(r[key].get<double>());
    };
    std::cout << std::setw(20) << r["pair"].get<std::string>() << std::setw(16)
              << r["delivery"].get<std::string>() << std::setw(10) << r["payload_bytes"].get<std::size_t>()
              << std::setw(10) << num("p50_us") << std::setw(10) << num("p99_us") << std::setw(8)
              << (r.contains("lost") ? std::to_string(r["lost"].get<std::size_t>()) : "-") << ratio
              << (r.contains("error") ? "  ERROR: " + r["error"].get<std::string>() : "") << "\n";
  }
  for (const auto& r : out["ddsperf"]) {
    const auto num = [&r](const char* key) {
      return r[key].is_null() ? std::string("n/a") : fmt(r[key].get<double>());
    };
    std::cout << std::setw(20) << "ddsperf (cyclone)" << std::setw(16) << r["mode"].get<std::string>()
              << std::setw(10) << r["payload_bytes"].get<std::size_t>() << std::setw(10) << num("p50_us")
              << std::setw(10) << num("p99_us") << std::setw(8) << "-" << "-"
              << (r.contains("error") ? "  ERROR: " + r["error"].get<std::string>() : "") << "\n";
  }
}

int run_bench(const BenchOptions& o) {
  const nlohmann::json out = measure_bus(o);
  if (o.json) {
    std::cout << out.dump(2) << "\n";
  } else {
    print_bus(out);
  }
  return 0;
}

struct StagesOptions {
  std::size_t repetitions = StageBenchOptions{}.repetitions;
  std::vector<std::string> only;
  bool no_bus = false;
  bool json = false;
};

std::string ms_text(const std::optional<double>& v) {
  if (!v) return "null";
  std::ostringstream o;
  o << std::fixed << std::setprecision(*v < 10 ? 3 : (*v < 100 ? 2 : 1)) << *v;
  return o.str();
}

void print_stages(const StageBenchResult& r, std::size_t repetitions) {
  std::cout << "pipeline stages on " << r.scene.value("scenario", std::string("?")) << " at t = "
            << fmt(r.scene.value("time_s", 0.0)) << " s (" << repetitions
            << " timed runs each after warm-up; scene built in " << fmt(r.setup_s) << " s)\n";
  std::cout << std::left << std::setw(20) << "stage" << std::right << std::setw(12) << "median ms"
            << std::setw(12) << "p90 ms" << "  " << std::left << "workload\n";
  for (const StageTiming& t : r.stages) {
    std::cout << std::left << std::setw(20) << t.name << std::right << std::setw(12)
              << ms_text(t.median_ms) << std::setw(12) << ms_text(t.p90_ms) << "  " << std::left
              << (t.unavailable.empty() ? t.workload : "not available: " + t.unavailable) << "\n";
  }
}

int run_stages_then_bus(const StagesOptions& o) {
  StageBenchOptions so;
  so.repetitions = o.repetitions;
  so.only = o.only;
  ProgressBar bar(1);
  so.progress = [&bar](const std::string& stage, std::size_t done, std::size_t total) {
    bar.show(0, stage, done == total ? "done" : "timing", total == 0 ? 1.0 : double(done) / double(total));
  };
  const StageBenchResult stages = run_stage_bench(so);
  bar.finish();
  nlohmann::json out = to_json(stages, o.repetitions);
  if (!o.json) print_stages(stages, o.repetitions);
  if (!o.no_bus) {
    BenchOptions bo;
    bo.json = o.json;
    bo.progress = true;
    nlohmann::json bus = measure_bus(bo);
    if (!o.json) print_bus(bus);
    nlohmann::json pairs = std::move(bus["bus"]);
    bus.erase("bus");
    bus["pairs"] = std::move(pairs);
    out["bus"] = std::move(bus);
  }
  if (o.json) std::cout << out.dump(2) << "\n";
  return 0;
}

}  // namespace

void add_bench_command(CLI::App& app, int& exit_code) {
  auto* bench = app.add_subcommand(
      "bench", "Benchmarks: the pipeline's stages on a fixed scene, then the bus (`bench bus`)");
  bench->require_subcommand(0, 1);
  auto so = std::make_shared<StagesOptions>();
  std::string stage_list;
  for (const std::string& n : stage_names()) stage_list += (stage_list.empty() ? "" : ", ") + n;
  bench->add_option("--repetitions", so->repetitions, "timed runs per stage (after a warm-up run)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{10000}))
      ->capture_default_str();
  bench->add_option("--only", so->only, "stages to run, comma separated: " + stage_list)
      ->delimiter(',');
  bench->add_flag("--no-bus", so->no_bus, "skip the DDS measurement (`bench bus`)");
  bench->add_flag("--json", so->json, "print one JSON object instead of tables");

  auto bo = std::make_shared<BenchOptions>();
  auto* b = bench->add_subcommand("bus", "Per-hop latency of every vendor pair vs ddsperf");
  b->add_option("--sizes", bo->sizes, "payload sizes in bytes")->capture_default_str();
  b->add_option("--round-trips", bo->round_trips_small, "round trips for payloads < 100 kB")
      ->capture_default_str();
  b->add_option("--round-trips-large", bo->round_trips_large, "round trips for payloads >= 100 kB")
      ->capture_default_str();
  b->add_option("--delivery", bo->delivery, "spin, receive-thread or both")
      ->check(CLI::IsMember({"spin", "receive-thread", "both"}))
      ->capture_default_str();
  b->add_option("--ddsperf-seconds", bo->ddsperf_seconds, "duration of each ddsperf run")
      ->check(CLI::Range(2.0, 120.0))
      ->capture_default_str();
  b->add_flag("--no-ddsperf", bo->skip_ddsperf, "do not run ddsperf");
  b->add_flag("--no-native", bo->skip_native,
              "do not run the native Fast DDS ping/pong (Fast DDS API, no Bus)");
  b->add_option("--domain", bo->domain_id, "DDS domain id (default: derived from the pid)");
  b->add_option("--dds-config", bo->dds_config_path,
                "DdsConfig YAML (see `cooperrisk config defaults dds`); default: loopback only")
      ->check(CLI::ExistingFile);
  b->add_flag("--json", bo->json, "print one JSON object instead of a table");
  b->callback([bo, &exit_code] { exit_code = run_bench(*bo); });
  bench->callback([bench, b, so, stage_list, &exit_code] {
    if (bench->got_subcommand(b)) return;  // `bench bus` ran
    if (const std::string bad = unknown_stages(so->only); !bad.empty()) {
      throw CLI::ValidationError("--only", "unknown stage(s) " + bad + "; the stages are " +
                                               stage_list);
    }
    exit_code = run_stages_then_bus(*so);
  });


  auto eo = std::make_shared<EchoOptions>();
  auto* e = app.add_subcommand("echo", "(internal) echo every message type; used by demo and bench");
  e->group("");  // hidden from --help
  e->add_option("--bus", eo->bus)->check(CLI::IsMember({"inproc", "fastdds", "cyclone"}))->required();
  e->add_option("--domain", eo->domain_id)->required();
  e->add_option("--topic-prefix", eo->topic_prefix)->required();
  e->add_flag("--receive-thread", eo->receive_thread);
  e->add_option("--dds-config", eo->dds_config_path);
  e->callback([eo, &exit_code] {
    exit_code = run_echo(*bus::parse_bus_kind(eo->bus), bench_dds(eo->dds_config_path, eo->domain_id),
                         eo->topic_prefix,
                         eo->receive_thread ? Delivery::kReceiveThread : Delivery::kSpin);
  });

  auto no = std::make_shared<NativeEchoOptions>();
  auto* n = app.add_subcommand("echo-native-fastdds",
                               "(internal) native Fast DDS pong for `bench bus`");
  n->group("");  // hidden from --help
  n->add_option("--domain", no->domain_id)->required();
  n->add_option("--topic-prefix", no->topic_prefix)->required();
  n->add_option("--dds-config", no->dds_config_path);
  n->add_flag("--waitset", no->waitset);
  n->callback([no, &exit_code] {
    std::signal(SIGTERM, on_native_stop_signal);
    std::signal(SIGINT, on_native_stop_signal);
    exit_code = bus::fastdds_native_pong(
        bench_dds(no->dds_config_path, no->domain_id), no->topic_prefix,
        no->waitset ? bus::NativeMode::kWaitSet : bus::NativeMode::kListener, g_native_stop);
  });
}

}  // namespace cooperrisk::tools
