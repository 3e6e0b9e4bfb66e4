#include "deployment.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <csignal>
#include <cstring>
#include <regex>
#include <set>
#include <sstream>

#include "cooperrisk/core/config.hpp"

namespace cooperrisk::tools {
namespace {

namespace fs = std::filesystem;

struct RoleInfo {
  Role role;
  std::string_view executable;
  std::string_view build_subdir;
  Readiness readiness;
};

// The one table of the roles. The recorder publishes no Status (unless report_as makes
// it a lock-step peer, which a wall-time deployment does not use): its ready line counts.
constexpr std::array kRoles{
    RoleInfo{Role::kAgent, "cooperrisk-agent", "agents/node", Readiness::kStatus},
    RoleInfo{Role::kFusionServer, "cooperrisk-fusion", "fusion_server/node", Readiness::kStatus},
    RoleInfo{Role::kRiskService, "cooperrisk-risk", "risk_service/node", Readiness::kStatus},
    RoleInfo{Role::kPlanner, "cooperrisk-planner", "planner/node", Readiness::kStatus},
    RoleInfo{Role::kWorld, "cooperrisk-world", "sim/world", Readiness::kStatus},
    RoleInfo{Role::kRecorder, "cooperrisk-recorder", "eval/recorder", Readiness::kReadyLine},
};

const RoleInfo& info(Role role) {
  return *std::find_if(kRoles.begin(), kRoles.end(), [&](const RoleInfo& r) { return r.role == role; });
}

[[noreturn]] void fail(const fs::path& file, const std::string& what) {
  throw config::ConfigError(file.string() + ": " + what);
}

std::string resolve(const fs::path& file, const std::string& path) {
  if (path.empty()) return path;
  const fs::path p(path);
  return (p.is_absolute() ? p : fs::absolute(file).parent_path() / p).lexically_normal().string();
}

bool valid_name(const std::string& name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-' || c == '.';
  });
}


}  // namespace

Deployment load_deployment(const fs::path& file) {
  Deployment d;
  d.file = fs::absolute(file).lexically_normal();
  d.spec = config::load_file<DeploymentFile>(file);
  DeploymentFile& s = d.spec;
  if (s.monitor_bus == bus::BusKind::kInProcess) {
    fail(file, "monitor_bus = inproc, expected fastdds or cyclone (inproc has no peers)");
  }
  if (!(s.ready_timeout_s > 0.0)) fail(file, "ready_timeout_s = " + format_number(s.ready_timeout_s) + ", expected > 0");
  if (!(s.duration_s >= 0.0)) fail(file, "duration_s = " + format_number(s.duration_s) + ", expected >= 0 (0 = until a signal)");
  if (!(s.stop_grace_s > 0.0)) fail(file, "stop_grace_s = " + format_number(s.stop_grace_s) + ", expected > 0");
  if (s.processes.empty()) fail(file, "processes: empty, expected at least one process");
  s.dds = resolve(file, s.dds);
  if (!s.dds.empty() && !fs::is_regular_file(s.dds)) fail(file, "dds = " + s.dds + ": no such file");
  std::set<std::string> names;
  for (std::size_t i = 0; i < s.processes.size(); ++i) {
    ProcessSpec& p = s.processes[i];
    const std::string at = "processes[" + std::to_string(i) + "]";
    if (!valid_name(p.name)) {
      fail(file, at + ".name = '" + p.name + "', expected letters, digits, '_', '-' or '.'");
    }
    if (!names.insert(p.name).second) fail(file, at + ".name = " + p.name + ": used twice");
    if (p.bus == bus::BusKind::kInProcess) {
      fail(file, at + ".bus = inproc, expected fastdds or cyclone (inproc has no peers)");
    }
    if (p.config.empty()) fail(file, at + ".config: empty, expected the role's config file");
    p.config = resolve(file, p.config);
    if (!fs::is_regular_file(p.config)) fail(file, at + ".config = " + p.config + ": no such file");
    p.dds = p.dds.empty() ? s.dds : resolve(file, p.dds);
    if (!p.dds.empty() && !fs::is_regular_file(p.dds)) fail(file, at + ".dds = " + p.dds + ": no such file");
    if (!(p.restart_delay_s >= 0.0 && p.restart_delay_s <= 3600.0)) {
      fail(file, at + ".restart_delay_s = " + format_number(p.restart_delay_s) + ", expected in [0, 3600]");
    }
    if (p.max_restarts > 1000) {
      fail(file, at + ".max_restarts = " + std::to_string(p.max_restarts) + ", expected in [0, 1000]");
    }
    if (!p.net_namespace.empty() && !valid_name(p.net_namespace)) {
      fail(file, at + ".namespace = '" + p.net_namespace + "', expected a network namespace name");
    }
  }
  return d;
}

