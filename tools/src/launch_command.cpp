// `cooperrisk launch DEPLOYMENT.yaml`: starts the processes of a deployment file
// (deployment.hpp), streams their output line by line with a "[name] " prefix, waits until
// every node is ready (its first v2x/status, or the ready line for the recorder), restarts
// crashed processes by their policy, stops all on SIGINT/SIGTERM or after duration_s
// (SIGTERM, SIGKILL after stop_grace_s) and prints a summary: exit codes, restarts, the
// per-stage latencies the nodes reported on v2x/status and the end-to-end latency tick
// capture -> plan written. docs/deployment.md ("cooperrisk launch") is the user's page.
//
// One thread: poll() on the children's pipes, spin_once() on the launcher's own bus,
// waitpid(WNOHANG) for exits.

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include "cooperrisk/bus/bus_factory.hpp"
#include "cooperrisk/cli/node_process.hpp"
#include "cooperrisk/core/clock.hpp"
#include "cooperrisk/core/config_error.hpp"
#include "deployment.hpp"
#include "subprocess.hpp"

namespace cooperrisk::tools {
namespace {

namespace fs = std::filesystem;
using Steady = std::chrono::steady_clock;
constexpr const char* kProgram = "cooperrisk launch";

struct LaunchOptions {
  std::string file;
  std::string bin_dir;
  std::string summary_json;
  bool dry_run = false;
};

double seconds(Steady::duration d) { return std::chrono::duration<double>(d).count(); }

void log(const std::string& line) { std::cerr << kProgram << ": " << line << std::endl; }

/// One process of the deployment and its runs.
struct Proc {
  const ProcessSpec* spec = nullptr;
  std::string executable;
  pid_t pid = -1;
  int out_fd = -1;
  int err_fd = -1;
  std::string out_buf;
  std::string err_buf;
  Steady::time_point started;
  std::optional<std::string> node;  ///< from the ready line of the current run
  bool ready = false;               ///< the current run is ready
  bool ever_ready = false;
  std::vector<double> ready_after_s;  ///< per run, from its start
  std::vector<pid_t> pids;
  std::uint32_t restarts = 0;
  std::optional<int> last_exit;
  std::optional<Steady::time_point> restart_at;
  bool finished = false;  ///< ended and not to be started again
  std::uint64_t status_count = 0;
  std::int64_t last_status_stamp = -1;
  std::optional<Steady::time_point> last_status_at;

  [[nodiscard]] bool running() const { return pid > 0; }
};

std::string find_executable(Role role, const std::string& bin_dir) {
  const auto candidates = executable_candidates(role, self_executable(), bin_dir);
  for (const auto& c : candidates) {
    if (::access(c.c_str(), X_OK) == 0) return c.string();
  }
  std::string tried;
  for (const auto& c : candidates) tried += "\n  " + c.string();
  throw std::runtime_error(std::string(role_executable(role)) + " not found (build it, or give --bin-dir); tried:" +
                           tried);
}

void start(Proc& p, const Deployment& d) {
  const auto argv_s = process_argv(d, *p.spec, p.executable);
  std::vector<char*> argv;
  for (const auto& a : argv_s) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  int out[2], err[2];
  if (::pipe2(out, O_CLOEXEC) != 0 || ::pipe2(err, O_CLOEXEC) != 0) {
    throw std::runtime_error("pipe: " + std::string(std::strerror(errno)));
  }
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork: " + std::string(std::strerror(errno)));
  if (pid == 0) {
    // Only async-signal-safe calls until exec. Own process group: a terminal's Ctrl-C
    // reaches the launcher alone, which stops the roles in order. Killed with the
    // launcher (SIGTERM) should the launcher itself die.
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);
    ::dup2(out[1], STDOUT_FILENO);
    ::dup2(err[1], STDERR_FILENO);
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::execvp(argv[0], argv.data());
    const char msg[] = "cooperrisk launch: exec failed\n";
    [[maybe_unused]] auto n = ::write(STDERR_FILENO, msg, sizeof msg - 1);
    ::_exit(127);
  }
  ::close(out[1]);
  ::close(err[1]);
  p.out_fd = out[0];
  p.err_fd = err[0];
  ::fcntl(p.out_fd, F_SETFL, O_NONBLOCK);
  ::fcntl(p.err_fd, F_SETFL, O_NONBLOCK);
  p.pid = pid;
  p.pids.push_back(pid);
  p.started = Steady::now();
  p.node.reset();
  p.ready = false;
  p.restart_at.reset();
  std::string cmd;
  for (const auto& a : argv_s) cmd += (cmd.empty() ? "" : " ") + a;
  log("started " + p.spec->name + " (pid " + std::to_string(pid) + "): " + cmd);
}

class Launcher {
 public:
  Launcher(const Deployment& d, const LaunchOptions& o) : d_(d), o_(o) {
    for (const auto& spec : d_.spec.processes) {
      Proc p;
      p.spec = &spec;
      p.executable = find_executable(spec.role, o.bin_dir);
      procs_.push_back(std::move(p));
    }
  }

