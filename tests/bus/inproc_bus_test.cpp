// In-process bus specifics: deterministic stepping on a SimClock, delivery order,
// QoS matching, lifespan and deadlines on the injected clock, and safe teardown.

#include "cooperrisk/bus/inproc_bus.hpp"

#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "sample_messages.hpp"

namespace cooperrisk::test {
namespace {

using bus::QoS;
using namespace std::chrono_literals;

TEST(InProcessBus, DeliversOnlyInsideSpinInGlobalPublishOrder) {
  SimClock clock;
  bus::InProcessBus b(clock);
  std::vector<std::string> log;
  auto s1 = b.subscribe<msg::Clock>("a", QoS::reliable(), [&](const msg::Clock& m, const auto&) {
    log.push_back("clock" + std::to_string(m.tick));
  });
  auto s2 = b.subscribe<msg::Status>("b", QoS::reliable(), [&](const msg::Status& m, const auto&) {
    log.push_back(m.node_name);
  });
  auto pa = b.advertise<msg::Clock>("a", QoS::reliable());
  auto pb = b.advertise<msg::Status>("b", QoS::reliable());
  pa.publish({0, 1});
  pb.publish(sample_status(1, "x"));
  pa.publish({0, 2});
  EXPECT_TRUE(log.empty());
  EXPECT_EQ(b.pending(), 3U);
  EXPECT_EQ(b.spin_once(0ns), 3U);
  EXPECT_EQ(log, (std::vector<std::string>{"clock1", "x", "clock2"}));
}

TEST(InProcessBus, CallbackPublicationsWaitForTheNextSpin) {
  bus::InProcessBus b;
  auto pong = b.advertise<msg::Clock>("pong", QoS::reliable());
  int pongs = 0;
  auto s_ping = b.subscribe<msg::Clock>("ping", QoS::reliable(), [&](const msg::Clock& m, const auto&) {
    pong.publish(m);
  });
  auto s_pong = b.subscribe<msg::Clock>("pong", QoS::reliable(), [&](const auto&, const auto&) { ++pongs; });
  auto ping = b.advertise<msg::Clock>("ping", QoS::reliable());
  ping.publish({});
  EXPECT_EQ(b.spin_once(0ns), 1U);
  EXPECT_EQ(pongs, 0);
  EXPECT_EQ(b.spin_until_idle(), 1U);
  EXPECT_EQ(pongs, 1);
}

TEST(InProcessBus, IncompatibleQosDoesNotMatch) {
  bus::InProcessBus b;
  auto best_effort = b.advertise<msg::Plan>("plan", QoS::sensor_data());
  int got = 0;
  auto reliable = b.subscribe<msg::Plan>("plan", QoS::reliable(), [&](const auto&, const auto&) { ++got; });
  EXPECT_EQ(best_effort.status().matched, 0U);
  EXPECT_EQ(reliable.status().matched, 0U);
  best_effort.publish(sample_plan(1));
  b.spin_until_idle();
  EXPECT_EQ(got, 0);
  // A reliable writer serves a best-effort reader (offered >= requested).
  auto lossy = b.subscribe<msg::Plan>("plan", QoS::sensor_data(), [&](const auto&, const auto&) { ++got; });
  auto reliable_writer = b.advertise<msg::Plan>("plan", QoS::reliable());
  EXPECT_EQ(lossy.status().matched, 2U);
  reliable_writer.publish(sample_plan(2));
  b.spin_until_idle();
  EXPECT_EQ(got, 2);  // both subscriptions
}

TEST(InProcessBus, TopicTypeMismatchIsAConfigurationError) {
  bus::InProcessBus b;
  auto p = b.advertise<msg::Plan>("x", QoS::reliable());
  EXPECT_THROW((void)b.advertise<msg::RiskMap>("x", QoS::reliable()), std::invalid_argument);
}

TEST(InProcessBus, NonPortableTopicNamesAreRefusedOnEveryBus) {
  bus::InProcessBus b;
  EXPECT_TRUE(bus::is_portable_topic_name("v2x/risk_map"));
  EXPECT_TRUE(bus::is_portable_topic_name("test/123/a_b"));
  EXPECT_FALSE(bus::is_portable_topic_name("1abc"));
  for (const char* bad : {"", "a.b", "a-b", "a:b", "a b"}) {
    EXPECT_THROW((void)b.advertise<msg::Plan>(bad, QoS::reliable()), std::invalid_argument) << bad;
    EXPECT_THROW((void)b.subscribe<msg::Plan>(bad, QoS::reliable(), [](const auto&, const auto&) {}),
                 std::invalid_argument)
        << bad;
  }
}

TEST(InProcessBus, LifespanAndDeadlineFollowTheInjectedClock) {
  SimClock clock;
  bus::InProcessBus b(clock);
  QoS qos = QoS::reliable();
  qos.lifespan_s = 0.5;
  qos.deadline_s = 0.1;
  int got = 0;
  auto s = b.subscribe<msg::AgentInfo>("info", qos, [&](const auto&, const auto&) { ++got; });
  auto p = b.advertise<msg::AgentInfo>("info", qos);
  p.publish(sample_agent_info(1, "a"));
  clock.advance_s(0.45);  // still alive; 4 deadline periods of key "a" passed
  b.spin_once(0ns);
  EXPECT_EQ(got, 1);
  EXPECT_EQ(s.status().deadline_missed, 4U);
  p.publish(sample_agent_info(2, "a"));
  clock.advance_s(0.6);   // expired before delivery
  b.spin_once(0ns);
  EXPECT_EQ(got, 1);
}

TEST(InProcessBus, UnsubscribingInsideACallbackIsSafe) {
  bus::InProcessBus b;
  bus::Subscription<msg::Clock> second;
  int first_calls = 0, second_calls = 0;
  auto first = b.subscribe<msg::Clock>("c", QoS::reliable(), [&](const auto&, const auto&) {
    ++first_calls;
    second = {};  // destroys the other subscription mid-spin
  });
  second = b.subscribe<msg::Clock>("c", QoS::reliable(), [&](const auto&, const auto&) { ++second_calls; });
  auto p = b.advertise<msg::Clock>("c", QoS::reliable());
  p.publish({});
  b.spin_until_idle();
  EXPECT_EQ(first_calls, 1);
  EXPECT_EQ(second_calls, 0);
}

TEST(InProcessBus, SpinWaitsForAPublicationFromAnotherThread) {
  bus::InProcessBus b;
  int got = 0;
  auto s = b.subscribe<msg::Clock>("c", QoS::reliable(), [&](const auto&, const auto&) { ++got; });
  auto p = b.advertise<msg::Clock>("c", QoS::reliable());
  std::thread t([&] { p.publish({}); });
  const auto end = std::chrono::steady_clock::now() + 5s;
  while (got == 0 && std::chrono::steady_clock::now() < end) b.spin_once(100ms);
  t.join();
  EXPECT_EQ(got, 1);
}

// Partition matching as both DDS vendors do it: equal names, or a pattern on
// either side; `*` matches the default partition too.
TEST(Partitions, MatchLikeTheDdsVendors) {
  EXPECT_TRUE(bus::partitions_match("", ""));
  EXPECT_TRUE(bus::partitions_match("cav1", "cav1"));
  EXPECT_TRUE(bus::partitions_match("*", "cav1"));
  EXPECT_TRUE(bus::partitions_match("cav1", "*"));
  EXPECT_TRUE(bus::partitions_match("*", ""));
  EXPECT_TRUE(bus::partitions_match("cav?", "cav7"));
  EXPECT_TRUE(bus::partitions_match("rsu[12]", "rsu2"));
  EXPECT_FALSE(bus::partitions_match("cav1", "cav2"));
  EXPECT_FALSE(bus::partitions_match("cav1", ""));
  EXPECT_FALSE(bus::partitions_match("cav?", "cav10"));
  EXPECT_FALSE(bus::partitions_match("rsu[12]", "rsu3"));
}

}  // namespace
}  // namespace cooperrisk::test
