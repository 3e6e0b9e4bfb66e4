#pragma once
// A one-line progress bar on stderr for the long sub-commands, drawn only when stderr is a
// terminal (logs and pipes stay clean).
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>

namespace cooperrisk::tools {

class ProgressBar {
 public:
  explicit ProgressBar(std::size_t jobs) : jobs_(jobs), enabled_(::isatty(STDERR_FILENO) != 0) {}
  void show(std::size_t job, const std::string& label, const char* phase, double fraction) {
    if (!enabled_) return;
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(std::lround(fraction * kWidth));
    std::fprintf(stderr, "\r[%zu/%zu] %-28.28s %-9s [%s%s] %3d%%", job + 1, jobs_, label.c_str(),
                 phase, std::string(static_cast<std::size_t>(filled), '#').c_str(),
                 std::string(static_cast<std::size_t>(kWidth - filled), '.').c_str(),
                 static_cast<int>(std::lround(fraction * 100.0)));
  }
  void finish() {
    if (enabled_) std::fprintf(stderr, "\r%*s\r", 90, "");
  }

 private:
  std::size_t jobs_;
  bool enabled_;
};

}  // namespace cooperrisk::tools
