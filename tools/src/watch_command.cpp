// `cooperrisk watch`: a world monitor. Subscribes to v2x/clock and v2x/ground_truth,
// prints one line per tick (or one JSON object at the end) and, with --report-as,
// takes part in the world's lock-step as a named node.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "commands.hpp"
#include "cooperrisk/bus/bus_factory.hpp"
#include "cooperrisk/msg/messages.hpp"

namespace cooperrisk::tools {
namespace {

using namespace std::chrono_literals;

struct WatchOptions {
  std::string bus = "cyclone";
  std::uint32_t domain = 0;
  bool loopback = false;
  std::uint64_t ticks = 0;  // 0 = until the timeout
  double timeout_s = 30.0;
  std::string report_as;
  bool json = false;
  std::uint32_t participants = 1;  // extra ones only follow the clock (soak tests)
};

/// An extra participant that follows the clock and counts what it missed.
struct ClockFollower {
  std::unique_ptr<bus::Bus> bus;
  bus::Subscription<msg::Clock> sub;
  std::uint64_t received = 0;
  std::uint64_t last_tick = 0;
  std::uint64_t gaps = 0;  // ticks skipped or out of order
};

int run_watch(const WatchOptions& o) {
  SystemClock clock;
  auto bus = bus::make_bus(*bus::parse_bus_kind(o.bus), bus::dds_config_for(o.domain, o.loopback),
                           o.report_as.empty() ? "watch" : o.report_as, clock);
  auto status = bus->advertise<msg::Status>("v2x/status", bus::QoS::reliable());
  std::vector<std::unique_ptr<ClockFollower>> followers;
  for (std::uint32_t i = 1; i < o.participants; ++i) {
    auto f = std::make_unique<ClockFollower>();
    f->bus = bus::make_bus(*bus::parse_bus_kind(o.bus), bus::dds_config_for(o.domain, o.loopback),
                           "watch_" + std::to_string(i), clock);
    f->sub = f->bus->subscribe<msg::Clock>(
        "v2x/clock", bus::QoS::reliable(100), [p = f.get()](const msg::Clock& c, const bus::SampleInfo&) {
          if (p->received > 0 && c.tick == p->last_tick) return;  // a re-sent tick
          if (p->received > 0 && c.tick != p->last_tick + 1) ++p->gaps;
          p->last_tick = c.tick;
          ++p->received;
        });
    followers.push_back(std::move(f));
  }
  std::uint64_t received = 0, out_of_order = 0, last_tick = 0, truths = 0;
  std::int64_t first_tick = -1;
  std::size_t last_objects = 0;
  std::uint64_t last_frame = 0;
  std::int64_t last_sim_time_ns = 0;
  // A tick is reported once both its clock and its ground truth are in: DDS orders
  // samples per topic only, and the world's resend repeats only the last tick, so a
  // report on the clock alone could let the world move on past a truth still lost.
  const auto report = [&](std::uint64_t tick) {
    if (o.report_as.empty() || received == 0 || truths == 0 || last_tick != tick ||
        last_frame != tick)
      return;
    msg::Status s;
    s.node_name = o.report_as;
    s.stamp_ns = last_sim_time_ns;
    s.health = msg::Health::kOk;
    s.counters.push_back({"tick", tick});
    status.publish(s);
  };
  auto clock_sub = bus->subscribe<msg::Clock>(
      "v2x/clock", bus::QoS::reliable(100), [&](const msg::Clock& c, const bus::SampleInfo&) {
        const bool repeat = received > 0 && c.tick == last_tick;  // the world re-sent a tick
        if (!repeat) {
          if (first_tick < 0) first_tick = static_cast<std::int64_t>(c.tick);
          if (received > 0 && c.tick != last_tick + 1) ++out_of_order;
          last_tick = c.tick;
          last_sim_time_ns = c.sim_time_ns;
          ++received;
        }
        report(c.tick);
      });
  auto truth_sub = bus->subscribe<msg::GroundTruth>(
      "v2x/ground_truth", bus::QoS::reliable(100),
      [&](const msg::GroundTruth& g, const bus::SampleInfo&) {
        if (truths > 0 && g.frame == last_frame) {  // a re-sent tick
          report(g.frame);
          return;
        }
        last_frame = g.frame;
        ++truths;
        last_objects = g.objects.size();
        if (!o.json)
          std::cout << "t=" << static_cast<double>(g.stamp_ns) * 1e-9 << " s  frame " << g.frame
                    << "  " << g.objects.size() << " objects\n";
        report(g.frame);
      });
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(o.timeout_s);
  // Done once every tick's clock and ground truth are in: the last truth may arrive
  // after the last clock.
  const auto done = [&] { return o.ticks != 0 && received >= o.ticks && truths >= o.ticks; };
  while (std::chrono::steady_clock::now() < deadline && !done()) {
    bus->spin_once(followers.empty() ? 10ms : 2ms);
    for (auto& f : followers) f->bus->spin_once(0ms);
  }
  // Let the last report reach the world before the participant goes away.
  status.wait_for_acknowledgments(2s);
  const bool complete = o.ticks == 0 || done();
  std::uint64_t follower_gaps = 0, follower_min_ticks = received;
  for (const auto& f : followers) {
    follower_gaps += f->gaps;
    follower_min_ticks = std::min(follower_min_ticks, f->received);
  }
  if (o.json) {
    nlohmann::json j{{"participants", o.participants},
                     {"followers_gaps", follower_gaps},
                     {"followers_min_ticks", follower_min_ticks},
                     {"ticks_received", received},
                     {"first_tick", first_tick},
                     {"last_tick", last_tick},
                     {"out_of_order", out_of_order},
                     {"ground_truth_received", truths},
                     {"objects_last", last_objects},
                     {"complete", complete}};
    std::cout << j.dump() << "\n";
  }
  if (!complete) {
    std::cerr << "cooperrisk watch: received " << received << " clocks and " << truths << " ground truths of "
              << o.ticks << " ticks within "
              << o.timeout_s << " s\n";
    return 1;
  }
  return 0;
}

}  // namespace

void add_watch_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<WatchOptions>();
  CLI::App* w =
      app.add_subcommand("watch", "print the world's clock and ground truth; join its lock-step");
  w->add_option("--bus", o->bus, "inproc, fastdds or cyclone")
      ->check(CLI::IsMember({"fastdds", "cyclone"}));
  w->add_option("--domain", o->domain, "DDS domain id");
  w->add_flag("--loopback", o->loopback, "DDS on 127.0.0.1 only, no multicast");
  w->add_option("--ticks", o->ticks, "stop after this many ticks (0 = run until --timeout)");
  w->add_option("--timeout", o->timeout_s, "give up after this many seconds");
  w->add_option("--report-as", o->report_as,
                "report every tick as this node (world --lock-step NAME)");
  w->add_flag("--json", o->json, "one JSON summary instead of a line per tick");
  w->add_option("--participants", o->participants,
                "DDS participants in this process; the extra ones follow the clock and count "
                "missed ticks (soak tests)")
      ->check(CLI::Range(1U, 500U));
  w->callback([o, &exit_code] { exit_code = run_watch(*o); });
}

}  // namespace cooperrisk::tools
