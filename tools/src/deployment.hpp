#pragma once
// The deployment file of `cooperrisk launch` and the launcher's pure decisions: which
// executable a role runs, its command line, when a process counts as ready, whether a
// process that ended is started again, and the latency statistics of the summary.
// No processes, no bus: launch_command.cpp does the running; this part is unit-tested
// (tests/tools/deployment_test.cpp). docs/deployment.md ("cooperrisk launch") is the
// user's description of the file.
//
//   domain: 17                # optional; overrides every profile's domain_id
//   loopback: true            # 127.0.0.1 only, no multicast (one host, tests)
//   dds: ../dds/one_host.yaml # optional default DdsConfig profile of every process
//   ready_timeout_s: 60
//   duration_s: 0             # 0 = until SIGINT/SIGTERM
//   processes:
//     - {name: cav1, role: agent, config: default/cav1.yaml, bus: cyclone,
//        restart: on-failure, max_restarts: 3}
//
// Paths (config, dds) are relative to the deployment file's folder.

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cooperrisk/bus/bus_factory.hpp"
#include "percentile.hpp"

namespace cooperrisk::tools {

/// The six role executables of the process contract (cooperrisk/cli/node_process.hpp).
enum class Role : std::uint8_t { kAgent, kFusionServer, kRiskService, kPlanner, kWorld, kRecorder };
constexpr auto enum_names(Role /*unused*/) {
  return std::array{std::pair{Role::kAgent, std::string_view("agent")},
                    std::pair{Role::kFusionServer, std::string_view("fusion_server")},
                    std::pair{Role::kRiskService, std::string_view("risk_service")},
                    std::pair{Role::kPlanner, std::string_view("planner")},
                    std::pair{Role::kWorld, std::string_view("world")},
                    std::pair{Role::kRecorder, std::string_view("recorder")}};
}

enum class RestartPolicy : std::uint8_t { kNever, kOnFailure };
constexpr auto enum_names(RestartPolicy /*unused*/) {
  return std::array{std::pair{RestartPolicy::kNever, std::string_view("never")},
                    std::pair{RestartPolicy::kOnFailure, std::string_view("on-failure")}};
}

/// How the launcher knows a process is ready.
enum class Readiness : std::uint8_t {
  kStatus,     ///< its first msg::Status on v2x/status (node_name = the node of its ready line)
  kReadyLine,  ///< its "<program>: ready: ..." line (roles that publish no Status)
};

/// One process of the deployment file.
struct ProcessSpec {
  std::string name;
  Role role = Role::kAgent;
  std::string config;
  bus::BusKind bus = bus::BusKind::kCyclone;
  std::string dds;
  std::vector<std::string> args;
  RestartPolicy restart = RestartPolicy::kNever;
  std::uint32_t max_restarts = 3;
  double restart_delay_s = 0.5;
  std::string net_namespace;

  template <class V>
  void visit_config(V& v) {
    v.required("name", name, "process name: the log prefix [name] and the summary row");
    v.required("role", role, "agent|fusion_server|risk_service|planner|world|recorder");
    v.required("config", config, "the role's --config file (relative to the deployment file)");
    v("bus", bus, "fastdds|cyclone (inproc has no peers: refused)");
    v("dds", dds, "DdsConfig profile (--dds); empty = the deployment's dds");
    v("args", args, "extra command-line arguments of the role");
    v("restart", restart, "never|on-failure: start again after a non-zero exit");
    v("max_restarts", max_restarts, "restarts at most this often (on-failure)");
    v("restart_delay_s", restart_delay_s, "wait this long before a restart [s]");
    v("namespace", net_namespace,
      "run inside this network namespace (ip netns exec; needs root); empty = the launcher's");
  }
};

/// The deployment file as written.
struct DeploymentFile {
  std::optional<std::uint32_t> domain;
  bool loopback = false;
  std::string dds;
  bus::BusKind monitor_bus = bus::BusKind::kCyclone;
  double ready_timeout_s = 60.0;
  double duration_s = 0.0;
  double stop_grace_s = 10.0;
  std::vector<ProcessSpec> processes;