std::string format_number(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

std::string_view role_executable(Role role) { return info(role).executable; }
std::string_view role_build_subdir(Role role) { return info(role).build_subdir; }
Readiness role_readiness(Role role) { return info(role).readiness; }

std::vector<fs::path> executable_candidates(Role role, const fs::path& self_executable,
                                            const std::string& bin_dir) {
  const fs::path exe(role_executable(role));
  std::vector<fs::path> out;
  if (!bin_dir.empty()) out.push_back(fs::path(bin_dir) / exe);
  const fs::path self_dir = self_executable.parent_path();
  out.push_back(self_dir / exe);
  // <build>/tools/cooperrisk -> <build>
  const fs::path build_root = self_dir.parent_path();
  out.push_back((build_root / role_build_subdir(role) / exe).lexically_normal());
  return out;
}

std::vector<std::string> process_argv(const Deployment& deployment, const ProcessSpec& process,
                                      const std::string& executable) {
  std::vector<std::string> argv;
  if (!process.net_namespace.empty()) argv = {"ip", "netns", "exec", process.net_namespace};
  argv.insert(argv.end(), {executable, "--config", process.config, "--bus",
                           std::string(bus::to_string(process.bus))});
  if (!process.dds.empty()) argv.insert(argv.end(), {"--dds", process.dds});
  if (deployment.spec.domain) argv.insert(argv.end(), {"--domain", std::to_string(*deployment.spec.domain)});
  if (deployment.spec.loopback) argv.emplace_back("--loopback");
  argv.insert(argv.end(), process.args.begin(), process.args.end());
  return argv;
}

std::optional<std::string> parse_ready_line(std::string_view line) {
  static const std::regex re(R"(^\S+: ready: (\S+) on \S+, domain \d+\s*$)");
  std::match_results<std::string_view::const_iterator> m;
  if (!std::regex_match(line.begin(), line.end(), m, re)) return std::nullopt;
  return m[1].str();
}

ExitDecision decide_after_exit(const ProcessSpec& process, int exit_code, std::uint32_t restarts_done,
                               bool stopping) {
  ExitDecision d;
  if (stopping) {
    d.reason = "the launcher is stopping";
  } else if (exit_code == 0) {
    d.reason = "it ended cleanly";
  } else if (process.restart == RestartPolicy::kNever) {
    d.reason = "restart: never";
  } else if (exit_code == 2) {
    d.reason = "exit 2 is a bad command line or config: it would fail again";
  } else if (restarts_done >= process.max_restarts) {
    d.reason = "max_restarts (" + std::to_string(process.max_restarts) + ") used up";
  } else {
    d.restart = true;
    d.delay_s = process.restart_delay_s;
    d.reason = "restart: on-failure, restart " + std::to_string(restarts_done + 1) + " of " +
               std::to_string(process.max_restarts);
  }
  return d;
}

std::string describe_exit(int exit_code) {
  if (exit_code > 128 && exit_code < 128 + 65) {
    const char* name = sigabbrev_np(exit_code - 128);
    return "killed by SIG" + std::string(name != nullptr ? name : std::to_string(exit_code - 128).c_str());
  }
  return "exit " + std::to_string(exit_code);
}

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const auto n = values.size();
  auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(n)));
  rank = std::clamp<std::size_t>(rank, 1, n);
  return values[rank - 1];
}

std::map<std::string, LatencySamples::Summary> LatencySamples::summarize() const {
  std::map<std::string, Summary> out;
  for (const auto& [key, v] : samples_) {
    Summary s;
    s.count = v.size();
    s.p50_s = percentile(v, 0.5);
    s.p99_s = percentile(v, 0.99);
    s.max_s = v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
    out[key] = s;
  }
  return out;
}

}  // namespace cooperrisk::tools
