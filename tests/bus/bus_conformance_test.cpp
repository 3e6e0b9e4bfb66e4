// The bus conformance suite: the same tests over the in-process bus, Fast DDS,
// Cyclone DDS and both cross-vendor pairs. A publisher bus and a subscriber bus
// (one and the same object for inproc; two participants otherwise, which for the
// cross-vendor pairs means the real wire over loopback).

#include <algorithm>
#include <atomic>
#include <map>
#include <memory>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "bus_test_support.hpp"
#include "cooperrisk/bus/bus_factory.hpp"
#include "sample_messages.hpp"

namespace cooperrisk::test {
namespace {

using namespace std::chrono_literals;
using bus::BusKind;
using bus::QoS;

struct BusPair {
  const char* name;
  BusKind publisher;
  BusKind subscriber;
};

class BusConformance : public ::testing::TestWithParam<BusPair> {
 protected:
  void SetUp() override {
    const auto config = loopback_dds_config();
    pub_owner_ = bus::make_bus(GetParam().publisher, config, "conformance_pub", clock_);
    if (GetParam().publisher == BusKind::kInProcess) {
      sub_ = pub_owner_.get();
    } else {
      sub_owner_ = bus::make_bus(GetParam().subscriber, config, "conformance_sub", clock_);
      sub_ = sub_owner_.get();
    }
  }
  bus::Bus& pub() { return *pub_owner_; }
  bus::Bus& sub() { return *sub_; }
  bool spin_until(const std::function<bool()>& done, std::chrono::milliseconds d = 15s) {
    return test::spin_until({sub_}, done, d);
  }
  template <class T>
  bool wait_matched(const bus::Publisher<T>& p, const bus::Subscription<T>& s) {
    return spin_until([&] { return p.status().matched >= 1 && s.status().matched >= 1; });
  }