  int run();

 private:
  void open_monitor();
  void pump_output(int timeout_ms);
  void drain(Proc& p);
  void read_fd(Proc& p, int& fd, std::string& buf, bool is_err);
  void on_line(Proc& p, const std::string& line, bool is_err);
  void mark_ready(Proc& p, const std::string& how);
  void reap();
  void on_exit(Proc& p, int code);
  void stop_all();
  [[nodiscard]] std::vector<std::string> not_ready() const;
  [[nodiscard]] bool all_ready() const { return not_ready().empty(); }
  int summarize(bool ready_failed);

  const Deployment& d_;
  const LaunchOptions& o_;
  std::vector<Proc> procs_;
  Steady::time_point t0_ = Steady::now();
  bool stopping_ = false;
  SystemClock clock_;
  std::unique_ptr<bus::Bus> bus_;
  std::vector<bus::Subscription<msg::Status>> status_sub_;
  std::vector<bus::Subscription<msg::Plan>> plan_sub_;
  std::vector<bus::Subscription<msg::Clock>> clock_sub_;
  LatencySamples stages_;
  LatencySamples end_to_end_;
  std::map<std::int64_t, std::int64_t> tick_written_ns_;  ///< sim stamp -> wall ns the world wrote it
  std::map<std::string, std::int64_t> last_capture_;      ///< per ego: newest capture counted
  std::map<std::string, std::map<std::string, std::uint64_t>> plans_;  ///< ego -> status -> count
};

void Launcher::open_monitor() {
  cli::NodeOptions n;
  n.bus_name = std::string(bus::to_string(d_.spec.monitor_bus));
  n.dds_file = d_.spec.dds;
  n.domain = d_.spec.domain;
  n.loopback = d_.spec.loopback;
  bus_ = bus::make_bus(d_.spec.monitor_bus, cli::load_dds_config(n), "launch", clock_);
  status_sub_.push_back(bus_->subscribe<msg::Status>(
      "v2x/status", bus::QoS::reliable(200), [this](const msg::Status& s, const bus::SampleInfo&) {
        for (Proc& p : procs_) {
          if (!p.running() || p.node != s.node_name) continue;
          ++p.status_count;
          p.last_status_at = Steady::now();
          if (!p.ready && role_readiness(p.spec->role) == Readiness::kStatus) mark_ready(p, "v2x/status");
          if (s.stamp_ns == p.last_status_stamp) return;  // a re-sent tick (lock-step)
          p.last_status_stamp = s.stamp_ns;
          for (const auto& l : s.latencies) stages_.add(s.node_name + "\t" + l.stage, l.latency_s);
          return;
        }
      }));
  clock_sub_.push_back(bus_->subscribe<msg::Clock>(
      "v2x/clock", bus::QoS::reliable(200), [this](const msg::Clock& c, const bus::SampleInfo& info) {
        tick_written_ns_.emplace(c.sim_time_ns, info.source_stamp_ns);
        while (tick_written_ns_.size() > 600) tick_written_ns_.erase(tick_written_ns_.begin());
      }));
  plan_sub_.push_back(bus_->subscribe<msg::Plan>(
      "v2x/plan", bus::QoS::reliable(200).in_partition(bus::kAnyPartition), [this](const msg::Plan& plan, const bus::SampleInfo& info) {
        const char* status = plan.status == msg::PlanStatus::kOk         ? "ok"
                             : plan.status == msg::PlanStatus::kFallback ? "fallback"
                                                                         : "failed";
        ++plans_[plan.ego_id][status];
        if (plan.status != msg::PlanStatus::kOk) return;  // a fallback's stamp is its tick's
        // End to end: the first plan over a capture, written (planner's wall clock) minus
        // the world's write of the tick the sensors captured (same host: same clock).
        auto last = last_capture_.find(plan.ego_id);
        if (last != last_capture_.end() && plan.capture_stamp_ns <= last->second) return;
        const auto tick = tick_written_ns_.find(plan.capture_stamp_ns);
        if (tick == tick_written_ns_.end()) return;
        last_capture_[plan.ego_id] = plan.capture_stamp_ns;
        end_to_end_.add(plan.ego_id, static_cast<double>(info.source_stamp_ns - tick->second) * 1e-9);
      }));
}

void Launcher::read_fd(Proc& p, int& fd, std::string& buf, bool is_err) {
  if (fd < 0) return;
  char chunk[8192];
  for (;;) {
    const ssize_t n = ::read(fd, chunk, sizeof chunk);
    if (n > 0) {
      buf.append(chunk, static_cast<std::size_t>(n));
      std::size_t nl;
      while ((nl = buf.find('\n')) != std::string::npos) {
        on_line(p, buf.substr(0, nl), is_err);
        buf.erase(0, nl + 1);
      }
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return;
    // EOF or error: the last partial line, then close.
    if (!buf.empty()) on_line(p, buf, is_err);
    buf.clear();
    ::close(fd);
    fd = -1;
    return;
  }
}

void Launcher::on_line(Proc& p, const std::string& line, bool is_err) {
  (is_err ? std::cerr : std::cout) << "[" << p.spec->name << "] " << line << std::endl;
  if (!is_err || p.node) return;
  if (auto node = parse_ready_line(line)) {
    p.node = *node;
    if (role_readiness(p.spec->role) == Readiness::kReadyLine) mark_ready(p, "its ready line");
  }
}

void Launcher::mark_ready(Proc& p, const std::string& how) {
  p.ready = true;
  const double after = seconds(Steady::now() - p.started);
  p.ready_after_s.push_back(after);
  std::ostringstream o;
  o << std::fixed << std::setprecision(2);
  o << p.spec->name << " ready" << (p.ever_ready ? " again" : "") << " (" << how << " of node " << *p.node
    << ", pid " << p.pid << ") " << after << " s after its start";
  p.ever_ready = true;
  log(o.str());
  if (all_ready()) log("all " + std::to_string(procs_.size()) + " processes ready");
}

void Launcher::pump_output(int timeout_ms) {
  std::vector<pollfd> fds;
  std::vector<std::pair<Proc*, bool>> owner;
  for (Proc& p : procs_) {
    if (p.out_fd >= 0) {
      fds.push_back({p.out_fd, POLLIN, 0});
      owner.emplace_back(&p, false);
    }
    if (p.err_fd >= 0) {
      fds.push_back({p.err_fd, POLLIN, 0});
      owner.emplace_back(&p, true);
    }
  }
  if (fds.empty()) return;
  if (::poll(fds.data(), fds.size(), timeout_ms) <= 0) return;
  for (std::size_t i = 0; i < fds.size(); ++i) {
    if (fds[i].revents == 0) continue;
    Proc& p = *owner[i].first;
    if (owner[i].second) {
      read_fd(p, p.err_fd, p.err_buf, true);
    } else {
      read_fd(p, p.out_fd, p.out_buf, false);
    }
  }
}

void Launcher::drain(Proc& p) {
  // The process ended: what it wrote is in the pipes (unless a grandchild keeps them open).
  read_fd(p, p.out_fd, p.out_buf, false);
  read_fd(p, p.err_fd, p.err_buf, true);
  for (int* fd : {&p.out_fd, &p.err_fd}) {
    if (*fd >= 0) ::close(*fd);
    *fd = -1;
  }
}

void Launcher::reap() {
  for (Proc& p : procs_) {
    if (!p.running()) continue;
    int status = 0;
    const pid_t r = ::waitpid(p.pid, &status, WNOHANG);
    if (r != p.pid) continue;
    on_exit(p, WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status));
  }
}

void Launcher::on_exit(Proc& p, int code) {
  const pid_t pid = p.pid;
  p.pid = -1;
  p.last_exit = code;
  drain(p);
  const auto decision = decide_after_exit(*p.spec, code, p.restarts, stopping_);
  log(p.spec->name + " (pid " + std::to_string(pid) + ") " + describe_exit(code) + ": " +
      (decision.restart ? "restarting in " + format_number(decision.delay_s) + " s (" + decision.reason + ")"
                        : "not restarted (" + decision.reason + ")"));
  p.ready = false;
  if (decision.restart) {
    ++p.restarts;
    p.restart_at = Steady::now() + std::chrono::duration_cast<Steady::duration>(
                                       std::chrono::duration<double>(decision.delay_s));
  } else {
    p.finished = true;
  }
}

std::vector<std::string> Launcher::not_ready() const {
  std::vector<std::string> out;
  for (const Proc& p : procs_) {
    if (!p.ever_ready) out.push_back(p.spec->name);
  }
  return out;
}

void Launcher::stop_all() {
  stopping_ = true;
  for (Proc& p : procs_) {
    p.restart_at.reset();
    if (p.running()) ::kill(p.pid, SIGTERM);
  }
  const auto grace = std::chrono::duration_cast<Steady::duration>(std::chrono::duration<double>(d_.spec.stop_grace_s));
  const auto deadline = Steady::now() + grace;
  auto any_running = [&] {
    return std::any_of(procs_.begin(), procs_.end(), [](const Proc& p) { return p.running(); });
  };
  while (any_running() && Steady::now() < deadline) {
    pump_output(20);
    reap();
  }
  for (Proc& p : procs_) {
    if (!p.running()) continue;
    log(p.spec->name + " (pid " + std::to_string(p.pid) + ") still running " +
        format_number(d_.spec.stop_grace_s) + " s after SIGTERM: SIGKILL");
    ::kill(p.pid, SIGKILL);
    int status = 0;
    ::waitpid(p.pid, &status, 0);
    on_exit(p, WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status));
  }
}

