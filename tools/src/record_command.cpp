// `cooperrisk record`: subscribes to every topic of a DDS domain and writes a SQLite
// recording (eval/recorder/README.md) until a duration, a tick count or SIGINT/SIGTERM.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "commands.hpp"
#include "cooperrisk/bus/bus_factory.hpp"
#include "cooperrisk/eval/recorder.hpp"
#include "cooperrisk/eval/recording_writer.hpp"

#ifndef COOPERRISK_VERSION
#define COOPERRISK_VERSION "unknown"
#endif

namespace cooperrisk::tools {
namespace {

using namespace std::chrono_literals;
using Steady = std::chrono::steady_clock;

std::atomic<bool> g_stop{false};
extern "C" void on_record_stop_signal(int) { g_stop = true; }

struct RecordOptions {
  std::string bus = "cyclone";
  std::uint32_t domain = 0;
  bool loopback = false;
  std::string output;
  double duration_s = 0.0;  // 0 = no limit
  std::uint64_t ticks = 0;  // 0 = no limit
  double idle_s = 2.0;
  std::vector<std::string> extra_topics;  // TOPIC=Type
  std::string scenario;
  double commit_interval_ms = 250.0;
  bool force = false;
  bool json = false;
  bool quiet = false;
  bool print_schema = false;
  std::string report_as;  // lock-step participant name, "" = none
};

// The process's own command line, for run_metadata (argv is not passed to commands).
std::string own_command_line() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  while (!all.empty() && all.back() == '\0') all.pop_back();
  for (auto& c : all) {
    if (c == '\0') c = ' ';
  }
  return all;
}

int fail_usage(const std::string& message) {
  std::cerr << "cooperrisk record: " << message << "\n";
  return 2;
}

int run_record(const RecordOptions& o) {
  if (o.print_schema) {
    std::cout << eval::recording_schema_sql();
    return 0;
  }
  if (o.output.empty()) return fail_usage("--output FILE is required");
  auto topics = eval::default_recorded_topics();
  for (const auto& spec : o.extra_topics) {
    const auto eq = spec.find('=');
    msg::MessageType type{};
    if (eq == std::string::npos || !eval::parse_message_type(spec.substr(eq + 1), type))
      return fail_usage("--topic '" + spec + "': expected TOPIC=Type, e.g. v2x/risk_map_b=RiskMap");
    const std::string name = spec.substr(0, eq);
    if (!bus::is_portable_topic_name(name))
      return fail_usage("--topic '" + spec +
                        "': topic name is not portable ([A-Za-z_/][A-Za-z0-9_/]*)");
    const eval::RecordedTopic t{name, type};
    if (std::find(topics.begin(), topics.end(), t) == topics.end()) topics.push_back(t);
  }

  SystemClock clock;
  eval::RunMetadata meta;
  meta.tool_version = std::string("cooperrisk ") + COOPERRISK_VERSION;
  meta.bus_kind = o.bus;
  meta.scenario = o.scenario;
  meta.command_line = own_command_line();
  meta.extra["dds_domain"] = std::to_string(o.domain);
  eval::RecordingWriterOptions wopt;
  wopt.overwrite = o.force;
  wopt.commit_interval_ns = static_cast<std::int64_t>(o.commit_interval_ms * 1e6);
  auto writer = eval::RecordingWriter::create(o.output, meta, clock, wopt);
  if (!writer) {
    std::cerr << "cooperrisk record: " << writer.error()
              << (o.force ? "" : " (--force replaces it)") << "\n";
    return 2;
  }
  auto b = bus::make_bus(*bus::parse_bus_kind(o.bus), bus::dds_config_for(o.domain, o.loopback),
                         "recorder", clock);
  eval::RecorderOptions ropt;
  ropt.max_ticks = o.ticks;
  eval::Recorder recorder(*b, **writer, topics, ropt);
  // With --report-as the world (--lock-step NAME) waits for the recorder every tick, so
  // a run is recorded whole however slow discovery or the disk is.
  bus::Publisher<msg::Status> report;
  bus::Subscription<msg::Clock> report_clock;
  if (!o.report_as.empty()) {
    report = b->advertise<msg::Status>("v2x/status", bus::QoS::reliable());
    report_clock = b->subscribe<msg::Clock>("v2x/clock", bus::QoS::reliable(100),
                                            [&](const msg::Clock& c, const bus::SampleInfo&) {
                                              if (recorder.finished()) return;
                                              msg::Status s;
                                              s.node_name = o.report_as;
                                              s.stamp_ns = c.sim_time_ns;
                                              s.health = msg::Health::kOk;
                                              s.counters.push_back({"tick", c.tick});
                                              report.publish(s);
                                            });
  }

  std::signal(SIGINT, on_record_stop_signal);
  std::signal(SIGTERM, on_record_stop_signal);
  const auto start = Steady::now();
  const auto elapsed_s = [&] {
    return std::chrono::duration<double>(Steady::now() - start).count();
  };
  auto last_progress = start;
  auto last_activity = start;
  std::uint64_t last_count = 0;
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  std::string stop_reason = "signal";
  while (!g_stop) {
    b->spin_once(20ms);
    if (!(*writer)->poll()) {
      stop_reason = "write error";
      break;
    }
    const auto now = Steady::now();
    if (recorder.messages() != last_count) {
      last_count = recorder.messages();
      last_activity = now;
    }
    if (o.duration_s > 0 && elapsed_s() >= o.duration_s) {
      stop_reason = "duration";
      break;
    }
    if (o.ticks > 0 && (recorder.finished() ||
                        (recorder.ticks() >= o.ticks &&
                         std::chrono::duration<double>(now - last_activity).count() >= o.idle_s))) {
      stop_reason = "ticks";
      break;
    }
    if (!o.quiet && now - last_progress >= 2s) {
      last_progress = now;
      std::cerr << "cooperrisk record: " << std::fixed << std::setprecision(1) << elapsed_s()
                << " s, " << recorder.messages() << " messages, " << recorder.ticks() << " ticks"
                << (tty ? "   \r" : "\n") << std::flush;
    }
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (report) report.wait_for_acknowledgments(2s);  // the last report reaches the world
  if (!o.quiet && tty) std::cerr << "\n";
  const bool closed = (*writer)->close();
  const auto counts = recorder.counts();
  std::uint64_t failed = 0;
  for (const auto& c : counts) failed += c.failed;
  if (o.json) {
    nlohmann::json per_topic = nlohmann::json::object();
    for (const auto& c : counts) per_topic[c.topic.topic] = c.messages;
    std::cout << nlohmann::json{{"output", o.output},        {"messages", recorder.messages()},
                                {"ticks", recorder.ticks()}, {"failed", failed},
                                {"seconds", elapsed_s()},    {"stopped_by", stop_reason},
                                {"topics", per_topic}}
                     .dump()
              << "\n";
  } else {
    std::cout << "recorded " << recorder.messages() << " messages (" << recorder.ticks()
              << " ticks) in " << std::fixed << std::setprecision(1) << elapsed_s() << " s to "
              << o.output << ", stopped by " << stop_reason << "\n";
    for (const auto& c : counts) {
      std::cout << "  " << std::left << std::setw(24) << c.topic.topic << std::right
                << std::setw(10) << c.messages;
      if (c.failed > 0) std::cout << "  (" << c.failed << " failed)";
      std::cout << "\n";
    }
  }
  if (!recorder.error().empty()) std::cerr << "cooperrisk record: " << recorder.error() << "\n";
  if (!closed || stop_reason == "write error")
    std::cerr << "cooperrisk record: " << (*writer)->error() << "\n";
  return failed > 0 || !closed || stop_reason == "write error" ? 1 : 0;
}

}  // namespace

void add_record_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<RecordOptions>();
  CLI::App* cmd = app.add_subcommand(
      "record", "record every topic into a SQLite database (schema: eval/recorder/README.md)");
  cmd->add_option("--bus", o->bus, "fastdds or cyclone")
      ->check(CLI::IsMember({"fastdds", "cyclone"}))
      ->capture_default_str();
  cmd->add_option("--domain", o->domain, "DDS domain id")->capture_default_str();
  cmd->add_flag("--loopback", o->loopback, "DDS on 127.0.0.1 only, no multicast");
  cmd->add_option("-o,--output", o->output, "the recording to write (.db)");
  cmd->add_option("--duration", o->duration_s, "stop after this many seconds (0 = no limit)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--ticks", o->ticks,
                  "record this many v2x/clock ticks, then stop at the next tick or when the "
                  "domain is quiet for --idle seconds (0 = no limit)");
  cmd->add_option("--idle", o->idle_s, "with --ticks: quiet time after the last tick [s]")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--topic", o->extra_topics,
                  "also record TOPIC=Type (e.g. v2x/risk_map_b=RiskMap); repeatable");
  cmd->add_option("--scenario", o->scenario, "scenario name stored in run_metadata");
  cmd->add_option("--commit-interval-ms", o->commit_interval_ms,
                  "longest time a message stays uncommitted [ms]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--report-as", o->report_as,
                  "report every tick as this node (world --lock-step NAME): nothing is missed");
  cmd->add_flag("--force", o->force, "replace an existing output file");
  cmd->add_flag("--json", o->json, "one JSON summary on stdout instead of the table");
  cmd->add_flag("-q,--quiet", o->quiet, "no progress line");
  cmd->add_flag("--print-schema", o->print_schema, "print the recording's SQL schema and exit");
  cmd->callback([o, &exit_code] { exit_code = run_record(*o); });
}

}  // namespace cooperrisk::tools
