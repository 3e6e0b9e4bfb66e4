#pragma once
// The process contract every role executable (cooperrisk-agent, -fusion, -risk,
// -planner, -world, -recorder) follows; docs/deployment.md describes it for users.
//
//   * Options: --config FILE, --bus inproc|fastdds|cyclone, --dds PROFILE (a DdsConfig
//     YAML, deploy/dds/*.yaml), --domain N (overrides the profile's domain_id),
//     --loopback (127.0.0.1 only, no multicast: tests), --timeout S (0 = no limit) and
//     --check-config (load and check everything, touch no network, exit).
//   * Exit codes: 0 done or stopped by SIGINT/SIGTERM; 1 a run-time failure (no DDS
//     participant, a lock-step peer that never answered, a recording that did not
//     close); 2 a bad command line or config, with a message naming the file and key.
//   * Start-up: once its bus and node exist the process writes one line
//     "<program>: ready: <node> on <bus>, domain <id>" to stderr (what launchers and
//     the system tests wait for).
//   * Shutdown: SIGINT and SIGTERM only set a flag; the main loop ends, the node waits
//     up to kExitFlushTimeout for its last samples to be acknowledged (flush()), the node
//     and then the bus are destroyed (DDS writers, readers and the participant deleted)
//     and main returns normally.
//
// Threading: everything here is for main()'s thread; the signal handler only writes
// an atomic flag.

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "cooperrisk/bus/bus.hpp"
#include "cooperrisk/bus/bus_factory.hpp"
#include "cooperrisk/bus/dds_config.hpp"
#include "cooperrisk/core/clock.hpp"

namespace cooperrisk::cli {

/// Exit codes of the role executables.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadConfig = 2;
/// How long a role waits at exit for its reliable subscribers to acknowledge its last
/// samples (the node's flush()): its last tick report must not leave with it.
inline constexpr std::chrono::seconds kExitFlushTimeout{2};

/// The options shared by every role executable (see the header comment).
struct NodeOptions {
  std::string config_file;
  std::string bus_name = "cyclone";
  std::string dds_file;
  std::optional<std::uint32_t> domain;
  bool loopback = false;
  bool check_config = false;
  double timeout_s = 0.0;  ///< wall seconds; 0 = until a signal (or the role's own end)
};

/// Adds the shared options to `app`, bound to `options`. `config_required`: whether
/// --config must be given (roles that can run on defaults plus flags leave it off).
void add_node_options(CLI::App& app, NodeOptions& options, const std::string& config_help,
                      bool config_required);

/// The bus kind of --bus (validated by the option's check).
[[nodiscard]] bus::BusKind bus_kind(const NodeOptions& options);

/// The process's DDS settings: the --dds profile loaded with the strict config loader
/// (unknown keys rejected; throws config::ConfigError naming the file and key), or the
/// DdsConfig defaults; then --loopback (interface 127.0.0.1, no multicast, peer
/// 127.0.0.1) and --domain applied over it.
[[nodiscard]] bus::DdsConfig load_dds_config(const NodeOptions& options);

/// A path from a config file is relative to that file's folder; "" and absolute paths
/// are returned unchanged, as is every path when `config_file` is empty.
[[nodiscard]] std::string path_beside(const std::string& config_file, const std::string& path);

/// The role's bus: make_bus() with the process's DDS settings. Throws
/// std::runtime_error when the participant cannot be created.
[[nodiscard]] std::unique_ptr<bus::Bus> make_node_bus(const NodeOptions& options,
                                                      const bus::DdsConfig& dds,
                                                      const std::string& node_name,
                                                      const Clock& clock);

/// Writes "<program>: ready: <node> on <bus>, domain <id>" (one line, stderr).
void report_ready(std::string_view program, std::string_view node_name,
                  const NodeOptions& options, const bus::DdsConfig& dds);

/// Writes "<program>: <file>: ok" (stdout) for --check-config.
void report_config_ok(std::string_view program, const NodeOptions& options);

/// SIGINT/SIGTERM handling for the lifetime of the object: the signals set a flag
/// instead of killing the process, so main() can end its loop and destroy its DDS
/// entities. The previous handlers come back in the destructor. One at a time.
class StopSignal {
 public:
  /// `timeout_s` > 0 also ends keep_running() after that many wall seconds.
  explicit StopSignal(double timeout_s = 0.0);
  ~StopSignal();
  StopSignal(const StopSignal&) = delete;
  StopSignal& operator=(const StopSignal&) = delete;

  /// No signal yet and the timeout (if any) not reached.
  [[nodiscard]] bool keep_running() const;
  /// The signal that arrived (SIGINT or SIGTERM), 0 when none.
  [[nodiscard]] int signal_received() const;

 private:
  std::optional<std::chrono::steady_clock::time_point> deadline_;
};

/// Returns `make()`; a std::invalid_argument it throws comes back with "<source>: "
/// before its message (node constructors name the key, not the file it came from).
template <class F>
decltype(auto) naming_source(const std::string& source, F&& make) {
  try {
    return std::forward<F>(make)();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
}

/// Runs `body` and turns the exceptions of start-up into the contract's exit codes,
/// printing "<program>: <what>" to stderr: config::ConfigError and
/// std::invalid_argument → 2, any other std::exception → 1.
[[nodiscard]] int run_guarded(std::string_view program, const std::function<int()>& body);

}  // namespace cooperrisk::cli
