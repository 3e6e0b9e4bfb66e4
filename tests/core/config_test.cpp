#include "cooperrisk/core/config.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cooperrisk/core/logging.hpp"

namespace cooperrisk::config {
namespace {

// ---- Test config structs -------------------------------------------------------

enum class Mode { kFast, kExact, kOff };
constexpr auto enum_names(Mode /*unused*/) {
  using P = std::pair<Mode, std::string_view>;
  return std::array{P{Mode::kFast, "fast"}, P{Mode::kExact, "exact"}, P{Mode::kOff, "off"}};
}

struct LinkConfig {
  double latency_mean_s = 0.05;
  float loss_rate = 0.1F;
  std::uint32_t max_queue = 64;
  template <class V>
  void visit_config(V& v) {
    v("latency_mean_s", latency_mean_s, "mean one-way latency");
    v("loss_rate", loss_rate, "probability of losing a message");
    v("max_queue", max_queue, "messages queued per link\nbefore dropping");
  }
  bool operator==(const LinkConfig&) const = default;
};

struct ProcessConfig {
  std::string role;
  std::string host = "localhost";
  std::vector<std::string> args;
  template <class V>
  void visit_config(V& v) {
    v.required("role", role, "what the process runs");
    v("host", host, "where it runs");
    v("args", args, "extra command-line arguments");
  }
  bool operator==(const ProcessConfig&) const = default;
};

struct TestConfig {
  std::uint32_t domain_id = 0;
  std::string agent_id;
  bool multicast = true;
  std::int8_t small = -3;
  std::int64_t big = -1234567890123;
  std::uint64_t huge = std::numeric_limits<std::uint64_t>::max();
  std::uint16_t port = 7400;
  std::vector<std::string> peers;
  std::vector<double> weights = {0.5, 0.25};
  std::optional<double> timeout_s;
  std::optional<std::int32_t> seed = 42;
  Mode mode = Mode::kFast;
  std::vector<Mode> fallback_modes = {Mode::kExact};
  std::string name = "agent: \"one\"";
  LinkConfig link;
  std::vector<ProcessConfig> processes;
  template <class V>
  void visit_config(V& v) {
    v("domain_id", domain_id, "DDS domain id (0-232)");
    v.required("agent_id", agent_id, "id of this agent");
    v("multicast", multicast, "multicast discovery");
    v("small", small, "an int8");
    v("big", big, "an int64");
    v("huge", huge, "a uint64");
    v("port", port, "a uint16");
    v("peers", peers, "unicast peers");
    v("weights", weights, "fusion weights");
    v("timeout_s", timeout_s, "give up after; null = never");
    v("seed", seed, "random seed; null = from the clock");
    v("mode", mode, "perception mode");
    v("fallback_modes", fallback_modes, "modes to try next");
    v("name", name, "display name");
    v("link", link, "V2X link model");
    v("processes", processes, "processes of the deployment");
  }
  bool operator==(const TestConfig&) const = default;
};

struct Inner {
  std::string id;
  int count = 1;
  template <class V>
  void visit_config(V& v) {
    v.required("id", id, "inner id");
    v("count", count, "how many");
  }
};
struct Outer {
  Inner inner;
  template <class V>
  void visit_config(V& v) {
    v("inner", inner, "a section with a required key");
  }
};

struct WithOptionalSection {
  std::optional<LinkConfig> backup_link;
  std::vector<std::optional<double>> gains = {1.0, std::nullopt};
  std::vector<bool> flags = {true, false};
  template <class V>
  void visit_config(V& v) {
    v("backup_link", backup_link, "second link; null = none");
    v("gains", gains, "per-channel gain; null = channel off");
    v("flags", flags, "per-channel flags");
  }
  bool operator==(const WithOptionalSection&) const = default;
};

struct Empty {
  template <class V>
  void visit_config(V& /*v*/) {}
  bool operator==(const Empty&) const = default;
};

static_assert(ConfigStruct<TestConfig>);
static_assert(ConfigStruct<logging::LogOptions>);
static_assert(!ConfigStruct<std::string>);
static_assert(!ConfigStruct<std::vector<int>>);
static_assert(NamedEnum<Mode>);
static_assert(NamedEnum<logging::LogLevel>);
static_assert(!NamedEnum<std::byte>);

// ---- Helpers -------------------------------------------------------------------

TestConfig with_agent(std::string agent_id = "a1") {
  TestConfig config;
  config.agent_id = std::move(agent_id);
  return config;
}

// The message of the ConfigError thrown by `load`, or a failure when none is thrown.
std::string error_of(const std::function<void()>& load) {
  try {
    load();
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError thrown";
  return {};
}

template <class T = TestConfig>
std::string load_error(std::string_view yaml) {
  return error_of([&] { (void)load_string<T>(yaml, "test.yaml"); });
}

::testing::AssertionResult contains(const std::string& text, std::string_view part) {
  if (text.find(part) != std::string::npos) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "'" << text << "' does not contain '" << part << "'";
}

class TempDir {
 public:
  TempDir() {
    path_ = std::filesystem::temp_directory_path() /
            ("cooperrisk_config_test_" +
             std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] std::filesystem::path write(const std::string& name, std::string_view text) const {
    auto file = path_ / name;
    std::ofstream(file) << text;
    return file;
  }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// ---- Loading -------------------------------------------------------------------

TEST(ConfigLoadTest, AbsentKeysKeepTheDefaults) {
  EXPECT_EQ(load_string<TestConfig>("agent_id: a1\n", "test.yaml"), with_agent());
}

TEST(ConfigLoadTest, ReadsEveryFieldType) {
  const auto config = load_string<TestConfig>(R"(
domain_id: 7
agent_id: "veh-1"
multicast: off
small: -128
big: -9223372036854775808
huge: 18446744073709551615
port: 0x1f90
peers: [10.0.0.2, host-b]
weights: [1, 2.5, -3e-2]
timeout_s: 2.5
seed: null
mode: exact
fallback_modes: [off, fast]
name: plain words
link:
  latency_mean_s: 0.2
  loss_rate: 0.5
processes:
  - role: fusion
    args: [--verbose]
  - role: risk
    host: edge
)",
                                              "test.yaml");
  EXPECT_EQ(config.domain_id, 7U);
  EXPECT_EQ(config.agent_id, "veh-1");
  EXPECT_FALSE(config.multicast);
  EXPECT_EQ(config.small, -128);
  EXPECT_EQ(config.big, std::numeric_limits<std::int64_t>::min());
  EXPECT_EQ(config.huge, std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(config.port, 8080);
  EXPECT_EQ(config.peers, (std::vector<std::string>{"10.0.0.2", "host-b"}));
  EXPECT_EQ(config.weights, (std::vector<double>{1.0, 2.5, -0.03}));
  EXPECT_EQ(config.timeout_s, 2.5);
  EXPECT_EQ(config.seed, std::nullopt);
  EXPECT_EQ(config.mode, Mode::kExact);
  EXPECT_EQ(config.fallback_modes, (std::vector<Mode>{Mode::kOff, Mode::kFast}));
  EXPECT_EQ(config.name, "plain words");
  EXPECT_EQ(config.link, (LinkConfig{0.2, 0.5F, 64}));
  ASSERT_EQ(config.processes.size(), 2U);
  EXPECT_EQ(config.processes[0], (ProcessConfig{"fusion", "localhost", {"--verbose"}}));
  EXPECT_EQ(config.processes[1], (ProcessConfig{"risk", "edge", {}}));
}

TEST(ConfigLoadTest, AcceptsExactIntegersInFloatNotation) {
  EXPECT_EQ(load_string<TestConfig>("agent_id: a\ndomain_id: 4e3\n", "t").domain_id, 4000U);
  EXPECT_EQ(load_string<TestConfig>("agent_id: a\ndomain_id: 12.0\n", "t").domain_id, 12U);
  EXPECT_EQ(load_string<TestConfig>("agent_id: a\ndomain_id: 4294967295\n", "t").domain_id,
            4294967295U);
}

TEST(ConfigLoadTest, NullSectionAndEmptyFileMeanDefaults) {
  EXPECT_EQ(load_string<LinkConfig>("", "empty.yaml"), LinkConfig{});
  EXPECT_EQ(load_string<LinkConfig>("# nothing but a comment\n", "c.yaml"), LinkConfig{});
  EXPECT_EQ(load_string<TestConfig>("agent_id: a1\nlink:\n", "t.yaml"), with_agent());
  EXPECT_EQ(load_string<Empty>("{}", "t.yaml"), Empty{});
}

TEST(ConfigLoadTest, IntegerSyntax) {
  const auto load_domain = [](std::string_view value) {
    return load_string<TestConfig>("agent_id: a\ndomain_id: " + std::string(value), "t").domain_id;
  };
  EXPECT_EQ(load_domain("+5"), 5U);
  EXPECT_EQ(load_domain("-0"), 0U);
  EXPECT_EQ(load_domain("0x1F"), 31U);
  EXPECT_EQ(load_domain("0o17"), 15U);
  EXPECT_EQ(load_domain("010"), 10U);  // YAML 1.2: decimal, not octal
  EXPECT_EQ(load_string<TestConfig>("agent_id: a\ntimeout_s: 0x10\n", "t").timeout_s, 16.0);
}

TEST(ConfigLoadTest, OptionalSectionAndListsOfOptionals) {
  const WithOptionalSection defaults;
  EXPECT_EQ(load_string<WithOptionalSection>(to_yaml(defaults), "d.yaml"), defaults);
  auto config = load_string<WithOptionalSection>(
      "backup_link:\n  max_queue: 3\ngains: [~, 2]\nflags: [yes, off, true]\n", "o.yaml");
  ASSERT_TRUE(config.backup_link.has_value());
  EXPECT_EQ(*config.backup_link, (LinkConfig{0.05, 0.1F, 3}));
  EXPECT_EQ(config.gains, (std::vector<std::optional<double>>{std::nullopt, 2.0}));
  EXPECT_EQ(config.flags, (std::vector<bool>{true, false, true}));
  EXPECT_EQ(load_string<WithOptionalSection>(to_yaml(config), "r.yaml"), config);
  // A mapping overlays a present section; null removes it.
  load_string_into(config, "backup_link:\n  loss_rate: 0.5\n", "o2.yaml");
  EXPECT_EQ(*config.backup_link, (LinkConfig{0.05, 0.5F, 3}));
  load_string_into(config, "backup_link: null\n", "o3.yaml");
  EXPECT_FALSE(config.backup_link.has_value());
  EXPECT_TRUE(contains(to_yaml(config), "backup_link: null\n"));
  EXPECT_TRUE(contains(to_yaml(config), "gains: [null, 2.0]\n"));
  EXPECT_EQ(load_error<WithOptionalSection>("backup_link:\n  max_qeue: 3\n"),
            "unknown key 'max_qeue' in 'backup_link' (test.yaml:2:3); did you mean 'max_queue'?");
  const std::string table = describe<WithOptionalSection>();
  EXPECT_TRUE(contains(table, "| `backup_link` | mapping or null | `null` |"));
  EXPECT_TRUE(contains(table, "| `backup_link.max_queue` | uint32 | `64` |"));
  EXPECT_TRUE(contains(table, "| `gains` | list of double or null | `[1.0, null]` |"));
}

TEST(ConfigLoadTest, NodeAccessors) {
  const Node root = parse_string("a:\n  b: [1]\nc:\n", "n.yaml");
  EXPECT_TRUE(root.is_mapping());
  EXPECT_EQ(root.source_name(), "n.yaml");
  EXPECT_EQ(root.key_path(), "");
  EXPECT_EQ(root.location(), "n.yaml:1:1");
  const auto c = root.child("c");
  ASSERT_TRUE(c.has_value());
  EXPECT_TRUE(c->is_null());
  EXPECT_FALSE(c->child("x").has_value());  // a null section has no keys
  EXPECT_EQ(c->location(), "n.yaml:3:1");   // null values point at their key
  const auto b = root.child("a")->child("b");
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->key_path(), "a.b");
  EXPECT_EQ(error_of([&] { (void)b->child("x"); }),
            "key 'a.b': expected a mapping, got a list (n.yaml:2:6)");
  EXPECT_EQ(parse_string("", "e.yaml").location(), "e.yaml");
}

TEST(ConfigLoadTest, OptionalTakesValueOrNull) {
  auto config = load_string<TestConfig>("agent_id: a\ntimeout_s: 3\nseed: ~\n", "t");
  EXPECT_EQ(config.timeout_s, 3.0);
  EXPECT_EQ(config.seed, std::nullopt);
  config = load_string<TestConfig>("agent_id: a\nseed: -7\n", "t");
  EXPECT_EQ(config.seed, -7);
  EXPECT_EQ(config.timeout_s, std::nullopt);
}

TEST(ConfigLoadTest, LoadIntoKeepsValuesNotInTheYaml) {
  TestConfig config;
  config.agent_id = "from-cli";
  config.domain_id = 7;
  config.link.max_queue = 5;
  config.peers = {"old-1", "old-2"};
  load_string_into(config, "link:\n  latency_mean_s: 0.2\npeers: [new]\n", "override.yaml",
                   LoadOptions{.check_required = false});
  EXPECT_EQ(config.agent_id, "from-cli");
  EXPECT_EQ(config.domain_id, 7U);
  EXPECT_EQ(config.link.max_queue, 5U);
  EXPECT_EQ(config.link.latency_mean_s, 0.2);
  EXPECT_EQ(config.peers, std::vector<std::string>{"new"});  // a list replaces, not appends
}

TEST(ConfigLoadTest, LoadIntoChecksRequiredKeysByDefault) {
  TestConfig config = with_agent("from-cli");
  const auto message = error_of([&] { load_string_into(config, "domain_id: 1\n", "o.yaml"); });
  EXPECT_TRUE(contains(message, "missing required key 'agent_id'"));
  // Items of a list are new structs: their required keys are checked regardless.
  const auto item = error_of([&] {
    load_string_into(config, "processes:\n  - host: h\n", "o.yaml",
                     LoadOptions{.check_required = false});
  });
  EXPECT_EQ(item,
            "missing required key 'role' in 'processes[0]' (o.yaml:2:5); "
            "expected string: what the process runs");
}

TEST(ConfigLoadTest, FilesAreLayered) {
  const TempDir dir;
  const auto base = dir.write("base.yaml", "agent_id: a\ndomain_id: 3\nlink:\n  max_queue: 9\n");
  const auto site = dir.write("site.yaml", "domain_id: 4\n");
  auto config = load_file<TestConfig>(base);
  load_file_into(config, site, LoadOptions{.check_required = false});  // agent_id came from base
  EXPECT_EQ(config.domain_id, 4U);
  EXPECT_EQ(config.link.max_queue, 9U);
  EXPECT_EQ(config.agent_id, "a");
}

TEST(ConfigLoadTest, SectionOfALargerFile) {
  const Node root = parse_string("fusion:\n  agent_id: f\n  domian_id: 3\n", "deploy.yaml");
  const auto section = root.child("fusion");
  ASSERT_TRUE(section.has_value());
  EXPECT_EQ(section->key_path(), "fusion");
  EXPECT_EQ(section->location(), "deploy.yaml:2:3");
  EXPECT_FALSE(root.child("risk").has_value());
  TestConfig config;
  EXPECT_EQ(error_of([&] { load_into(config, *section); }),
            "unknown key 'domian_id' in 'fusion' (deploy.yaml:3:3); did you mean 'domain_id'?");
}

TEST(ConfigLoadTest, LogOptionsAreAConfigStruct) {
  const auto options = load_string<logging::LogOptions>("level: debug\ncolor: false\n", "log");
  EXPECT_EQ(options.level, logging::LogLevel::kDebug);
  EXPECT_FALSE(options.color);
  EXPECT_EQ(load_error<logging::LogOptions>("level: verbose\n"),
            "key 'level': unknown value 'verbose', expected one of: trace, debug, info, warn, "
            "error, critical, off (test.yaml:1:8)");
}

// ---- Writing -------------------------------------------------------------------

TEST(ConfigWriteTest, DefaultsRoundTrip) {
  const TestConfig defaults;
  EXPECT_EQ(load_string<TestConfig>(to_yaml(defaults), "defaults.yaml"), defaults);
  EXPECT_EQ(load_string<TestConfig>(to_yaml(defaults, {.comments = false}), "d.yaml"), defaults);
  EXPECT_EQ(load_string<LinkConfig>(to_yaml(LinkConfig{}), "d.yaml"), LinkConfig{});
  EXPECT_EQ(to_yaml(Empty{}), "{}\n");
  EXPECT_EQ(load_string<Empty>(to_yaml(Empty{}), "d.yaml"), Empty{});
}

TEST(ConfigWriteTest, AwkwardValuesRoundTrip) {
  TestConfig config = with_agent("");
  config.domain_id = 4294967295U;
  config.small = -128;
  config.big = std::numeric_limits<std::int64_t>::min();
  config.peers = {"",
                  "true",
                  "no",
                  "null",
                  "~",
                  "123",
                  "0x10",
                  "1e3",
                  "a: b",
                  "# not a comment",
                  "line\nbreak",
                  "tab\there",
                  "10.0.0.1",
                  "-dash",
                  "[x]",
                  "{y}",
                  "x, y",
                  "  spaced  ",
                  "quote\"s",
                  "back\\slash",
                  "ünïcode",
                  ".nan",
                  "inf",
                  "*star",
                  "&amp",
                  "!tag",
                  "%pct",
                  "@at",
                  "`tick",
                  "'single'",
                  "|",
                  ">",
                  "?"};
  config.weights = {0.1, 1e-300, 1e300, -0.0, 1e21, 123456789.123456789, 5e-324};
  config.timeout_s = 0.3;
  config.seed = std::nullopt;
  config.mode = Mode::kOff;
  config.fallback_modes = {};
  config.name = "";
  config.link = {1.0 / 3.0, 0.1F, 0};
  config.processes = {{"fusion", "h1", {"--a", "b c"}}, {"risk", "h2", {}}};
  const std::string yaml = to_yaml(config);
  EXPECT_EQ(load_string<TestConfig>(yaml, "awkward.yaml"), config) << yaml;
  EXPECT_EQ(load_string<TestConfig>(to_yaml(config, {.comments = false}), "a.yaml"), config);
}

TEST(ConfigWriteTest, WritesEveryKeyWithItsHelp) {
  const std::string yaml = to_yaml(TestConfig{});
  EXPECT_TRUE(contains(yaml, "# DDS domain id (0-232)\ndomain_id: 0\n"));
  EXPECT_TRUE(contains(yaml, "# [required] id of this agent\nagent_id: \"\"\n"));
  EXPECT_TRUE(contains(yaml, "multicast: true\n"));
  EXPECT_TRUE(contains(yaml, "peers: []\n"));
  EXPECT_TRUE(contains(yaml, "weights: [0.5, 0.25]\n"));
  EXPECT_TRUE(contains(yaml, "timeout_s: null\n"));
  EXPECT_TRUE(contains(yaml, "mode: fast\n"));
  EXPECT_TRUE(contains(yaml, "fallback_modes: [exact]\n"));
  EXPECT_TRUE(contains(yaml, "name: \"agent: \\\"one\\\"\"\n"));
  EXPECT_TRUE(contains(yaml,
                       "# V2X link model\nlink:\n  # mean one-way latency\n  latency_mean_s: 0.05\n"
                       "  # probability of losing a message\n  loss_rate: 0.1\n"
                       "  # messages queued per link\n  # before dropping\n  max_queue: 64\n"));
  EXPECT_TRUE(contains(yaml, "processes: []\n"));
  EXPECT_FALSE(contains(to_yaml(TestConfig{}, {.comments = false}), "#"));
}

TEST(ConfigWriteTest, WritesListsOfMappingsWithCommentsOnTheFirstItem) {
  TestConfig config = with_agent();
  config.processes = {{"fusion", "h1", {}}, {"risk", "h2", {"-v"}}};
  EXPECT_TRUE(contains(to_yaml(config),
                       "processes:\n"
                       "  - # [required] what the process runs\n"
                       "    role: fusion\n"
                       "    # where it runs\n"
                       "    host: h1\n"
                       "    # extra command-line arguments\n"
                       "    args: []\n"
                       "  - role: risk\n"
                       "    host: h2\n"
                       "    args: [\"-v\"]\n"))
      << to_yaml(config);
}

TEST(ConfigWriteTest, UnnamedEnumValueIsAnError) {
  TestConfig config = with_agent();
  config.mode = static_cast<Mode>(42);
  EXPECT_TRUE(contains(error_of([&] { (void)to_yaml(config); }), "enum value 42 has no name"));
}

TEST(ConfigWriteTest, DescribeListsEveryKey) {
  const std::string table = describe<TestConfig>();
  EXPECT_TRUE(contains(table, "| key | type | default | description |\n|---|---|---|---|\n"));
  EXPECT_TRUE(contains(table, "| `domain_id` | uint32 | `0` | DDS domain id (0-232) |\n"));
  EXPECT_TRUE(contains(table, "| `agent_id` | string | required | id of this agent |\n"));
  EXPECT_TRUE(contains(table, "| `timeout_s` | double or null | `null` |"));
  EXPECT_TRUE(contains(table, "| `mode` | enum (fast, exact, off) | `fast` | perception mode |"));
  EXPECT_TRUE(
      contains(table, "| `fallback_modes` | list of enum (fast, exact, off) | `[exact]` |"));
  EXPECT_TRUE(contains(table, "| `link` | mapping |  | V2X link model |\n"));
  EXPECT_TRUE(
      contains(table, "| `link.latency_mean_s` | double | `0.05` | mean one-way latency |"));
  EXPECT_TRUE(contains(table, "| `link.max_queue` | uint32 | `64` | messages queued per link<br>"));
  EXPECT_TRUE(contains(table, "| `processes` | list of mappings | `[]` |"));
  EXPECT_TRUE(
      contains(table, "| `processes[].role` | string | required | what the process runs |"));
  EXPECT_TRUE(contains(table, "| `processes[].host` | string | `localhost` |"));
}

// ---- Errors: structure ---------------------------------------------------------

TEST(ConfigErrorTest, UnknownKeySuggestsTheClosestKey) {
  EXPECT_EQ(load_error("agent_id: a\nlink:\n  latncy_mean_s: 0.1\n"),
            "unknown key 'latncy_mean_s' in 'link' (test.yaml:3:3); "
            "did you mean 'latency_mean_s'?");
  EXPECT_EQ(load_error("agent_id: a\nMulticast: true\n"),
            "unknown key 'Multicast' at top level (test.yaml:2:1); did you mean 'multicast'?");
  EXPECT_EQ(load_error("agent_id: a\nprocesses:\n  - role: r\n  - role: s\n    hots: x\n"),
            "unknown key 'hots' in 'processes[1]' (test.yaml:5:5); did you mean 'host'?");
}

TEST(ConfigErrorTest, UnknownKeyWithoutCloseMatchListsTheKeys) {
  EXPECT_EQ(load_error<LinkConfig>("bandwidth_mbps: 3\n"),
            "unknown key 'bandwidth_mbps' at top level (test.yaml:1:1); "
            "known keys: latency_mean_s, loss_rate, max_queue");
  EXPECT_EQ(load_error<Empty>("x: 1\n"),
            "unknown key 'x' at top level (test.yaml:1:1); this mapping takes no keys");
}

TEST(ConfigErrorTest, TypoOfARequiredKeyIsReportedAsTypo) {
  // Unknown keys are checked before required keys: the typo is the real problem.
  EXPECT_EQ(load_error("agnet_id: a\n"),
            "unknown key 'agnet_id' at top level (test.yaml:1:1); did you mean 'agent_id'?");
}

TEST(ConfigErrorTest, MissingRequiredKey) {
  EXPECT_EQ(load_error("domain_id: 1\n"),
            "missing required key 'agent_id' at top level (test.yaml); "
            "expected string: id of this agent");
  EXPECT_EQ(load_error(""), load_error("domain_id: 1\n"));  // an empty file too
  EXPECT_EQ(load_error("agent_id: a\nprocesses:\n  - role: r\n  - host: h\n"),
            "missing required key 'role' in 'processes[1]' (test.yaml:4:5); "
            "expected string: what the process runs");
}

TEST(ConfigErrorTest, MissingRequiredKeyInsideAbsentOrEmptySection) {
  EXPECT_EQ(load_error<Outer>(""),
            "missing required key 'id' in 'inner' (test.yaml); expected string: inner id");
  EXPECT_EQ(load_error<Outer>("inner:\n"),
            "missing required key 'id' in 'inner' (test.yaml:1:1); expected string: inner id");
  EXPECT_EQ(load_error<Outer>("inner:\n  count: 2\n"),
            "missing required key 'id' in 'inner' (test.yaml:1:1); expected string: inner id");
}

TEST(ConfigErrorTest, DuplicateKey) {
  EXPECT_EQ(load_error("agent_id: a\ndomain_id: 1\ndomain_id: 2\n"),
            "duplicate key 'domain_id' at top level (test.yaml:3:1); first given at line 2");
}

TEST(ConfigErrorTest, TopLevelMustBeAMapping) {
  EXPECT_EQ(load_error("- a\n- b\n"), "top level: expected a mapping, got a list (test.yaml:1:1)");
  EXPECT_EQ(load_error("just words\n"),
            "top level: expected a mapping, got 'just words' (test.yaml:1:1)");
}

TEST(ConfigErrorTest, SectionMustBeAMappingAndListsMustBeLists) {
  EXPECT_EQ(load_error("agent_id: a\nlink: 5\n"),
            "key 'link': expected a mapping, got '5' (test.yaml:2:7)");
  EXPECT_EQ(load_error("agent_id: a\npeers: 10.0.0.1\n"),
            "key 'peers': expected a list, got '10.0.0.1' (test.yaml:2:8)");
  EXPECT_EQ(load_error("agent_id: a\npeers:\n"),
            "key 'peers': expected a list, got null (test.yaml:2:1); write [] for an empty list");
  EXPECT_EQ(load_error("agent_id: a\nprocesses:\n  - role: r\n    args: 5\n"),
            "key 'processes[0].args': expected a list, got '5' (test.yaml:4:11)");
  EXPECT_EQ(load_error("agent_id: a\nprocesses: [fusion]\n"),
            "key 'processes[0]': expected a mapping, got 'fusion' (test.yaml:2:13)");
}

TEST(ConfigErrorTest, KeyThatIsNotAName) {
  EXPECT_EQ(load_error("[a, b]: 1\n"),
            "key at top level is a list, expected a name (test.yaml:1:1)");
}

// ---- Errors: files and syntax --------------------------------------------------

TEST(ConfigErrorTest, MissingFileNamesFileAndSystemError) {
  EXPECT_EQ(error_of([] { (void)load_file<TestConfig>("/nonexistent/dir/node.yaml"); }),
            "cannot read config file '/nonexistent/dir/node.yaml': No such file or directory");
}

TEST(ConfigErrorTest, DirectoryIsNotAFile) {
  const TempDir dir;
  EXPECT_EQ(error_of([&] { (void)load_file<LinkConfig>(dir.path()); }),
            "cannot read config file '" + dir.path().string() + "': Is a directory");
}

TEST(ConfigErrorTest, FileErrorsNameTheFile) {
  const TempDir dir;
  const auto file = dir.write("node.yaml", "agent_id: a\nlink:\n  latency_mean_s: abc\n");
  EXPECT_EQ(error_of([&] { (void)load_file<TestConfig>(file); }),
            "key 'link.latency_mean_s': expected a number (double), got 'abc' (" + file.string() +
                ":3:19)");
  const auto empty = dir.write("empty.yaml", "");
  EXPECT_EQ(load_file<LinkConfig>(empty), LinkConfig{});
  EXPECT_EQ(error_of([&] { (void)load_file<TestConfig>(empty); }),
            "missing required key 'agent_id' at top level (" + empty.string() +
                "); expected string: id of this agent");
}

TEST(ConfigErrorTest, SyntaxErrorHasPosition) {
  EXPECT_EQ(load_error("agent_id: a\npeers: [1, 2\nmulticast: true\n"),
            "YAML syntax error: end of sequence flow not found (test.yaml:3:10)");
  EXPECT_EQ(load_error("agent_id: a\n  domain_id: 1\n"),
            "YAML syntax error: illegal map value (test.yaml:2:12)");
}

// Found by fuzz_config_yaml: yaml-cpp 0.7 never returned on ",\0\0" (a 3-byte config file
// hung every role at start-up). A NUL byte is refused with its position, before yaml-cpp.
TEST(ConfigErrorTest, ANulByteIsRefusedWithItsPosition) {
  EXPECT_EQ(load_error(std::string(",\0\0", 3)), "not a YAML text file: a NUL byte at test.yaml:1:2");
  EXPECT_EQ(load_error(std::string("agent_id: a\npeers: [1\0]\n", 24)),
            "not a YAML text file: a NUL byte at test.yaml:2:10");
}

TEST(ConfigErrorTest, SeveralDocumentsAreRejected) {
  EXPECT_EQ(load_error("agent_id: a\n---\nagent_id: b\n"),
            "expected one YAML document, found a second one (test.yaml:2:1)");
  // Found by fuzz_config_yaml: after a top-level node a ',' made yaml-cpp's LoadAll report
  // empty documents for ever (every role hung at start-up on such a file).
  for (const char* text : {",", "[1],", "\"x\",", "# c\n\n   ,  x", "---\n,\n"}) {
    EXPECT_NE(load_error(text).find("expected one YAML document, found a second one"),
              std::string::npos)
        << text;
  }
}

// ---- Errors: scalars -----------------------------------------------------------

TEST(ConfigErrorTest, WrongScalarTypes) {
  EXPECT_EQ(load_error("agent_id: a\nlink:\n  latency_mean_s: abc\n"),
            "key 'link.latency_mean_s': expected a number (double), got 'abc' (test.yaml:3:19)");
  EXPECT_EQ(load_error("agent_id: a\ndomain_id: abc\n"),
            "key 'domain_id': expected an integer (uint32), got 'abc' (test.yaml:2:12)");
  EXPECT_EQ(load_error("agent_id: a\ndomain_id: 1.5\n"),
            "key 'domain_id': expected an integer (uint32), got '1.5' (test.yaml:2:12)");
  EXPECT_EQ(load_error("agent_id: a\nmulticast: maybe\n"),
            "key 'multicast': expected a boolean (true or false), got 'maybe' (test.yaml:2:12)");
  EXPECT_EQ(load_error("agent_id: a\nmulticast: [true]\n"),
            "key 'multicast': expected a boolean (true or false), got a list (test.yaml:2:12)");
  EXPECT_EQ(load_error("agent_id: {x: 1}\n"),
            "key 'agent_id': expected a string, got a mapping (test.yaml:1:11)");
  EXPECT_EQ(load_error("agent_id:\n"),
            "key 'agent_id': expected a string, got null (test.yaml:1:1); "
            "write \"\" for an empty string");
  EXPECT_EQ(load_error("agent_id: a\nweights: [1, x]\n"),
            "key 'weights[1]': expected a number (double), got 'x' (test.yaml:2:14)");
}

TEST(ConfigErrorTest, QuotedNumbersAndBoolsAreStrings) {
  EXPECT_EQ(load_error("agent_id: a\ndomain_id: \"5\"\n"),
            "key 'domain_id': expected an integer (uint32), got the quoted string \"5\" "
            "(test.yaml:2:12); remove the quotes");
  EXPECT_EQ(load_error("agent_id: a\nmulticast: 'true'\n"),
            "key 'multicast': expected a boolean (true or false), got the quoted string \"true\" "
            "(test.yaml:2:12); remove the quotes");
}

TEST(ConfigErrorTest, IntegerRangeIsNamed) {
  EXPECT_EQ(load_error("agent_id: a\ndomain_id: -1\n"),
            "key 'domain_id': -1 is out of range for uint32 [0, 4294967295] (test.yaml:2:12)");
  EXPECT_EQ(load_error("agent_id: a\ndomain_id: 1e12\n"),
            "key 'domain_id': 1e12 is out of range for uint32 [0, 4294967295] (test.yaml:2:12)");
  EXPECT_EQ(load_error("agent_id: a\ndomain_id: 4294967296\n"),
            "key 'domain_id': 4294967296 is out of range for uint32 [0, 4294967295] "
            "(test.yaml:2:12)");
  EXPECT_EQ(load_error("agent_id: a\nsmall: 128\n"),
            "key 'small': 128 is out of range for int8 [-128, 127] (test.yaml:2:8)");
  EXPECT_EQ(load_error("agent_id: a\nsmall: -129\n"),
            "key 'small': -129 is out of range for int8 [-128, 127] (test.yaml:2:8)");
  EXPECT_EQ(load_error("agent_id: a\nport: 65536\n"),
            "key 'port': 65536 is out of range for uint16 [0, 65535] (test.yaml:2:7)");
  EXPECT_EQ(load_error("agent_id: a\nbig: 9223372036854775808\n"),
            "key 'big': 9223372036854775808 is out of range for int64 "
            "[-9223372036854775808, 9223372036854775807] (test.yaml:2:6)");
  EXPECT_EQ(load_error("agent_id: a\nhuge: 18446744073709551616\n"),
            "key 'huge': 18446744073709551616 is out of range for uint64 "
            "[0, 18446744073709551615] (test.yaml:2:7)");
  EXPECT_EQ(load_error("agent_id: a\nseed: 3000000000\n"),
            "key 'seed': 3000000000 is out of range for int32 [-2147483648, 2147483647] "
            "(test.yaml:2:7)");
  EXPECT_EQ(load_error("agent_id: a\nbig: 1e17\n"),
            "key 'big': 1e17 is not exact in floating-point notation (test.yaml:2:6); "
            "write all digits");
}

TEST(ConfigErrorTest, NonFiniteNumbersAreRejected) {
  EXPECT_EQ(load_error("agent_id: a\nlink:\n  latency_mean_s: .nan\n"),
            "key 'link.latency_mean_s': NaN is not allowed, expected a finite number (double), "
            "got '.nan' (test.yaml:3:19)");
  EXPECT_EQ(load_error("agent_id: a\nlink:\n  latency_mean_s: -.inf\n"),
            "key 'link.latency_mean_s': infinity is not allowed, expected a finite number "
            "(double), got '-.inf' (test.yaml:3:19)");
  EXPECT_TRUE(contains(load_error("agent_id: a\nweights: [1, nan]\n"),
                       "key 'weights[1]': NaN is not allowed"));
  EXPECT_TRUE(contains(load_error("agent_id: a\ntimeout_s: inf\n"),
                       "key 'timeout_s': infinity is not allowed"));
  EXPECT_TRUE(contains(load_error("agent_id: a\ntimeout_s: .Inf\n"), "infinity is not allowed"));
  EXPECT_EQ(load_error("agent_id: a\nlink:\n  loss_rate: 1e40\n"),
            "key 'link.loss_rate': 1e40 is out of range for float (test.yaml:3:14)");
  EXPECT_EQ(load_error("agent_id: a\ntimeout_s: 1e999\n"),
            "key 'timeout_s': 1e999 is out of range for double (test.yaml:2:12)");
}

TEST(ConfigErrorTest, EnumErrorsListTheNames) {
  EXPECT_EQ(load_error("agent_id: a\nmode: fats\n"),
            "key 'mode': unknown value 'fats', expected one of: fast, exact, off (test.yaml:2:7); "
            "did you mean 'fast'?");
  EXPECT_EQ(load_error("agent_id: a\nmode: turbo\n"),
            "key 'mode': unknown value 'turbo', expected one of: fast, exact, off (test.yaml:2:7)");
  EXPECT_EQ(load_error("agent_id: a\nfallback_modes: [fast, Exact]\n"),
            "key 'fallback_modes[1]': unknown value 'Exact', expected one of: fast, exact, off "
            "(test.yaml:2:24); did you mean 'exact'?");
  EXPECT_EQ(load_error("agent_id: a\nmode:\n"),
            "key 'mode': expected one of: fast, exact, off, got null (test.yaml:2:1)");
}

}  // namespace
}  // namespace cooperrisk::config