int Launcher::run() {
  cli::StopSignal stop;
  open_monitor();
  for (Proc& p : procs_) start(p, d_);
  bool ready_failed = false;
  std::optional<Steady::time_point> all_ready_at;
  const auto ready_deadline = t0_ + std::chrono::duration_cast<Steady::duration>(
                                        std::chrono::duration<double>(d_.spec.ready_timeout_s));
  while (stop.keep_running()) {
    pump_output(5);
    bus_->spin_once(std::chrono::milliseconds(5));
    reap();
    const auto now = Steady::now();
    for (Proc& p : procs_) {
      if (!p.running() && p.restart_at && now >= *p.restart_at) {
        log("restarting " + p.spec->name + " (restart " + std::to_string(p.restarts) + " of " +
            std::to_string(p.spec->max_restarts) + ")");
        start(p, d_);
      }
    }
    if (!all_ready_at) {
      std::vector<std::string> dead;
      for (const Proc& p : procs_) {
        if (p.finished && !p.ever_ready) dead.push_back(p.spec->name);
      }
      if (!dead.empty() || now >= ready_deadline) {
        std::string names;
        for (const auto& n : dead.empty() ? not_ready() : dead) names += (names.empty() ? "" : ", ") + n;
        log(dead.empty() ? "not ready within ready_timeout_s = " + format_number(d_.spec.ready_timeout_s) +
                               " s: " + names
                         : "ended before it was ready: " + names);
        ready_failed = true;
        break;
      }
      if (all_ready()) all_ready_at = now;
    } else if (d_.spec.duration_s > 0 && seconds(now - *all_ready_at) >= d_.spec.duration_s) {
      log("duration_s = " + format_number(d_.spec.duration_s) + " s reached: stopping");
      break;
    }
    if (std::all_of(procs_.begin(), procs_.end(), [](const Proc& p) { return p.finished; })) {
      log("every process ended");
      break;
    }
  }
  if (stop.signal_received() != 0) {
    log(std::string(stop.signal_received() == SIGINT ? "SIGINT" : "SIGTERM") + ": stopping");
  }
  stop_all();
  return summarize(ready_failed);
}

