// `cooperrisk replay`: publishes a recording's messages again on their topics with
// their original relative timing (scaled by --speed).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "commands.hpp"
#include "cooperrisk/bus/bus_factory.hpp"
#include "cooperrisk/eval/recorder.hpp"
#include "cooperrisk/eval/recording_reader.hpp"

namespace cooperrisk::tools {
namespace {

using namespace std::chrono_literals;
using Steady = std::chrono::steady_clock;

std::atomic<bool> g_stop{false};
extern "C" void on_replay_stop_signal(int) { g_stop = true; }

struct ReplayOptions {
  std::string file;
  std::string bus = "cyclone";
  std::uint32_t domain = 0;
  bool loopback = false;
  double speed = 1.0;
  double wait_match_s = 3.0;
  double wait_ack_s = 3.0;
  bool json = false;
  bool quiet = false;
};

int run_replay(const ReplayOptions& o) {
  auto reader = eval::RecordingReader::open(o.file);
  if (!reader) {
    std::cerr << "cooperrisk replay: " << reader.error() << "\n";
    return 2;
  }
  for (const auto& w : (*reader)->warnings())
    std::cerr << "cooperrisk replay: warning: " << w << "\n";
  SystemClock clock;
  auto b = bus::make_bus(*bus::parse_bus_kind(o.bus), bus::dds_config_for(o.domain, o.loopback),
                         "replay", clock);
  eval::ReplayOptions ropt;
  ropt.speed = o.speed;
  auto replayer = eval::Replayer::create(*b, **reader, ropt);
  if (!replayer) {
    std::cerr << "cooperrisk replay: " << replayer.error() << "\n";
    return 2;
  }
  std::signal(SIGINT, on_replay_stop_signal);
  std::signal(SIGTERM, on_replay_stop_signal);
  // DDS discovery: volatile subscribers that have not matched yet would miss the start.
  const auto match_deadline = Steady::now() + std::chrono::duration<double>(o.wait_match_s);
  while (!g_stop && Steady::now() < match_deadline) {
    const auto [matched, all] = (*replayer)->matched();
    if (matched == all) break;
    b->spin_once(20ms);
  }
  if (!o.quiet) {
    for (const auto& t : (*replayer)->unmatched_topics())
      std::cerr << "cooperrisk replay: no subscriber on " << t << " yet\n";
  }
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  auto last_progress = Steady::now();
  const auto start = Steady::now();
  std::uint64_t done = 0;
  auto n = (*replayer)->run([] { return !g_stop.load(); },
                            [&](const eval::RecordedMessage&) {
                              ++done;
                              b->spin_once(0ns);  // problems and our own callbacks, if any
                              const auto now = Steady::now();
                              if (!o.quiet && now - last_progress >= 2s) {
                                last_progress = now;
                                std::cerr << "cooperrisk replay: " << done << " messages, "
                                          << std::fixed << std::setprecision(1)
                                          << std::chrono::duration<double>(now - start).count()
                                          << " s" << (tty ? "   \r" : "\n") << std::flush;
                              }
                            });
  if (!o.quiet && tty && done > 0) std::cerr << "\n";
  // Let reliable subscribers take the tail before the participant goes away.
  const bool acknowledged = (*replayer)->wait_for_acknowledgments(
      std::chrono::duration_cast<std::chrono::nanoseconds>(
          std::chrono::duration<double>(o.wait_ack_s)));
  if (!acknowledged && !o.quiet) {
    std::cerr << "cooperrisk replay: not every subscriber acknowledged every message within "
              << o.wait_ack_s << " s (--wait-ack)\n";
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (!n) {
    std::cerr << "cooperrisk replay: " << n.error() << "\n";
    return 1;
  }
  const auto counts = (*replayer)->counts();
  std::uint64_t failed = 0;
  for (const auto& c : counts) failed += c.failed;
  const double seconds = std::chrono::duration<double>(Steady::now() - start).count();
  if (o.json) {
    nlohmann::json per_topic = nlohmann::json::object();
    for (const auto& c : counts) per_topic[c.topic.topic] = c.messages;
    std::cout << nlohmann::json{{"file", o.file},
                                {"messages", *n},
                                {"failed", failed},
                                {"seconds", seconds},
                                {"interrupted", g_stop.load()},
                                {"acknowledged", acknowledged},
                                {"topics", per_topic}}
                     .dump()
              << "\n";
  } else {
    std::cout << "replayed " << *n << " messages from " << o.file << " in " << std::fixed
              << std::setprecision(1) << seconds << " s" << (g_stop ? " (interrupted)" : "")
              << "\n";
    for (const auto& c : counts) {
      std::cout << "  " << std::left << std::setw(24) << c.topic.topic << std::right
                << std::setw(10) << c.messages;
      if (c.failed > 0) std::cout << "  (" << c.failed << " failed)";
      std::cout << "\n";
    }
  }
  return failed > 0 ? 1 : 0;
}

}  // namespace

void add_replay_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<ReplayOptions>();
  CLI::App* cmd = app.add_subcommand(
      "replay", "publish a recording again on its topics with the original timing");
  cmd->add_option("file", o->file, "recording written by cooperrisk record")->required();
  cmd->add_option("--bus", o->bus, "fastdds or cyclone")
      ->check(CLI::IsMember({"fastdds", "cyclone"}))
      ->capture_default_str();
  cmd->add_option("--domain", o->domain, "DDS domain id")->capture_default_str();
  cmd->add_flag("--loopback", o->loopback, "DDS on 127.0.0.1 only, no multicast");
  cmd->add_option("--speed", o->speed,
                  "playback speed (2 = twice as fast, 0 = as fast as possible)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--wait-match", o->wait_match_s,
                  "wait up to this long for a subscriber on every topic before starting [s]")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--wait-ack", o->wait_ack_s,
                  "at the end, wait up to this long for every matched reliable subscriber to "
                  "acknowledge every message [s] (JSON: \"acknowledged\")")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "one JSON summary on stdout instead of the table");
  cmd->add_flag("-q,--quiet", o->quiet, "no progress line");
  cmd->callback([o, &exit_code] { exit_code = run_replay(*o); });
}

}  // namespace cooperrisk::tools
