// cooperrisk/cli/node_process.hpp: the shared options of the role executables, the DDS
// profile precedence (file, then --loopback, then --domain), config-relative paths,
// signal handling and the exit codes of run_guarded.
#include "cooperrisk/cli/node_process.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "cooperrisk/core/config_error.hpp"

namespace cooperrisk::cli {
namespace {

std::filesystem::path write_temp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("node_process_test_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(path) << text;
  return path;
}

NodeOptions parse(std::vector<std::string> args) {
  CLI::App app;
  NodeOptions o;
  add_node_options(app, o, "test config", false);
  std::reverse(args.begin(), args.end());
  app.parse(args);
  return o;
}

TEST(NodeOptions, DefaultsRunUntilASignalOnCyclone) {
  const NodeOptions o = parse({});
  EXPECT_EQ(o.bus_name, "cyclone");
  EXPECT_EQ(o.timeout_s, 0.0);
  EXPECT_FALSE(o.check_config);
  EXPECT_EQ(bus_kind(o), bus::BusKind::kCyclone);
  EXPECT_EQ(load_dds_config(o).domain_id, bus::DdsConfig{}.domain_id);
}

TEST(NodeOptions, BusKindsAndUnknownBusRejectedByTheParser) {
  EXPECT_EQ(bus_kind(parse({"--bus", "inproc"})), bus::BusKind::kInProcess);
  EXPECT_EQ(bus_kind(parse({"--bus", "fastdds"})), bus::BusKind::kFastDds);
  EXPECT_THROW(parse({"--bus", "zenoh"}), CLI::ValidationError);
}

TEST(NodeOptions, ProfileThenLoopbackThenDomain) {
  const auto profile = write_temp("profile.yaml",
                                  "domain_id: 17\nnetwork_interface: eth0\nmulticast: true\n"
                                  "peers: [10.0.0.2]\nshared_memory: false\n"
                                  "socket_buffer_bytes: 1048576\n");
  const bus::DdsConfig plain = load_dds_config(parse({"--dds", profile.string()}));
  EXPECT_EQ(plain.domain_id, 17U);
  EXPECT_EQ(plain.network_interface, "eth0");
  EXPECT_FALSE(plain.shared_memory);

  const bus::DdsConfig loop =
      load_dds_config(parse({"--dds", profile.string(), "--loopback", "--domain", "5"}));
  EXPECT_EQ(loop.domain_id, 5U);
  EXPECT_EQ(loop.network_interface, "127.0.0.1");
  EXPECT_FALSE(loop.multicast);
  EXPECT_EQ(loop.peers, std::vector<std::string>{"127.0.0.1"});
  // What --loopback does not touch stays the profile's.
  EXPECT_FALSE(loop.shared_memory);
  EXPECT_EQ(loop.socket_buffer_bytes, 1048576U);
  std::filesystem::remove(profile);
}

TEST(NodeOptions, ProfileWithUnknownKeyNamesFileAndKey) {
  const auto profile = write_temp("bad.yaml", "domain_id: 1\nmulticats: false\n");
  try {
    (void)load_dds_config(parse({"--dds", profile.string()}));
    FAIL() << "expected a ConfigError";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(profile.filename().string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("multicats"), std::string::npos) << e.what();
  }
  std::filesystem::remove(profile);
}

TEST(PathBeside, RelativeToTheConfigFolder) {
  EXPECT_EQ(path_beside("deploy/x/a.yaml", "../s.yaml"), "deploy/x/../s.yaml");
  EXPECT_EQ(path_beside("deploy/x/a.yaml", "/abs/s.yaml"), "/abs/s.yaml");
  EXPECT_EQ(path_beside("deploy/x/a.yaml", ""), "");
  EXPECT_EQ(path_beside("", "s.yaml"), "s.yaml");
}

TEST(StopSignal, SigtermAndSigintEndKeepRunningInsteadOfTheProcess) {
  for (const int sig : {SIGTERM, SIGINT}) {
    StopSignal stop;
    EXPECT_TRUE(stop.keep_running());
    ASSERT_EQ(std::raise(sig), 0);
    EXPECT_FALSE(stop.keep_running());
    EXPECT_EQ(stop.signal_received(), sig);
  }
  // After the guard, a new one starts clean; two at a time are refused.
  StopSignal again;
  EXPECT_TRUE(again.keep_running());
  EXPECT_THROW(StopSignal second, std::logic_error);
}

TEST(StopSignal, TimeoutEndsKeepRunning) {
  StopSignal stop(1e-6);
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (stop.keep_running() && std::chrono::steady_clock::now() < end) {
  }
  EXPECT_FALSE(stop.keep_running());
  EXPECT_EQ(stop.signal_received(), 0);
}

TEST(RunGuarded, ExitCodesOfTheContract) {
  EXPECT_EQ(run_guarded("t", [] { return kExitOk; }), 0);
  EXPECT_EQ(run_guarded("t", []() -> int { throw config::ConfigError("f.yaml:1:1: k: bad"); }), 2);
  EXPECT_EQ(run_guarded("t", []() -> int { throw std::invalid_argument("f.yaml: k: bad"); }), 2);
  EXPECT_EQ(run_guarded("t", []() -> int { throw std::runtime_error("no participant"); }), 1);
}

TEST(NamingSource, PrefixesInvalidArgumentWithTheFile) {
  try {
    naming_source("cav1.yaml", []() -> int { throw std::invalid_argument("lidar.range_m: bad"); });
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "cav1.yaml: lidar.range_m: bad");
  }
  EXPECT_EQ(naming_source("x", [] { return 3; }), 3);
}

}  // namespace
}  // namespace cooperrisk::cli