std::string ms(double s) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(s < 0.01 ? 3 : 1) << s * 1e3;
  return o.str();
}

int Launcher::summarize(bool ready_failed) {
  bool clean = !ready_failed;
  nlohmann::json out;
  out["deployment"] = d_.file.string();
  out["ready"] = !ready_failed;
  std::cout << "\n" << kProgram << ": summary of " << d_.file.string() << "\n";
  std::cout << std::left << std::setw(16) << "process" << std::setw(15) << "role" << std::setw(20) << "last exit"
            << std::setw(10) << "restarts" << std::setw(12) << "ready [s]" << "statuses\n";
  for (const Proc& p : procs_) {
    const int code = p.last_exit.value_or(-1);
    if (code != 0 || !p.ever_ready) clean = false;
    std::string ready;
    for (double r : p.ready_after_s) {
      std::ostringstream o;
      o << std::fixed << std::setprecision(2) << r;
      ready += (ready.empty() ? "" : ",") + o.str();
    }
    std::string role;
    for (const auto& [r, n] : enum_names(Role{})) {
      if (r == p.spec->role) role = n;
    }
    std::cout << std::left << std::setw(16) << p.spec->name << std::setw(15) << role << std::setw(20)
              << (p.last_exit ? describe_exit(code) : "never ran") << std::setw(10) << p.restarts << std::setw(12)
              << (ready.empty() ? "never" : ready) << p.status_count << "\n";
    out["processes"].push_back({{"name", p.spec->name},
                                {"role", role},
                                {"node", p.node.value_or("")},
                                {"exit_code", code},
                                {"exit", p.last_exit ? describe_exit(code) : "never ran"},
                                {"restarts", p.restarts},
                                {"pids", p.pids},
                                {"ready_after_s", p.ready_after_s},
                                {"status_count", p.status_count},
                                {"last_status_after_s",
                                 p.last_status_at ? nlohmann::json(seconds(*p.last_status_at - t0_)) : nlohmann::json()}});
  }
  out["stages"] = nlohmann::json::array();
  if (!stages_.empty()) {
    std::cout << "\nper-stage latency reported on v2x/status, ms\n"
              << std::setw(16) << "node" << std::setw(28) << "stage" << std::setw(8) << "n" << std::setw(10)
              << "p50" << std::setw(10) << "p99" << "max\n";
    for (const auto& [key, s] : stages_.summarize()) {
      const auto tab = key.find('\t');
      const std::string node = key.substr(0, tab), stage = key.substr(tab + 1);
      std::cout << std::setw(16) << node << std::setw(28) << stage << std::setw(8) << s.count << std::setw(10)
                << ms(s.p50_s) << std::setw(10) << ms(s.p99_s) << ms(s.max_s) << "\n";
      out["stages"].push_back({{"node", node}, {"stage", stage}, {"count", s.count}, {"p50_s", s.p50_s},
                               {"p99_s", s.p99_s}, {"max_s", s.max_s}});
    }
  }
  out["end_to_end"] = nlohmann::json::array();
  if (!end_to_end_.empty()) {
    std::cout << "\nend to end, tick written by the world -> first ok plan over that capture written, ms\n"
              << std::setw(16) << "ego" << std::setw(8) << "n" << std::setw(10) << "p50" << std::setw(10) << "p99"
              << "max\n";
    for (const auto& [ego, s] : end_to_end_.summarize()) {
      std::cout << std::setw(16) << ego << std::setw(8) << s.count << std::setw(10) << ms(s.p50_s) << std::setw(10)
                << ms(s.p99_s) << ms(s.max_s) << "\n";
      out["end_to_end"].push_back(
          {{"ego", ego}, {"count", s.count}, {"p50_s", s.p50_s}, {"p99_s", s.p99_s}, {"max_s", s.max_s}});
    }
  }
  out["plans"] = plans_;
  const int exit_code = clean ? 0 : 1;
  out["exit_code"] = exit_code;
  std::cout << std::flush;
  if (!o_.summary_json.empty()) {
    std::ofstream f(o_.summary_json);
    f << out.dump(2) << "\n";
    if (!f) log("cannot write " + o_.summary_json);
  }
  log(clean ? "every process exited cleanly" : "not every process exited cleanly (or not all were ready): exit 1");
  return exit_code;
}

