#pragma once
// Shared set-up of the bus tests: loopback-only DDS settings, a domain and topic
// names unique to the test process, and condition waits with deadlines.

#include <unistd.h>

#include <cctype>
#include <chrono>
#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "cooperrisk/bus/bus.hpp"
#include "cooperrisk/bus/dds_config.hpp"

namespace cooperrisk::test {

/// Loopback only (tests never send traffic off the host), no multicast, one
/// domain per test process so parallel ctest runs do not see each other.
inline bus::DdsConfig loopback_dds_config() {
  return bus::loopback_dds_config(1 + static_cast<std::uint32_t>(::getpid()) % 200);
}

/// "test/<pid>/<suite>.<test>/<suffix>": unique per test and process.
inline std::string unique_topic(const std::string& suffix) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string(info->test_suite_name()) + "." + info->name();
  for (auto& ch : name) {
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';  // portable topic names
  }
  return "test/" + std::to_string(::getpid()) + "/" + name + "/" + suffix;
}

/// Spins every bus in `buses` until `done()` or the deadline; returns done().
inline bool spin_until(std::initializer_list<bus::Bus*> buses, const std::function<bool()>& done,
                       std::chrono::milliseconds deadline = std::chrono::seconds(15)) {
  const auto end = std::chrono::steady_clock::now() + deadline;
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    for (auto* b : buses) b->spin_once(std::chrono::milliseconds(5));
  }
  return true;
}

}  // namespace cooperrisk::test
