#include "cooperrisk/cli/node_process.hpp"

#include <atomic>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "cooperrisk/core/config.hpp"

namespace cooperrisk::cli {
namespace {

// Written by the signal handler; lock-free so that is async-signal-safe.
std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void cooperrisk_cli_on_stop_signal(int signal_number) { g_signal.store(signal_number); }

struct SavedHandlers {
  struct sigaction interrupt {};
  struct sigaction terminate {};
};
SavedHandlers g_saved;
std::atomic<bool> g_installed{false};

}  // namespace

void add_node_options(CLI::App& app, NodeOptions& options, const std::string& config_help,
                      bool config_required) {
  auto* config = app.add_option("--config", options.config_file, config_help)
                     ->check(CLI::ExistingFile);
  if (config_required) config->required();
  app.add_option("--bus", options.bus_name, "inproc (tests: no peers), fastdds or cyclone")
      ->check(CLI::IsMember({"inproc", "fastdds", "cyclone"}))
      ->capture_default_str();
  app.add_option("--dds", options.dds_file,
                 "DDS profile: DdsConfig YAML (deploy/dds/*.yaml); default: vendor defaults")
      ->check(CLI::ExistingFile);
  app.add_option("--domain", options.domain, "DDS domain id (overrides the profile's domain_id)");
  app.add_flag("--loopback", options.loopback,
               "DDS on 127.0.0.1 only, no multicast (tests, one host)");
  app.add_option("--timeout", options.timeout_s, "exit after this many wall seconds (0 = no limit)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_flag("--check-config", options.check_config,
               "load and check the config (and the files it names), then exit; no network");
}

bus::BusKind bus_kind(const NodeOptions& options) {
  const auto kind = bus::parse_bus_kind(options.bus_name);
  if (!kind) throw std::invalid_argument("--bus " + options.bus_name + ": expected inproc, fastdds or cyclone");
  return *kind;
}

bus::DdsConfig load_dds_config(const NodeOptions& options) {
  bus::DdsConfig dds =
      options.dds_file.empty() ? bus::DdsConfig{} : config::load_file<bus::DdsConfig>(options.dds_file);
  if (options.loopback) {
    const bus::DdsConfig loop = bus::loopback_dds_config(dds.domain_id);
    dds.network_interface = loop.network_interface;
    dds.multicast = loop.multicast;
    dds.peers = loop.peers;
  }
  if (options.domain) dds.domain_id = *options.domain;
  const auto beside_profile = [&](std::string_view, std::string& path, std::string_view) {
    path = path_beside(options.dds_file, path);
  };
  dds.security.visit_config(beside_profile);
  return dds;
}

std::string path_beside(const std::string& config_file, const std::string& path) {
  if (path.empty() || std::filesystem::path(path).is_absolute() || config_file.empty()) return path;
  return (std::filesystem::path(config_file).parent_path() / path).string();
}

std::unique_ptr<bus::Bus> make_node_bus(const NodeOptions& options, const bus::DdsConfig& dds,
                                        const std::string& node_name, const Clock& clock) {
  return bus::make_bus(bus_kind(options), dds, node_name, clock);
}

void report_ready(std::string_view program, std::string_view node_name, const NodeOptions& options,
                  const bus::DdsConfig& dds) {
  std::cerr << program << ": ready: " << node_name << " on " << options.bus_name << ", domain "
            << dds.domain_id << std::endl;
}

void report_config_ok(std::string_view program, const NodeOptions& options) {
  std::cout << program << ": " << (options.config_file.empty() ? "defaults" : options.config_file)
            << ": ok" << std::endl;
}

StopSignal::StopSignal(double timeout_s) {
  if (g_installed.exchange(true)) throw std::logic_error("cli::StopSignal: one at a time");
  g_signal = 0;
  struct sigaction action {};
  action.sa_handler = &cooperrisk_cli_on_stop_signal;
  sigemptyset(&action.sa_mask);
  // SA_RESTART: the signal may land on any thread, also a DDS vendor's; their system
  // calls resume instead of failing with EINTR. main() sees the flag at its next spin
  // timeout (every role spins in steps of at most 20 ms).
  action.sa_flags = SA_RESTART;
  sigaction(SIGINT, &action, &g_saved.interrupt);
  sigaction(SIGTERM, &action, &g_saved.terminate);
  if (timeout_s > 0.0) {
    deadline_ = std::chrono::steady_clock::now() +
                std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                    std::chrono::duration<double>(timeout_s));
  }
}

StopSignal::~StopSignal() {
  sigaction(SIGINT, &g_saved.interrupt, nullptr);
  sigaction(SIGTERM, &g_saved.terminate, nullptr);
  g_installed = false;
}

bool StopSignal::keep_running() const {
  if (g_signal.load() != 0) return false;
  return !deadline_ || std::chrono::steady_clock::now() < *deadline_;
}

int StopSignal::signal_received() const { return g_signal.load(); }

int run_guarded(std::string_view program, const std::function<int()>& body) {
  try {
    return body();
  } catch (const config::ConfigError& e) {  // names the file, key and line itself
    std::cerr << program << ": " << e.what() << "\n";
    return kExitBadConfig;
  } catch (const std::invalid_argument& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return kExitBadConfig;
  } catch (const std::exception& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return kExitFailure;
  }
}

}  // namespace cooperrisk::cli
