// The deployment file of `cooperrisk launch` (tools/src/deployment.hpp): strict parsing,
// paths relative to the file, the role table, command lines, ready lines and the restart
// policy.

#include "deployment.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "cooperrisk/core/config_error.hpp"

namespace cooperrisk::tools {
namespace {

namespace fs = std::filesystem;

class DeploymentFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("cooperrisk_deployment_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_ / "configs");
    fs::create_directories(dir_ / "dds");
    std::ofstream(dir_ / "configs" / "cav1.yaml") << "agent_id: cav1\n";
    std::ofstream(dir_ / "configs" / "rec.yaml") << "output: x.db\n";
    std::ofstream(dir_ / "dds" / "p.yaml") << "domain_id: 3\n";
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& yaml) {
    const fs::path f = dir_ / "deployment.yaml";
    std::ofstream(f) << yaml;
    return f;
  }
  std::string error_of(const std::string& yaml) {
    try {
      (void)load_deployment(write(yaml));
    } catch (const config::ConfigError& e) {
      return e.what();
    }
    return "";
  }

  fs::path dir_;
};

TEST_F(DeploymentFileTest, LoadsWithDefaultsAndResolvesPathsAgainstTheFile) {
  const auto d = load_deployment(write(
      "domain: 42\nloopback: true\ndds: dds/p.yaml\nduration_s: 10\nprocesses:\n"
      "  - {name: cav1, role: agent, config: configs/cav1.yaml, bus: fastdds, restart: on-failure,"
      " max_restarts: 2, args: [--timeout, '5']}\n"
      "  - {name: rec, role: recorder, config: configs/rec.yaml}\n"));
  ASSERT_EQ(d.spec.processes.size(), 2U);
  const auto& cav = d.spec.processes[0];
  EXPECT_EQ(cav.config, (dir_ / "configs" / "cav1.yaml").string());
  EXPECT_EQ(cav.dds, (dir_ / "dds" / "p.yaml").string());  // the deployment's default
  EXPECT_EQ(cav.bus, bus::BusKind::kFastDds);
  EXPECT_EQ(cav.restart, RestartPolicy::kOnFailure);
  EXPECT_EQ(cav.max_restarts, 2U);
  const auto& rec = d.spec.processes[1];
  EXPECT_EQ(rec.bus, bus::BusKind::kCyclone);  // ProcessSpec's default
  EXPECT_EQ(rec.restart, RestartPolicy::kNever);
  EXPECT_EQ(d.spec.ready_timeout_s, DeploymentFile{}.ready_timeout_s);
  EXPECT_EQ(*d.spec.domain, 42U);

  EXPECT_EQ(process_argv(d, cav, "/bin/cooperrisk-agent"),
            (std::vector<std::string>{"/bin/cooperrisk-agent", "--config", cav.config, "--bus", "fastdds", "--dds",
                                      cav.dds, "--domain", "42", "--loopback", "--timeout", "5"}));
}

TEST_F(DeploymentFileTest, AbsolutePathsStayAndNoDomainMeansNoFlag) {
  const auto abs = (dir_ / "configs" / "cav1.yaml").string();
  const auto d = load_deployment(write("processes:\n  - {name: a, role: agent, config: " + abs + "}\n"));
  EXPECT_EQ(d.spec.processes[0].config, abs);
  EXPECT_EQ(process_argv(d, d.spec.processes[0], "agent"),
            (std::vector<std::string>{"agent", "--config", abs, "--bus", "cyclone"}));
}

TEST_F(DeploymentFileTest, NamespaceRunsThroughIpNetnsExec) {
  const auto d = load_deployment(
      write("processes:\n  - {name: a, role: agent, config: configs/cav1.yaml, namespace: cr_a}\n"));
  const auto argv = process_argv(d, d.spec.processes[0], "agent");
  ASSERT_GE(argv.size(), 5U);
  EXPECT_EQ(std::vector<std::string>(argv.begin(), argv.begin() + 5),
            (std::vector<std::string>{"ip", "netns", "exec", "cr_a", "agent"}));
}

TEST_F(DeploymentFileTest, StrictErrorsNameFileAndField) {
  const std::string ok = "  - {name: a, role: agent, config: configs/cav1.yaml}\n";
  EXPECT_NE(error_of("processes:\n  - {name: a, role: agent, config: configs/cav1.yaml, restrat: never}\n")
                .find("did you mean 'restart'"),
            std::string::npos);
  EXPECT_NE(error_of("processes:\n  - {name: a, role: fusion, config: configs/cav1.yaml}\n").find("fusion_server"),
            std::string::npos);
  EXPECT_NE(error_of("processes:\n  - {name: a, role: agent, config: configs/cav1.yaml, restart: always}\n")
                .find("on-failure"),
            std::string::npos);
  EXPECT_NE(error_of("processes:\n  - {role: agent, config: configs/cav1.yaml}\n").find("name"), std::string::npos);
  EXPECT_NE(error_of("processes:\n" + ok + ok).find("processes[1].name = a: used twice"), std::string::npos);
  EXPECT_NE(error_of("processes:\n  - {name: a, role: agent, config: configs/cav1.yaml, bus: inproc}\n")
                .find("processes[0].bus = inproc, expected fastdds or cyclone"),
            std::string::npos);
  const auto missing = error_of("processes:\n  - {name: a, role: agent, config: configs/nope.yaml}\n");
  EXPECT_NE(missing.find("deployment.yaml: processes[0].config = "), std::string::npos) << missing;
  EXPECT_NE(missing.find("nope.yaml: no such file"), std::string::npos) << missing;
  EXPECT_NE(error_of("dds: dds/none.yaml\nprocesses:\n" + ok).find("dds = "), std::string::npos);
  EXPECT_NE(error_of("ready_timeout_s: 0\nprocesses:\n" + ok).find("ready_timeout_s = 0, expected > 0"),
            std::string::npos);
  EXPECT_NE(error_of("duration_s: -1\nprocesses:\n" + ok).find("duration_s = -1"), std::string::npos);
  EXPECT_NE(error_of("processes: []\n").find("expected at least one process"), std::string::npos);
  EXPECT_NE(error_of("processes:\n  - {name: 'a b', role: agent, config: configs/cav1.yaml}\n")
                .find("processes[0].name = 'a b'"),
            std::string::npos);
  EXPECT_NE(error_of("domain: '3'\nprocesses:\n" + ok).find("domain"), std::string::npos);
  EXPECT_NE(error_of("processes:\n  - {name: a, role: agent, config: configs/cav1.yaml, max_restarts: 5000}\n")
                .find("max_restarts = 5000, expected in [0, 1000]"),
            std::string::npos);
  EXPECT_EQ(error_of("processes:\n" + ok), "");
}

TEST(DeploymentRoles, TableOfExecutablesAndReadiness) {
  EXPECT_EQ(role_executable(Role::kAgent), "cooperrisk-agent");
  EXPECT_EQ(role_executable(Role::kFusionServer), "cooperrisk-fusion");
  EXPECT_EQ(role_executable(Role::kRiskService), "cooperrisk-risk");
  EXPECT_EQ(role_executable(Role::kPlanner), "cooperrisk-planner");
  EXPECT_EQ(role_executable(Role::kWorld), "cooperrisk-world");
  EXPECT_EQ(role_executable(Role::kRecorder), "cooperrisk-recorder");
  EXPECT_EQ(role_readiness(Role::kRecorder), Readiness::kReadyLine);
  EXPECT_EQ(role_readiness(Role::kPlanner), Readiness::kStatus);
  const auto c = executable_candidates(Role::kRiskService, "/b/tools/cooperrisk", "/opt/bin");
  EXPECT_EQ(c, (std::vector<fs::path>{"/opt/bin/cooperrisk-risk", "/b/tools/cooperrisk-risk",
                                      "/b/risk_service/node/cooperrisk-risk"}));
  EXPECT_EQ(executable_candidates(Role::kWorld, "/usr/bin/cooperrisk", "").front(), fs::path("/usr/bin/cooperrisk-world"));
}

TEST(DeploymentReadyLine, ParsesTheContractsLine) {
  EXPECT_EQ(parse_ready_line("cooperrisk-agent: ready: rsu1 on fastdds, domain 17"), "rsu1");
  EXPECT_EQ(parse_ready_line("cooperrisk-planner: ready: planner_cav1 on cyclone, domain 0"), "planner_cav1");
  EXPECT_FALSE(parse_ready_line("cooperrisk-agent: rsu1.yaml: ok"));
  EXPECT_FALSE(parse_ready_line("ready: rsu1 on fastdds, domain 17"));
  EXPECT_FALSE(parse_ready_line("cooperrisk-agent: ready: rsu1 on fastdds, domain x"));
}

TEST(DeploymentRestartPolicy, Decisions) {
  ProcessSpec never;
  ProcessSpec retry;
  retry.restart = RestartPolicy::kOnFailure;
  retry.max_restarts = 2;
  retry.restart_delay_s = 1.5;
  EXPECT_FALSE(decide_after_exit(never, 137, 0, false).restart);
  EXPECT_FALSE(decide_after_exit(retry, 0, 0, false).restart);   // ended cleanly
  EXPECT_FALSE(decide_after_exit(retry, 2, 0, false).restart);   // bad config: fails again
  EXPECT_FALSE(decide_after_exit(retry, 137, 0, true).restart);  // stopping
  const auto first = decide_after_exit(retry, 137, 0, false);
  EXPECT_TRUE(first.restart);
  EXPECT_EQ(first.delay_s, 1.5);
  EXPECT_EQ(first.reason, "restart: on-failure, restart 1 of 2");
  EXPECT_TRUE(decide_after_exit(retry, 1, 1, false).restart);
  const auto used_up = decide_after_exit(retry, 1, 2, false);
  EXPECT_FALSE(used_up.restart);
  EXPECT_EQ(used_up.reason, "max_restarts (2) used up");
  EXPECT_EQ(describe_exit(137), "killed by SIGKILL");
  EXPECT_EQ(describe_exit(143), "killed by SIGTERM");
  EXPECT_EQ(describe_exit(1), "exit 1");
}

TEST(DeploymentLatency, NearestRankPercentiles) {
  std::vector<double> v;
  for (int i = 100; i >= 1; --i) v.push_back(i * 0.001);
  EXPECT_DOUBLE_EQ(percentile(v, 0.5), 0.050);
  EXPECT_DOUBLE_EQ(percentile(v, 0.99), 0.099);
  EXPECT_DOUBLE_EQ(percentile(v, 1.0), 0.100);
  EXPECT_DOUBLE_EQ(percentile({}, 0.5), 0.0);
  EXPECT_DOUBLE_EQ(percentile({7.0}, 0.99), 7.0);
  LatencySamples s;
  s.add("a", 0.2);
  s.add("a", 0.1);
  s.add("b", 1.0);
  const auto sum = s.summarize();
  EXPECT_EQ(sum.at("a").count, 2U);
  EXPECT_DOUBLE_EQ(sum.at("a").p50_s, 0.1);
  EXPECT_DOUBLE_EQ(sum.at("a").max_s, 0.2);
  EXPECT_DOUBLE_EQ(sum.at("b").p99_s, 1.0);
}

}  // namespace
}  // namespace cooperrisk::tools
