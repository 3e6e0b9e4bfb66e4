#pragma once
// Loggers for nodes. A node receives its std::shared_ptr<spdlog::logger> from
// main() (or a test), never looks one up: make_logger() does not register the
// logger in spdlog's global registry and never touches spdlog's default logger, so
// several nodes in one process (node tests) keep separate names and levels.
// Algorithm libraries do not log; they return statistics.
//
// This is the only core header that includes spdlog; include it from node and app
// code, not from algorithm headers.

#include <spdlog/logger.h>

#include <array>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cooperrisk/core/config_error.hpp"

namespace cooperrisk::logging {

/// Severity threshold; messages below it are dropped before formatting.
enum class LogLevel { kTrace, kDebug, kInfo, kWarn, kError, kCritical, kOff };

/// Names of LogLevel, as written in YAML and on the command line (also makes
/// LogLevel usable as a config field, see cooperrisk/core/config.hpp).
constexpr auto enum_names(LogLevel /*unused*/) {
  using P = std::pair<LogLevel, std::string_view>;
  return std::array{P{LogLevel::kTrace, "trace"}, P{LogLevel::kDebug, "debug"},
                    P{LogLevel::kInfo, "info"},   P{LogLevel::kWarn, "warn"},
                    P{LogLevel::kError, "error"}, P{LogLevel::kCritical, "critical"},
                    P{LogLevel::kOff, "off"}};
}

/// "trace", "debug", "info", "warn", "error", "critical" or "off" (exactly); throws
/// config::ConfigError listing these for anything else. For a --log-level option.
[[nodiscard]] LogLevel parse_log_level(std::string_view name);

/// Time with milliseconds, level (colored on a terminal), logger name, message:
///   [2024-05-01 12:00:00.123] [info] [fusion] 4 agents connected
inline constexpr std::string_view kDefaultLogPattern = "[%Y-%m-%d %H:%M:%S.%e] [%^%l%$] [%n] %v";

/// How a node logs; a config struct, so it can sit in a node's config as `log:`.
struct LogOptions {
  LogLevel level = LogLevel::kInfo;
  /// Color the level when stderr is a terminal (never when it is a file or pipe).
  bool color = true;
  /// spdlog pattern syntax (https://github.com/gabime/spdlog/wiki/3.-Custom-formatting).
  std::string pattern{kDefaultLogPattern};

  template <class V>
  void visit_config(V& v) {
    v("level", level, "least severe level that is logged");
    v("color", color, "color the level on a terminal");
    v("pattern", pattern, "spdlog pattern: time, level, logger name, message");
  }
};

/// A logger named `name` (the node name, shown by %n) writing to stderr.
/// Thread-safe: may be shared by the node's threads. Loggers to stderr share
/// spdlog's console lock, so lines of different nodes do not interleave.
[[nodiscard]] std::shared_ptr<spdlog::logger> make_logger(std::string name,
                                                          const LogOptions& options = {});

/// The same, writing to the given sinks instead of stderr (a file, a test's
/// ostream sink). options.color is ignored; the sinks decide.
[[nodiscard]] std::shared_ptr<spdlog::logger> make_logger(std::string name,
                                                          const LogOptions& options,
                                                          std::vector<spdlog::sink_ptr> sinks);

/// A logger that drops everything without formatting it; for tests and for
/// components built without a logger.
[[nodiscard]] std::shared_ptr<spdlog::logger> null_logger(std::string name = "null");

}  // namespace cooperrisk::logging
