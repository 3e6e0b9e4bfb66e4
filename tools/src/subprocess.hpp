#pragma once
// A child process with RAII: spawned with posix_spawn, its stdout optionally
// captured, terminated (SIGTERM, then SIGKILL) when the object dies.

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace cooperrisk::tools {

class Subprocess {
 public:
  struct Options {
    std::vector<std::string> extra_env;  ///< "NAME=value", added to the parent's environment
    bool capture_stdout = false;         ///< else stdout is inherited
    bool discard_output = false;         ///< stdout and stderr to /dev/null
  };

  /// Starts `argv[0]` (searched in PATH) with `argv`. Throws std::runtime_error.
  Subprocess(const std::vector<std::string>& argv, const Options& options);
  ~Subprocess();
  Subprocess(const Subprocess&) = delete;
  Subprocess& operator=(const Subprocess&) = delete;

  /// Waits up to `timeout` for the exit; returns the exit code (128 + signal when
  /// killed), or nullopt if still running.
  std::optional<int> wait_for(std::chrono::milliseconds timeout);
  /// SIGTERM, then SIGKILL after `grace`; returns the exit code.
  int terminate(std::chrono::milliseconds grace = std::chrono::milliseconds(2000));
  /// Reads the captured stdout until EOF (call after the process exited).
  std::string read_all_stdout();
  [[nodiscard]] pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  int stdout_fd_ = -1;
  std::optional<int> exit_code_;
};

/// Path of the running executable (/proc/self/exe), to re-run it as a helper.
std::string self_executable();

}  // namespace cooperrisk::tools