  SystemClock clock_;
  std::unique_ptr<bus::Bus> pub_owner_;
  std::unique_ptr<bus::Bus> sub_owner_;
  bus::Bus* sub_ = nullptr;
};

// Every message type crosses field-for-field.
TEST_P(BusConformance, EveryMessageTypeRoundTripsFieldForField) {
  msg::for_each_message_type([this]<class T>() {
    SCOPED_TRACE(std::string(msg::MessageTraits<T>::wire_name));
    const std::string topic = unique_topic(std::string(msg::MessageTraits<T>::default_topic));
    std::vector<T> received;
    auto s = sub().subscribe<T>(topic, QoS::reliable(),
                                [&](const T& m, const bus::SampleInfo&) { received.push_back(m); });
    auto p = pub().advertise<T>(topic, QoS::reliable());
    ASSERT_TRUE(wait_matched(p, s)) << "publisher and subscription never matched";
    const T sent = sample<T>(3);
    ASSERT_TRUE(p.publish(sent));
    ASSERT_TRUE(spin_until([&] { return !received.empty(); })) << "nothing arrived";
    ASSERT_EQ(received.size(), 1U);
    EXPECT_TRUE(received.front() == sent) << "fields changed on the way";
    EXPECT_EQ(s.status().rejected, 0U);
  });
}

// A 1.26 MB float risk map (282 x 160 x 7) at 10 Hz for 3 s arrives complete.
TEST_P(BusConformance, LargeRiskMapsAt10HzArriveComplete) {
  const std::string topic = unique_topic("risk_map");
  QoS qos = QoS::reliable();
  qos.history = QoS::History::kKeepAll;
  std::map<std::int64_t, bool> intact;  // stamp -> equal to what was sent
  auto s = sub().subscribe<msg::RiskMap>(topic, qos, [&](const msg::RiskMap& m, const bus::SampleInfo&) {
    intact[m.stamp_ns] = m == sample_risk_map(static_cast<int>(m.stamp_ns - 7'000'000'000LL));
  });
  auto p = pub().advertise<msg::RiskMap>(topic, qos);
  ASSERT_TRUE(wait_matched(p, s));
  // Handshake: a Cyclone reader drops a fragmented first sample that arrives before
  // the writer's first heartbeat (measured with a Fast DDS writer). A small sample
  // acknowledged by the reader proves it is in sync (decision 0003).
  ASSERT_TRUE(p.publish(sample_risk_map(1000, "cav1", msg::CellEncoding::kFloat32, 2, 2)));
  ASSERT_TRUE(p.wait_for_acknowledgments(10s));
  ASSERT_TRUE(spin_until([&] { return intact.size() == 1; }));
  intact.clear();
  constexpr int kCount = 30;
  std::vector<msg::RiskMap> maps;
  for (int i = 0; i < kCount; ++i) maps.push_back(sample_risk_map(i));
  ASSERT_GT(maps.front().cells_f32.size() * sizeof(float), 1'000'000U);

  std::atomic<int> published{0};
  std::thread writer([&] {
    auto next = std::chrono::steady_clock::now();
    for (const auto& m : maps) {
      std::this_thread::sleep_until(next);  // pacing at 10 Hz, not a wait for a result
      next += 100ms;
      if (p.publish(m)) ++published;
    }
  });
  const bool all = spin_until([&] { return intact.size() == kCount; }, 20s);
  writer.join();
  EXPECT_EQ(published.load(), kCount);
  EXPECT_TRUE(all) << "received " << intact.size() << "/" << kCount;
  EXPECT_EQ(std::count_if(intact.begin(), intact.end(), [](auto& e) { return e.second; }), kCount);
}

// KEEP_LAST 1 keeps one sample per key: A1 is replaced by A2, B1 and C1 stay.
TEST_P(BusConformance, KeyedInstancesStaySeparateWithKeepLastOne) {
  const std::string topic = unique_topic("status");
  QoS qos = QoS::reliable(1);
  std::vector<msg::Status> got;
  auto s = sub().subscribe<msg::Status>(topic, qos, [&](const msg::Status& m, const bus::SampleInfo&) {
    got.push_back(m);
  });
  auto p = pub().advertise<msg::Status>(topic, qos);
  ASSERT_TRUE(wait_matched(p, s));
  const auto a1 = sample_status(1, "A"), b1 = sample_status(1, "B"), a2 = sample_status(2, "A"),
             c1 = sample_status(1, "C");
  for (const auto* m : {&a1, &b1, &a2, &c1}) ASSERT_TRUE(p.publish(*m));
  // Reliable and in order: once three samples wait, C1 has arrived and so has A2.
  const auto end = std::chrono::steady_clock::now() + 15s;
  while (s.available() < 3 && std::chrono::steady_clock::now() < end) std::this_thread::yield();
  ASSERT_EQ(s.available(), 3U);
  ASSERT_TRUE(spin_until([&] { return got.size() >= 3; }));
  std::map<std::string, std::int64_t> stamp_by_key;
  for (const auto& m : got) stamp_by_key[m.node_name] = m.stamp_ns;
  EXPECT_EQ(got.size(), 3U);
  EXPECT_EQ(stamp_by_key, (std::map<std::string, std::int64_t>{
                              {"A", a2.stamp_ns}, {"B", b1.stamp_ns}, {"C", c1.stamp_ns}}));
}

// wait_for_acknowledgments returns once the subscription has the sample.
TEST_P(BusConformance, AcknowledgmentWaitReturnsOnceTheReaderHasTheSample) {
  const std::string topic = unique_topic("predictions");
  std::vector<msg::PredictionSet> got;
  auto s = sub().subscribe<msg::PredictionSet>(topic, QoS::reliable(),
                                               [&](const msg::PredictionSet& m, const bus::SampleInfo&) {
                                                 got.push_back(m);
                                               });
  auto p = pub().advertise<msg::PredictionSet>(topic, QoS::reliable());
  ASSERT_TRUE(wait_matched(p, s));
  ASSERT_TRUE(p.publish(sample_prediction_set(4)));
  EXPECT_TRUE(p.wait_for_acknowledgments(10s));
  EXPECT_EQ(s.available(), 1U);  // acknowledged = in the reader's cache, not yet taken
  ASSERT_TRUE(spin_until([&] { return got.size() == 1; }));
}

// A VOLATILE writer keeps nothing for a subscription that joins later: the first
// sample the late joiner sees is one published after it matched.
TEST_P(BusConformance, LateJoinerGetsNothingFromVolatileWriter) {
  const std::string topic = unique_topic("plan");
  auto p = pub().advertise<msg::Plan>(topic, QoS::reliable());
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(p.publish(sample_plan(i)));
  std::vector<std::int64_t> stamps;
  auto s = sub().subscribe<msg::Plan>(topic, QoS::reliable(), [&](const msg::Plan& m, const bus::SampleInfo&) {
    stamps.push_back(m.stamp_ns);
  });
  ASSERT_TRUE(wait_matched(p, s));
  const auto after = sample_plan(99);
  ASSERT_TRUE(p.publish(after));
  ASSERT_TRUE(spin_until([&] { return !stamps.empty(); }));
  EXPECT_EQ(stamps, std::vector<std::int64_t>{after.stamp_ns});
}

// A TRANSIENT_LOCAL writer hands its last sample per key to a late joiner.
TEST_P(BusConformance, LateJoinerGetsHistoryFromTransientLocalWriter) {
  const std::string topic = unique_topic("agent_info");
  auto p = pub().advertise<msg::AgentInfo>(topic, QoS::latched(1));
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(p.publish(sample_agent_info(i, "rsu1")));
  std::vector<msg::AgentInfo> got;
  auto s = sub().subscribe<msg::AgentInfo>(topic, QoS::latched(1),
                                           [&](const msg::AgentInfo& m, const bus::SampleInfo&) { got.push_back(m); });
  ASSERT_TRUE(spin_until([&] { return !got.empty(); }));
  EXPECT_TRUE(got.back() == sample_agent_info(2, "rsu1"));
}

// A TRANSIENT_LOCAL writer keeps its history depth for late joiners, not only the last
// sample: latched(5) after 8 samples of one key hands over the last 5, in order (Cyclone
// keeps what its durability-service history says, KEEP_LAST 1 unless set).
TEST_P(BusConformance, LateJoinerGetsTheTransientLocalWritersWholeDepth) {
  const std::string topic = unique_topic("clock");
  auto p = pub().advertise<msg::Clock>(topic, QoS::latched(5));
  for (std::uint64_t tick = 1; tick <= 8; ++tick) ASSERT_TRUE(p.publish(msg::Clock{0, tick}));
  std::vector<std::uint64_t> ticks;
  auto s = sub().subscribe<msg::Clock>(topic, QoS::latched(10),
                                       [&](const msg::Clock& m, const bus::SampleInfo&) { ticks.push_back(m.tick); });
  ASSERT_TRUE(spin_until([&] { return ticks.size() >= 5; })) << ticks.size();
  EXPECT_EQ(ticks, (std::vector<std::uint64_t>{4, 5, 6, 7, 8}));
}

// A subscription with a deadline reports the periods in which no sample came.
TEST_P(BusConformance, DeadlineMissIsReported) {
  const std::string topic = unique_topic("clock");
  QoS qos = QoS::reliable();
  qos.deadline_s = 0.05;
  int received = 0;
  auto s = sub().subscribe<msg::Clock>(topic, qos, [&](const msg::Clock&, const bus::SampleInfo&) { ++received; });
  auto p = pub().advertise<msg::Clock>(topic, qos);
  ASSERT_TRUE(wait_matched(p, s));
  ASSERT_TRUE(p.publish(sample_clock(1)));
  ASSERT_TRUE(spin_until([&] { return received == 1; }));
  // The writer now stays silent: the 50 ms deadline must be missed.
  EXPECT_TRUE(spin_until([&] { return s.status().deadline_missed >= 1; }, 5s));
}

// Partitions: a subscription in `*` gets the writers of every partition and of the
// default one; one in "cav2" gets only cav2's; the default partition only its own.
TEST_P(BusConformance, PartitionsSeparateWritersAndTheWildcardSeesThemAll) {
  const std::string topic = unique_topic("detections");
  std::map<std::string, std::vector<std::string>> got;  // subscription -> agent ids
  const auto keep = [&got](const std::string& name) {
    return [&got, name](const msg::DetectionFrame& f, const bus::SampleInfo&) {
      got[name].push_back(f.agent_id);
    };
  };
  auto any = sub().subscribe<msg::DetectionFrame>(
      topic, QoS::reliable(20).in_partition(bus::kAnyPartition), keep("any"));
  auto only_cav2 =
      sub().subscribe<msg::DetectionFrame>(topic, QoS::reliable(20).in_partition("cav2"), keep("cav2"));
  auto plain = sub().subscribe<msg::DetectionFrame>(topic, QoS::reliable(20), keep("default"));
  auto cav1 = pub().advertise<msg::DetectionFrame>(topic, QoS::reliable(20).in_partition("cav1"));
  auto cav2 = pub().advertise<msg::DetectionFrame>(topic, QoS::reliable(20).in_partition("cav2"));
  auto unpartitioned = pub().advertise<msg::DetectionFrame>(topic, QoS::reliable(20));
  ASSERT_TRUE(spin_until([&] {
    return cav1.status().matched == 1 && cav2.status().matched == 2 &&
           unpartitioned.status().matched == 2 && any.status().matched == 3;
  })) << "cav1 " << cav1.status().matched << ", cav2 " << cav2.status().matched << ", default "
      << unpartitioned.status().matched << ", any " << any.status().matched;
  ASSERT_TRUE(cav1.publish(sample_detection_frame(1, "cav1")));
  ASSERT_TRUE(cav2.publish(sample_detection_frame(1, "cav2")));
  ASSERT_TRUE(unpartitioned.publish(sample_detection_frame(1, "replay")));
  ASSERT_TRUE(spin_until([&] {
    return got["any"].size() == 3 && got["cav2"].size() == 1 && got["default"].size() == 1;
  }));
  std::sort(got["any"].begin(), got["any"].end());
  EXPECT_EQ(got["any"], (std::vector<std::string>{"cav1", "cav2", "replay"}));
  EXPECT_EQ(got["cav2"], std::vector<std::string>{"cav2"});
  EXPECT_EQ(got["default"], std::vector<std::string>{"replay"});
  EXPECT_EQ(only_cav2.status().matched, 1U);
  EXPECT_EQ(plain.status().matched, 1U);
}

// Matching is reported on both sides and counts published samples.
TEST_P(BusConformance, MatchedStatusIsReported) {
  const std::string topic = unique_topic("ground_truth");
  auto p = pub().advertise<msg::GroundTruth>(topic, QoS::reliable());
  EXPECT_EQ(p.status().published, 0U);
  {
    auto s = sub().subscribe<msg::GroundTruth>(topic, QoS::reliable(), [](const auto&, const auto&) {});
    ASSERT_TRUE(wait_matched(p, s));
    EXPECT_EQ(p.status().matched, 1U);
    ASSERT_TRUE(p.publish(sample_ground_truth(1)));
    EXPECT_EQ(p.status().published, 1U);
  }
  EXPECT_TRUE(spin_until([&] { return p.status().matched == 0; })) << "unmatch not seen";
}

// A process that has made and dropped many participants (a test process, a node that
// re-creates its bus) still makes discoverable ones: with unicast discovery peers probe
// only the lowest participant ids (Fast DDS 2.9.1 never reused an id by itself).
TEST_P(BusConformance, ParticipantsMadeAfterManyOthersInTheProcessAreStillDiscovered) {
  if (GetParam().publisher == BusKind::kInProcess) GTEST_SKIP() << "no discovery";
  const auto config = loopback_dds_config();
  for (int i = 0; i < 40; ++i) {
    (void)bus::make_bus(i % 2 == 0 ? GetParam().publisher : GetParam().subscriber, config,
                        "conformance_churn", clock_);
  }
  auto late_pub = bus::make_bus(GetParam().publisher, config, "conformance_late_pub", clock_);
  auto late_sub = bus::make_bus(GetParam().subscriber, config, "conformance_late_sub", clock_);
  const std::string topic = unique_topic("late");
  auto p = late_pub->advertise<msg::GroundTruth>(topic, QoS::reliable());
  auto s = late_sub->subscribe<msg::GroundTruth>(topic, QoS::reliable(), [](const auto&, const auto&) {});
  EXPECT_TRUE(test::spin_until({late_sub.get()},
                               [&] { return p.status().matched == 1 && s.status().matched == 1; }))
      << "matched: publisher " << p.status().matched << ", subscription " << s.status().matched;
}

INSTANTIATE_TEST_SUITE_P(
    Buses, BusConformance,
    ::testing::Values(BusPair{"inproc", BusKind::kInProcess, BusKind::kInProcess},
                      BusPair{"fastdds", BusKind::kFastDds, BusKind::kFastDds},
                      BusPair{"cyclone", BusKind::kCyclone, BusKind::kCyclone},
                      BusPair{"fastdds_to_cyclone", BusKind::kFastDds, BusKind::kCyclone},
                      BusPair{"cyclone_to_fastdds", BusKind::kCyclone, BusKind::kFastDds}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

}  // namespace
}  // namespace cooperrisk::test