  template <class V>
  void visit_config(V& v) {
    v("domain", domain, "DDS domain of every process (--domain); null = each profile's");
    v("loopback", loopback, "127.0.0.1 only, no multicast (--loopback): one host, tests");
    v("dds", dds, "default DdsConfig profile of every process and of the launcher's monitor");
    v("monitor_bus", monitor_bus, "fastdds|cyclone: the launcher's own bus (v2x/status, plan, clock)");
    v("ready_timeout_s", ready_timeout_s, "every process ready within this, else stop all [s]");
    v("duration_s", duration_s, "stop all after this many wall seconds; 0 = until SIGINT/SIGTERM");
    v("stop_grace_s", stop_grace_s, "SIGTERM, then SIGKILL after this [s]");
    v.required("processes", processes, "the processes to start, in this order");
  }
};

/// A loaded and checked deployment: paths resolved against the file's folder.
struct Deployment {
  std::filesystem::path file;
  DeploymentFile spec;  ///< config and dds paths made absolute (dds: the default applied)
};

/// Loads `file` with the strict config loader (unknown keys, wrong types: ConfigError) and
/// checks it: unique names of [A-Za-z0-9_.-], bus not inproc, configs and profiles that
/// exist, ready_timeout_s > 0, duration_s >= 0, stop_grace_s > 0, restart_delay_s in
/// [0, 3600], max_restarts <= 1000. Throws config::ConfigError naming file and field.
[[nodiscard]] Deployment load_deployment(const std::filesystem::path& file);

/// A number as log lines, YAML and command lines want it: shortest form ("0.5", "220").
[[nodiscard]] std::string format_number(double v);

/// The executable's file name of a role ("cooperrisk-agent", ...).
[[nodiscard]] std::string_view role_executable(Role role);
/// The executable's folder inside a CMake build tree, relative to its root ("agents/node").
[[nodiscard]] std::string_view role_build_subdir(Role role);
[[nodiscard]] Readiness role_readiness(Role role);

/// Where the launcher looks for a role's executable, in this order: `bin_dir` (--bin-dir,
/// else $COOPERRISK_BIN_DIR) when given; the folder of the running `cooperrisk` (an
/// installed layout, all in bin/); the build tree that holds it (cooperrisk is at
/// <build>/tools/cooperrisk, the role at <build>/<role_build_subdir>/).
[[nodiscard]] std::vector<std::filesystem::path> executable_candidates(
    Role role, const std::filesystem::path& self_executable, const std::string& bin_dir);

/// The role's command line: exe --config C --bus B [--dds P] [--domain N] [--loopback]
/// args...; prefixed with `ip netns exec NS` when the process has a namespace.
[[nodiscard]] std::vector<std::string> process_argv(const Deployment& deployment,
                                                    const ProcessSpec& process,
                                                    const std::string& executable);

/// The node name of a ready line "<program>: ready: <node> on <bus>, domain <id>".
[[nodiscard]] std::optional<std::string> parse_ready_line(std::string_view line);

/// What to do after a process ended by itself.
struct ExitDecision {
  bool restart = false;
  double delay_s = 0.0;
  std::string reason;  ///< for the log: why (not) restarted
};
/// Restarted only under on-failure, for a non-zero exit other than 2 (the contract's bad
/// config: it would fail again), with restarts left, while the launcher is not stopping.
[[nodiscard]] ExitDecision decide_after_exit(const ProcessSpec& process, int exit_code,
                                             std::uint32_t restarts_done, bool stopping);

/// "exit 0", "exit 3", "killed by SIGKILL" for a code (128 + signal for signals).
[[nodiscard]] std::string describe_exit(int exit_code);

/// Samples per key; nearest-rank percentiles (percentile.hpp).
class LatencySamples {
 public:
  void add(const std::string& key, double value_s) { samples_[key].push_back(value_s); }
  struct Summary {
    std::size_t count = 0;
    double p50_s = 0.0;
    double p99_s = 0.0;
    double max_s = 0.0;
  };
  /// Keys in order, with their summary.
  [[nodiscard]] std::map<std::string, Summary> summarize() const;
  [[nodiscard]] bool empty() const { return samples_.empty(); }

 private:
  std::map<std::string, std::vector<double>> samples_;
};

}  // namespace cooperrisk::tools