int run_launch(const LaunchOptions& o) {
  Deployment d;
  try {
    d = load_deployment(o.file);
    for (const auto& p : d.spec.processes) {
      if (!p.net_namespace.empty() && ::geteuid() != 0) {
        throw config::ConfigError(o.file + ": " + p.name + ".namespace = " + p.net_namespace +
                                  ": running in a network namespace (ip netns exec) needs root");
      }
    }
  } catch (const config::ConfigError& e) {
    std::cerr << kProgram << ": " << e.what() << std::endl;
    return cli::kExitBadConfig;
  }
  Launcher launcher(d, o);
  if (o.dry_run) {
    for (const auto& p : d.spec.processes) {
      std::string cmd;
      for (const auto& a : process_argv(d, p, find_executable(p.role, o.bin_dir))) cmd += (cmd.empty() ? "" : " ") + a;
      std::cout << p.name << ": " << cmd << "\n";
    }
    return 0;
  }
  return launcher.run();
}

}  // namespace

void add_launch_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<LaunchOptions>();
  auto* c = app.add_subcommand("launch", "start the processes of a deployment file, wait until ready, supervise, stop");
  c->add_option("deployment", o->file, "deployment YAML (docs/deployment.md)")->required()->check(CLI::ExistingFile);
  c->add_option("--bin-dir", o->bin_dir,
                "folder of the role executables (default: $COOPERRISK_BIN_DIR, then next to cooperrisk, "
                "then cooperrisk's build tree)")
      ->envname("COOPERRISK_BIN_DIR");
  c->add_option("--summary-json", o->summary_json, "also write the summary as JSON to this file");
  c->add_flag("--dry-run", o->dry_run, "check the file, print every process's command line, start nothing");
  c->callback([o, &exit_code] { exit_code = run_launch(*o); });
}

}  // namespace cooperrisk::tools
