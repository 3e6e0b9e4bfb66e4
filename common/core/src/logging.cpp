#include "cooperrisk/core/logging.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

#include <algorithm>
#include <string>
#include <utility>

namespace cooperrisk::logging {
namespace {

spdlog::level::level_enum to_spdlog(LogLevel level) {
  switch (level) {
    case LogLevel::kTrace:
      return spdlog::level::trace;
    case LogLevel::kDebug:
      return spdlog::level::debug;
    case LogLevel::kInfo:
      return spdlog::level::info;
    case LogLevel::kWarn:
      return spdlog::level::warn;
    case LogLevel::kError:
      return spdlog::level::err;
    case LogLevel::kCritical:
      return spdlog::level::critical;
    case LogLevel::kOff:
      return spdlog::level::off;
  }
  return spdlog::level::info;
}

}  // namespace

LogLevel parse_log_level(std::string_view name) {
  std::string known;
  for (const auto& [level, level_name] : enum_names(LogLevel{})) {
    if (level_name == name) {
      return level;
    }
    known += known.empty() ? "" : ", ";
    known += level_name;
  }
  throw config::ConfigError("unknown log level '" + std::string(name) +
                            "', expected one of: " + known);
}

std::shared_ptr<spdlog::logger> make_logger(std::string name, const LogOptions& options,
                                            std::vector<spdlog::sink_ptr> sinks) {
  // Constructed directly, not through spdlog's factories: those register the
  // logger globally, and a second node with the same name would throw.
  auto logger = std::make_shared<spdlog::logger>(std::move(name), sinks.begin(), sinks.end());
  logger->set_pattern(options.pattern);
  logger->set_level(to_spdlog(options.level));
  logger->flush_on(spdlog::level::warn);
  return logger;
}

std::shared_ptr<spdlog::logger> make_logger(std::string name, const LogOptions& options) {
  auto sink = std::make_shared<spdlog::sinks::stderr_color_sink_mt>(
      options.color ? spdlog::color_mode::automatic : spdlog::color_mode::never);
  return make_logger(std::move(name), options, {std::move(sink)});
}

std::shared_ptr<spdlog::logger> null_logger(std::string name) {
  auto logger = std::make_shared<spdlog::logger>(std::move(name));  // no sinks
  logger->set_level(spdlog::level::off);
  return logger;
}

}  // namespace cooperrisk::logging
