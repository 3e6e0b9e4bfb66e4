#include "cooperrisk/core/logging.hpp"

#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <memory>
#include <regex>
#include <sstream>
#include <string>

namespace cooperrisk::logging {
namespace {

struct Captured {
  std::ostringstream stream;
  std::shared_ptr<spdlog::logger> logger;
};

std::unique_ptr<Captured> capture(const std::string& name, const LogOptions& options = {}) {
  auto out = std::make_unique<Captured>();
  out->logger =
      make_logger(name, options, {std::make_shared<spdlog::sinks::ostream_sink_mt>(out->stream)});
  return out;
}

TEST(LoggingTest, DefaultPatternHasTimeLevelAndName) {
  auto log = capture("fusion");
  log->logger->info("{} agents connected", 4);
  const std::string line = log->stream.str();
  EXPECT_TRUE(std::regex_match(
      line,
      std::regex(
          R"(\[\d{4}-\d\d-\d\d \d\d:\d\d:\d\d\.\d{3}\] \[info\] \[fusion\] 4 agents connected\n)")))
      << line;
}

TEST(LoggingTest, LevelFilters) {
  auto log = capture("risk", LogOptions{.level = LogLevel::kWarn});
  log->logger->info("dropped");
  log->logger->warn("kept");
  log->logger->error("kept too");
  const std::string text = log->stream.str();
  EXPECT_EQ(text.find("dropped"), std::string::npos);
  EXPECT_NE(text.find("[warning] [risk] kept"), std::string::npos) << text;
  EXPECT_NE(text.find("[error] [risk] kept too"), std::string::npos) << text;
  EXPECT_EQ(log->logger->level(), spdlog::level::warn);
}

TEST(LoggingTest, CustomPattern) {
  auto log = capture("planner", LogOptions{.level = LogLevel::kTrace, .pattern = "%l|%n|%v"});
  log->logger->trace("x={}", 1.5);
  EXPECT_EQ(log->stream.str(), "trace|planner|x=1.5\n");
}

TEST(LoggingTest, LoggersAreNotGlobal) {
  const auto default_name = spdlog::default_logger()->name();
  auto a = make_logger("agent", LogOptions{.color = false});
  auto b = make_logger("agent", LogOptions{.level = LogLevel::kOff});  // same name is fine
  EXPECT_EQ(spdlog::get("agent"), nullptr);
  EXPECT_EQ(spdlog::default_logger()->name(), default_name);
  EXPECT_NE(a, b);
  EXPECT_EQ(a->level(), spdlog::level::info);
  EXPECT_EQ(b->level(), spdlog::level::off);
  EXPECT_EQ(a->sinks().size(), 1U);
  EXPECT_EQ(a->name(), "agent");
}

TEST(LoggingTest, NullLoggerDropsEverything) {
  auto log = null_logger();
  EXPECT_TRUE(log->sinks().empty());
  EXPECT_FALSE(log->should_log(spdlog::level::critical));
  log->critical("not formatted {}", 1);  // no sink, no crash
  EXPECT_EQ(spdlog::get("null"), nullptr);
  EXPECT_EQ(null_logger("node")->name(), "node");
}

TEST(LoggingTest, ParsesLevelNames) {
  EXPECT_EQ(parse_log_level("trace"), LogLevel::kTrace);
  EXPECT_EQ(parse_log_level("debug"), LogLevel::kDebug);
  EXPECT_EQ(parse_log_level("info"), LogLevel::kInfo);
  EXPECT_EQ(parse_log_level("warn"), LogLevel::kWarn);
  EXPECT_EQ(parse_log_level("error"), LogLevel::kError);
  EXPECT_EQ(parse_log_level("critical"), LogLevel::kCritical);
  EXPECT_EQ(parse_log_level("off"), LogLevel::kOff);
}

TEST(LoggingTest, RejectsOtherLevelNames) {
  for (const char* bad : {"verbose", "INFO", "warning", ""}) {
    try {
      (void)parse_log_level(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const config::ConfigError& e) {
      EXPECT_EQ(std::string(e.what()),
                "unknown log level '" + std::string(bad) +
                    "', expected one of: trace, debug, info, warn, error, critical, off");
    }
  }
}

}  // namespace
}  // namespace cooperrisk::logging
