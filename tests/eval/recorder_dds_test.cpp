// A replay recorded across vendors: what a replayer published before a recorder's
// subscriptions matched it reaches a transient-local recorder whole, in order, and a
// volatile Cyclone one not at all (DDS durability; the system test's record -> replay ->
// eval round trip records its replay transient-local for this reason).

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "../bus/bus_test_support.hpp"
#include "../bus/sample_messages.hpp"
#include "cooperrisk/bus/bus_factory.hpp"
#include "cooperrisk/eval/recorder.hpp"
#include "cooperrisk/eval/recording_reader.hpp"
#include "cooperrisk/eval/recording_writer.hpp"

namespace cooperrisk::test {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

struct Param {
  bus::BusKind replay;
  bus::BusKind record;
};

std::string name_of(const ::testing::TestParamInfo<Param>& p) {
  return std::string(bus::to_string(p.param.replay)) + "_to_" +
         std::string(bus::to_string(p.param.record));
}

class ReplayDurability : public ::testing::TestWithParam<Param> {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("cooperrisk_recorder_dds_" + std::to_string(::getpid()) +
                                        "_" + name_of(::testing::TestParamInfo<Param>(GetParam(), 0)));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::unique_ptr<eval::RecordingWriter> writer(const std::string& name) {
    auto w = eval::RecordingWriter::create((dir_ / name).string(),
                                           {"cooperrisk test", "dds", "unit", "test", {}}, clock_);
    EXPECT_TRUE(w.ok()) << (w.ok() ? "" : w.error());
    return w.ok() ? std::move(*w) : nullptr;
  }

  fs::path dir_;
  SystemClock clock_;
};

TEST_P(ReplayDurability, ATransientLocalRecorderGetsWhatWasPublishedBeforeItMatched) {
  // A recording of 12 ticks: clock and ground truth, on topics of this test only (the
  // domain number may be shared with other tests' processes).
  const std::string clock_topic = unique_topic("clock");
  const std::string truth_topic = unique_topic("ground_truth");
  std::vector<eval::AnyMessage> source;
  {
    auto w = writer("source.db");
    ASSERT_TRUE(w);
    for (int tick = 1; tick <= 12; ++tick) {
      const msg::Clock c{tick * 100'000'000LL, static_cast<std::uint64_t>(tick)};
      ASSERT_TRUE(w->write(clock_topic, c, tick * 100'000'000LL, 0));
      ASSERT_TRUE(w->write(truth_topic, sample_ground_truth(tick), tick * 100'000'000LL + 1, 0));
      source.emplace_back(c);
      source.emplace_back(sample_ground_truth(tick));
    }
    ASSERT_TRUE(w->close());
  }
  auto reader = eval::RecordingReader::open((dir_ / "source.db").string());
  ASSERT_TRUE(reader.ok()) << reader.error();

  const bus::DdsConfig dds = loopback_dds_config();
  auto replay_bus = bus::make_bus(GetParam().replay, dds, "replay", clock_);
  auto replayer = eval::Replayer::create(*replay_bus, **reader, {.speed = 0.0});
  ASSERT_TRUE(replayer.ok()) << replayer.error();
  // Everything is published before any subscription exists: it is in the writers' history.
  auto published = (*replayer)->run();
  ASSERT_TRUE(published.ok()) << published.error();
  ASSERT_EQ(*published, source.size());

  auto record_bus = bus::make_bus(GetParam().record, dds, "recorder", clock_);
  auto kept_writer = writer("transient_local.db");
  auto lost_writer = writer("volatile.db");
  ASSERT_TRUE(kept_writer && lost_writer);
  const std::vector<eval::RecordedTopic> topics = {
      {clock_topic, msg::MessageType::kClock}, {truth_topic, msg::MessageType::kGroundTruth}};
  eval::Recorder kept(*record_bus, *kept_writer, topics, {.qos = eval::recorder_qos(true)});
  eval::Recorder lost(*record_bus, *lost_writer, topics, {.qos = eval::recorder_qos(false)});
  ASSERT_TRUE(spin_until({replay_bus.get(), record_bus.get()},
                         [&] { return kept.messages() >= source.size(); }, 30s))
      << kept.messages() << " of " << source.size();
  // Both subscriptions matched the replay's writers. A volatile Cyclone subscription got
  // nothing old (it starts at the writer's newest sample). A volatile Fast DDS one is
  // not checked: matching a Cyclone transient-local writer it sometimes receives the
  // whole history (3 of 20 runs here; docs/decisions/0003).
  ASSERT_TRUE(spin_until({replay_bus.get(), record_bus.get()},
                         [&] { return (*replayer)->matched().first == 2; }, 30s));
  EXPECT_TRUE(kept.error().empty()) << kept.error();
  if (GetParam().record == bus::BusKind::kCyclone) {
    EXPECT_EQ(lost.messages(), 0U);
  }
  EXPECT_EQ(kept.ticks(), 12U);

  ASSERT_TRUE(kept_writer->close());
  auto got = eval::RecordingReader::open((dir_ / "transient_local.db").string());
  ASSERT_TRUE(got.ok()) << got.error();
  auto messages = (*got)->read_all();
  ASSERT_TRUE(messages.ok()) << messages.error();
  ASSERT_EQ(messages->size(), source.size());
  // Per topic in publication order (the two topics' samples may interleave differently).
  for (const std::string& topic : {clock_topic, truth_topic}) {
    std::vector<eval::AnyMessage> want, have;
    for (std::size_t i = 0; i < source.size(); ++i) {
      if ((i % 2 == 0) == (topic == clock_topic)) want.push_back(source[i]);
    }
    for (const auto& m : *messages) {
      if (m.topic == topic) have.push_back(m.message);
    }
    ASSERT_EQ(have.size(), want.size()) << topic;
    for (std::size_t i = 0; i < want.size(); ++i) EXPECT_TRUE(have[i] == want[i]) << topic << " " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Vendors, ReplayDurability,
                         ::testing::Values(Param{bus::BusKind::kFastDds, bus::BusKind::kCyclone},
                                           Param{bus::BusKind::kCyclone, bus::BusKind::kFastDds}),
                         name_of);

}  // namespace
}  // namespace cooperrisk::test
