// `cooperrisk record`: subscribes to every topic of a DDS domain and writes a SQLite
// recording (eval/recorder/README.md) until a duration, a tick count or SIGINT/SIGTERM.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <functional>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "cooperrisk/bus/bus_factory.hpp"
#include "cooperrisk/eval/record_session.hpp"

#ifndef COOPERRISK_VERSION
#define COOPERRISK_VERSION "unknown"
#endif

namespace cooperrisk::tools {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_record_stop_signal(int) { g_stop = true; }

struct RecordOptions {
  std::string bus = "cyclone";
  std::uint32_t domain = 0;
  bool loopback = false;
  eval::RecordConfig record;  // output, limits, topics, lock-step report (shared with cooperrisk-recorder)
  bool json = false;
  bool quiet = false;
  bool print_schema = false;
};

int fail_usage(const std::string& message) {
  std::cerr << "cooperrisk record: " << message << "\n";
  return 2;
}

int run_record(const RecordOptions& o) {
  if (o.print_schema) {
    std::cout << eval::recording_schema_sql();
    return 0;
  }
  if (o.record.output.empty()) return fail_usage("--output FILE is required");
  if (auto e = eval::validate(o.record)) return fail_usage(*e);
  auto topics = eval::recorded_topics(o.record);
  if (!topics) return fail_usage("--" + topics.error());

  SystemClock clock;
  const eval::RunMetadata meta = eval::process_metadata(
      std::string("cooperrisk ") + COOPERRISK_VERSION, o.bus, o.record, o.domain);
  auto writer = eval::create_recording(o.record, meta, clock);
  if (!writer) {
    std::cerr << "cooperrisk record: " << writer.error()
              << (o.record.overwrite ? "" : " (--force replaces it)") << "\n";
    return 2;
  }
  auto b = bus::make_bus(*bus::parse_bus_kind(o.bus), bus::dds_config_for(o.domain, o.loopback),
                         o.record.node_name, clock);
  eval::RecordSession session(*b, std::move(*writer), std::move(*topics), o.record);

  std::signal(SIGINT, on_record_stop_signal);
  std::signal(SIGTERM, on_record_stop_signal);
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  const auto progress = [&](const eval::RecordSummary& s) {
    std::cerr << "cooperrisk record: " << std::fixed << std::setprecision(1) << s.seconds
              << " s, " << s.messages << " messages, " << s.ticks << " ticks"
              << (tty ? "   \r" : "\n") << std::flush;
  };
  const eval::RecordSummary summary =
      session.run([] { return !g_stop; }, o.quiet ? std::function<void(const eval::RecordSummary&)>{}
                                                  : progress);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (!o.quiet && tty) std::cerr << "\n";
  std::cout << (o.json ? eval::summary_json(summary, o.record.output) + "\n"
                       : eval::summary_table(summary, o.record.output));
  if (!summary.error.empty()) std::cerr << "cooperrisk record: " << summary.error << "\n";
  return summary.ok() ? 0 : 1;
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
  cmd->add_option("-o,--output", o->record.output, "the recording to write (.db)");
  cmd->add_option("--duration", o->record.duration_s, "stop after this many seconds (0 = no limit)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--ticks", o->record.ticks,
                  "record this many v2x/clock ticks, then stop at the next tick or when the "
                  "domain is quiet for --idle seconds (0 = no limit)");
  cmd->add_option("--idle", o->record.idle_s, "with --ticks: quiet time after the last tick [s]")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--topic", o->record.topics,
                  "also record TOPIC=Type (e.g. v2x/risk_map_b=RiskMap); repeatable");
  cmd->add_flag("--transient-local", o->record.transient_local,
                "subscribe transient-local: records a replay whole whatever the discovery "
                "order (its history of 100 per key), but matches only transient-local writers");
  cmd->add_option("--scenario", o->record.scenario, "scenario name stored in run_metadata");
  cmd->add_option("--commit-interval-ms", o->record.commit_interval_ms,
                  "longest time a message stays uncommitted [ms]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--report-as", o->record.report_as,
                  "report every tick as this node (world --lock-step NAME): nothing is missed");
  cmd->add_flag("--force", o->record.overwrite, "replace an existing output file");
  cmd->add_flag("--json", o->json, "one JSON summary on stdout instead of the table");
  cmd->add_flag("-q,--quiet", o->quiet, "no progress line");
  cmd->add_flag("--print-schema", o->print_schema, "print the recording's SQL schema and exit");
  cmd->callback([o, &exit_code] { exit_code = run_record(*o); });
}

}  // namespace cooperrisk::tools
