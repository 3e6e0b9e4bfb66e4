// Recordings: every message type round-trips exactly through SQLite, the typed
// columns answer plain SQL, a crash keeps every committed tick, foreign and damaged
// files give one clear error, and a run recorded from one in-process bus replays into
// another unchanged.

#include "cooperrisk/eval/recorder.hpp"
#include "cooperrisk/eval/record_session.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../bus/sample_messages.hpp"
#include "cooperrisk/bus/inproc_bus.hpp"
#include "cooperrisk/eval/recording_reader.hpp"
#include "cooperrisk/eval/recording_writer.hpp"

namespace cooperrisk::test {
namespace {

namespace fs = std::filesystem;
using eval::RecordedMessage;
using eval::RecordingReader;
using eval::RecordingWriter;
using namespace std::chrono_literals;

class RecorderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("cooperrisk_recorder_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }

  std::unique_ptr<RecordingWriter> make_writer(const std::string& path,
                                               eval::RecordingWriterOptions options = {}) {
    eval::RunMetadata meta{
        "cooperrisk test", "inproc", "unit", "recorder_test --x 'y'", {{"k", "v"}}};
    auto w = RecordingWriter::create(path, meta, clock_, options);
    EXPECT_TRUE(w.ok()) << (w.ok() ? "" : w.error());
    return w.ok() ? std::move(*w) : nullptr;
  }

  std::unique_ptr<RecordingReader> open(const std::string& path) {
    auto r = RecordingReader::open(path);
    EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error());
    return r.ok() ? std::move(*r) : nullptr;
  }

  static std::string open_error(const std::string& path) {
    auto r = RecordingReader::open(path);
    return r.ok() ? "(opened)" : r.error();
  }

  fs::path dir_;
  SimClock clock_{1'700'000'000'000'000'000LL};
};

// Runs one SQL statement with a single integer result.
std::int64_t query_int(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr), SQLITE_OK)
      << sql << ": " << sqlite3_errmsg(db);
  std::int64_t v = -999;
  if (st != nullptr && sqlite3_step(st) == SQLITE_ROW) v = sqlite3_column_int64(st, 0);
  sqlite3_finalize(st);
  sqlite3_close(db);
  return v;
}

void exec_sql(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  char* err = nullptr;
  EXPECT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err), SQLITE_OK)
      << sql << ": " << (err != nullptr ? err : "");
  sqlite3_free(err);
  sqlite3_close(db);
}

// Every type's fixture, twice, plus the edge cases the layout must keep: a float risk
// map on a real grid, empty lists, uint64 beyond INT64_MAX, quotes and UTF-8.
std::vector<RecordedMessage> every_type_messages() {
  std::vector<RecordedMessage> out;
  std::int64_t t = 1'000;
  const auto add = [&](std::string topic, eval::AnyMessage m) {
    out.push_back({0, std::move(topic), t, t - 7, std::move(m)});
    t += 1'000'003;
  };
  for (int seed = 1; seed <= 2; ++seed) {
    msg::for_each_message_type([&]<class T>() {
      add(std::string(msg::MessageTraits<T>::default_topic), sample<T>(seed));
    });
  }
  add("v2x/risk_map", sample_risk_map(3, "cav2", msg::CellEncoding::kFloat32, 282, 160));
  add("v2x/ego_detections", msg::DetectionFrame{"rsu1", 0, 0, 0, {}, {}});
  msg::Status odd = sample_status(4, "it's \"quoted\" — ünïcode");
  odd.counters.push_back({"max", ~0ULL});
  odd.counters.push_back({"min", 0});
  add("v2x/status", odd);
  add("v2x/plan", msg::Plan{});
  return out;
}

void write_all(RecordingWriter& w, std::vector<RecordedMessage>& messages) {
  std::int64_t id = 1;
  for (auto& m : messages) {
    ASSERT_TRUE(w.write(m)) << w.error();
    m.id = id++;
  }
}

TEST_F(RecorderTest, EveryMessageTypeRoundTripsExactly) {
  const auto path = file("all.db");
  auto messages = every_type_messages();
  {
    auto w = make_writer(path);
    write_all(*w, messages);
    EXPECT_EQ(w->messages_written(), messages.size());
    ASSERT_TRUE(w->close()) << w->error();
  }
  EXPECT_FALSE(fs::exists(path + "-wal")) << "a closed recording is one file";
  auto r = open(path);
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->warnings().empty());
  auto all = r->read_all();
  ASSERT_TRUE(all.ok()) << all.error();
  ASSERT_EQ(all->size(), messages.size());
  for (std::size_t i = 0; i < messages.size(); ++i)
    EXPECT_TRUE((*all)[i] == messages[i]) << "message " << i << " on " << messages[i].topic;
  EXPECT_EQ(r->metadata().at("schema_version"), std::to_string(eval::kRecordingSchemaVersion));
  EXPECT_EQ(r->metadata().at("tool_version"), "cooperrisk test");
  EXPECT_EQ(r->metadata().at("bus_kind"), "inproc");
  EXPECT_EQ(r->metadata().at("scenario"), "unit");
  EXPECT_EQ(r->metadata().at("command_line"), "recorder_test --x 'y'");
  EXPECT_EQ(r->metadata().at("k"), "v");
  EXPECT_EQ(r->metadata().at("closed_cleanly"), "1");
  EXPECT_EQ(r->metadata().at("message_count"), std::to_string(messages.size()));
  EXPECT_EQ(r->metadata().at("start_wall_time_utc"), "2023-11-14T22:13:20.000Z");
}

TEST_F(RecorderTest, MessagesComeBackInReceiveOrder) {
  const auto path = file("order.db");
  {
    auto w = make_writer(path);
    ASSERT_TRUE(w->write("v2x/clock", msg::Clock{1, 1}, 300, 0));
    ASSERT_TRUE(w->write("v2x/clock", msg::Clock{2, 2}, 100, 0));
    ASSERT_TRUE(w->write("v2x/clock", msg::Clock{3, 3}, 200, 0));
    ASSERT_TRUE(w->write("v2x/clock", msg::Clock{4, 4}, 200, 0));
  }
  auto all = open(path)->read_all();
  ASSERT_TRUE(all.ok());
  std::vector<std::uint64_t> ticks;
  for (const auto& m : *all) ticks.push_back(std::get<msg::Clock>(m.message).tick);
  EXPECT_EQ(ticks, (std::vector<std::uint64_t>{2, 3, 4, 1}));
}

TEST_F(RecorderTest, TypedColumnsAnswerPlainSql) {
  const auto path = file("sql.db");
  auto messages = every_type_messages();
  {
    auto w = make_writer(path);
    write_all(*w, messages);
  }
  // Two ground truths with four motorcycles each; object 1 of each is cav1.
  EXPECT_EQ(query_int(path, "SELECT count(*) FROM ground_truth_object WHERE object_class = 6"), 8);
  EXPECT_EQ(query_int(path,
                      "SELECT count(*) FROM ground_truth_object o JOIN ground_truth g ON "
                      "o.parent_id = g.id WHERE o.agent_id = 'cav1' AND g.frame = 43"),
            1);
  EXPECT_EQ(query_int(path, "SELECT typeof(box_x_m) = 'real' FROM ground_truth_object LIMIT 1"), 1);
  EXPECT_EQ(query_int(path, "SELECT count(*) FROM messages WHERE topic = 'v2x/risk_map'"), 3);
  EXPECT_EQ(query_int(path, "SELECT length(cells_f32) FROM risk_map WHERE ego_id = 'cav2'"),
            282 * 160 * 7 * 4);
  EXPECT_EQ(query_int(path, "SELECT max(idx) FROM track_state"), 4);
  EXPECT_EQ(query_int(path,
                      "SELECT count(*) FROM predicted_step s JOIN predicted_mode m ON "
                      "s.parent_id = m.id WHERE m.weight = 0.5"),
            2 * 2 * 6);
  EXPECT_EQ(query_int(path, "SELECT covariance_15 * 10 FROM tracked_object WHERE idx = 0 LIMIT 1"),
            16);
  EXPECT_EQ(query_int(path, "SELECT cols * rows FROM risk_map WHERE ego_id = 'cav2'"), 282 * 160);
  EXPECT_EQ(query_int(path, "SELECT ego_pose_yaw_rad > 0 FROM fused_objects LIMIT 1"), 1);
  EXPECT_EQ(query_int(path, "SELECT value FROM counter WHERE name = 'max'"), -1)
      << "uint64 beyond INT64_MAX is stored two's complement";
  // The documented schema is the one in the file.
  EXPECT_NE(eval::recording_schema_sql().find("CREATE TABLE \"ground_truth_object\""),
            std::string::npos);
}

TEST_F(RecorderTest, CommitsOncePerTickAndAfterTheInterval) {
  const auto path = file("ticks.db");
  auto w = make_writer(path, {.commit_interval_ns = 1'000'000'000});
  const auto commits0 = w->commits();
  for (std::uint64_t tick = 1; tick <= 3; ++tick) {
    ASSERT_TRUE(w->write("v2x/clock", msg::Clock{static_cast<std::int64_t>(tick), tick}, 1, 1));
    ASSERT_TRUE(w->write("v2x/ground_truth", sample_ground_truth(1), 2, 2));
    ASSERT_TRUE(w->write("v2x/clock", msg::Clock{static_cast<std::int64_t>(tick), tick}, 3, 3))
        << "a re-sent tick stays in its transaction";
  }
  EXPECT_EQ(w->commits() - commits0, 2U) << "ticks 1 and 2 committed when 2 and 3 began";
  EXPECT_EQ(query_int(path, "SELECT count(*) FROM messages"), 6);
  EXPECT_TRUE(w->poll());
  EXPECT_EQ(w->commits() - commits0, 2U);
  clock_.advance_s(1.5);
  EXPECT_TRUE(w->poll());
  EXPECT_EQ(w->commits() - commits0, 3U);
  EXPECT_EQ(query_int(path, "SELECT count(*) FROM messages"), 9);
  // Without a clock the interval alone commits.
  ASSERT_TRUE(w->write("v2x/status", sample_status(1), 4, 4));
  clock_.advance_s(1.5);
  ASSERT_TRUE(w->write("v2x/status", sample_status(2), 5, 5));
  EXPECT_EQ(query_int(path, "SELECT count(*) FROM messages"), 10);
}

TEST_F(RecorderTest, ACrashKeepsEveryCommittedTick) {
  const auto path = file("crash.db");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    eval::RunMetadata meta{"crash", "inproc", "", "", {}};
    SimClock clock;
    auto w = RecordingWriter::create(path, meta, clock, {.commit_interval_ns = 1LL << 62});
    if (!w.ok()) ::_exit(2);
    for (std::uint64_t tick = 1; tick <= 4; ++tick) {
      (*w)->write("v2x/clock", msg::Clock{static_cast<std::int64_t>(tick), tick}, 10 * tick, 0);
      for (int i = 0; i < 3; ++i)
        (*w)->write("v2x/ground_truth", sample_ground_truth(i), 10 * tick + i, 0);
    }
    // Tick 4 is open: the process dies in the middle of it.
    ::kill(::getpid(), SIGKILL);
    ::_exit(3);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status)) << "exit " << WEXITSTATUS(status);
  auto r = open(path);
  ASSERT_TRUE(r);
  EXPECT_FALSE(r->metadata().contains("closed_cleanly"));
  auto all = r->read_all();
  ASSERT_TRUE(all.ok()) << all.error();
  ASSERT_EQ(all->size(), 3U * 4U) << "ticks 1-3 complete, nothing of tick 4";
  for (std::size_t i = 0; i < all->size(); ++i) {
    if (i % 4 == 0) {
      EXPECT_EQ(std::get<msg::Clock>((*all)[i].message).tick, i / 4 + 1);
    } else {
      EXPECT_EQ(std::get<msg::GroundTruth>((*all)[i].message),
                sample_ground_truth(static_cast<int>(i % 4 - 1)));
    }
  }
}

TEST_F(RecorderTest, ForeignAndDamagedFilesGiveOneClearError) {
  EXPECT_EQ(open_error(file("missing.db")),
            file("missing.db") + ": cannot open: No such file or directory");

  const auto text = file("notes.txt");
  std::ofstream(text) << "time,x,y\n0,1,2\n";
  EXPECT_EQ(open_error(text), text + ": not a SQLite database");

  const auto foreign = file("foreign.db");
  exec_sql(foreign, "CREATE TABLE t (a INTEGER); INSERT INTO t VALUES (1);");
  EXPECT_EQ(open_error(foreign), foreign + ": not a CooperRisk recording (no run_metadata table)");

  const auto empty = file("empty.db");
  std::ofstream(empty).close();
  EXPECT_EQ(open_error(empty), empty + ": not a CooperRisk recording (no run_metadata table)");

  const auto newer = file("newer.db");
  make_writer(newer).reset();
  exec_sql(newer, "UPDATE run_metadata SET value = '99' WHERE key = 'schema_version'");
  EXPECT_EQ(open_error(newer),
            newer + ": recording schema version 99 is newer than this build reads (" +
                std::to_string(eval::kRecordingSchemaVersion) + "): use a newer cooperrisk");

  // A recording whose pages were overwritten after the header.
  const auto damaged = file("damaged.db");
  {
    auto w = make_writer(damaged);
    for (int i = 0; i < 50; ++i)
      ASSERT_TRUE(w->write("v2x/ground_truth", sample_ground_truth(i), i, i));
  }
  const auto size = fs::file_size(damaged);
  ASSERT_GT(size, 8192U);
  {
    std::fstream f(damaged, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(4096);
    const std::string junk(static_cast<std::size_t>(size) - 4096, '\x5a');
    f.write(junk.data(), static_cast<std::streamsize>(junk.size()));
  }
  auto r = RecordingReader::open(damaged);
  std::string error = r.ok() ? "" : r.error();
  if (r.ok()) {
    auto all = (*r)->read_all();
    ASSERT_FALSE(all.ok()) << "a damaged recording read without an error";
    error = all.error();
  }
  EXPECT_EQ(error.rfind(damaged + ": ", 0), 0U) << error;
  EXPECT_NE(error.find("malformed"), std::string::npos) << error;

  // The writer refuses to overwrite unless told to.
  auto again = RecordingWriter::create(newer, {}, clock_);
  ASSERT_FALSE(again.ok());
  EXPECT_EQ(again.error(), newer + ": file exists");
  EXPECT_TRUE(RecordingWriter::create(newer, {}, clock_, {.overwrite = true}).ok());
}

TEST_F(RecorderTest, ColumnsMissingFromAnOlderRecordingReadAsDefaults) {
  const auto path = file("older.db");
  {
    auto w = make_writer(path);
    ASSERT_TRUE(w->write("v2x/ground_truth", sample_ground_truth(1), 1, 1));
  }
  exec_sql(path, "ALTER TABLE ground_truth_object DROP COLUMN vy_mps; DROP TABLE track_state;");
  auto r = open(path);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->warnings().size(), 1U);
  EXPECT_NE(r->warnings()[0].find("ground_truth_object has no column vy_mps"), std::string::npos);
  auto all = r->read_all();
  ASSERT_TRUE(all.ok()) << all.error();
  auto expected = sample_ground_truth(1);
  for (auto& o : expected.objects) o.vy_mps = 0.0;
  EXPECT_EQ(std::get<msg::GroundTruth>((*all)[0].message), expected);
}

// What a subscriber on every default topic saw, in order.
struct Collector {
  std::vector<RecordedMessage> seen;
  std::vector<std::shared_ptr<void>> subs;
  Collector(bus::Bus& b, const std::vector<eval::RecordedTopic>& topics) {
    for (const auto& topic : topics) {
      msg::for_each_message_type([&]<class T>() {
        if (msg::MessageTraits<T>::type != topic.type) return;
        subs.push_back(std::make_shared<bus::Subscription<T>>(
            b.subscribe<T>(topic.topic, bus::QoS::reliable(1000),
                           [this, name = topic.topic](const T& m, const bus::SampleInfo& i) {
                             seen.push_back({0, name, i.receive_stamp_ns, i.source_stamp_ns, m});
                           })));
      });
    }
  }
};

TEST_F(RecorderTest, InProcessRunRecordsAndReplaysUnchanged) {
  const auto path = file("run.db");
  const auto topics = eval::default_recorded_topics();
  std::vector<RecordedMessage> published;
  {
    SimClock sim(5'000'000'000);
    bus::InProcessBus a(sim);
    auto w = make_writer(path);
    eval::Recorder recorder(a, *w, topics);
    auto clock_pub = a.advertise<msg::Clock>("v2x/clock", bus::QoS::reliable());
    auto truth_pub = a.advertise<msg::GroundTruth>("v2x/ground_truth", bus::QoS::reliable());
    auto frames_pub = a.advertise<msg::DetectionFrame>("v2x/detections", bus::QoS::latched(1));
    auto ego_pub = a.advertise<msg::DetectionFrame>("v2x/ego_detections", bus::QoS::latched(1));
    auto map_pub = a.advertise<msg::RiskMap>("v2x/risk_map", bus::QoS::reliable(2));
    for (int tick = 1; tick <= 5; ++tick) {
      const msg::Clock c{sim.now_ns(), static_cast<std::uint64_t>(tick)};
      clock_pub.publish(c);
      published.push_back({0, "v2x/clock", 0, 0, c});
      truth_pub.publish(sample_ground_truth(tick));
      published.push_back({0, "v2x/ground_truth", 0, 0, sample_ground_truth(tick)});
      a.spin_until_idle();  // the depth-1 latched frames must be taken per key in time
      for (const char* agent : {"cav1", "rsu1"}) {
        frames_pub.publish(sample_detection_frame(tick, agent));
        published.push_back({0, "v2x/detections", 0, 0, sample_detection_frame(tick, agent)});
      }
      a.spin_until_idle();
      ego_pub.publish(sample_detection_frame(tick, "cav1"));
      published.push_back({0, "v2x/ego_detections", 0, 0, sample_detection_frame(tick, "cav1")});
      map_pub.publish(sample<msg::RiskMap>(tick));
      published.push_back({0, "v2x/risk_map", 0, 0, sample<msg::RiskMap>(tick)});
      a.spin_until_idle();
      sim.advance_s(0.1);
    }
    EXPECT_EQ(recorder.ticks(), 5U);
    EXPECT_EQ(recorder.messages(), published.size());
    EXPECT_TRUE(recorder.error().empty());
    std::uint64_t clocks = 0;
    for (const auto& c : recorder.counts()) {
      if (c.topic.topic == "v2x/clock") clocks = c.messages;
    }
    EXPECT_EQ(clocks, 5U);
    ASSERT_TRUE(w->close()) << w->error();
  }
  auto r = open(path);
  ASSERT_TRUE(r);
  auto recorded = r->read_all();
  ASSERT_TRUE(recorded.ok()) << recorded.error();
  ASSERT_EQ(recorded->size(), published.size());
  for (std::size_t i = 0; i < published.size(); ++i) {
    EXPECT_EQ((*recorded)[i].topic, published[i].topic) << i;
    EXPECT_TRUE((*recorded)[i].message == published[i].message) << i;
  }
  for (std::size_t i = 1; i < recorded->size(); ++i) {
    EXPECT_GE((*recorded)[i].receive_time_ns, (*recorded)[i - 1].receive_time_ns);
    EXPECT_GT((*recorded)[i].receive_time_ns, 1'600'000'000'000'000'000LL) << "wall time";
  }

  SimClock other;
  bus::InProcessBus b(other);
  Collector collector(b, topics);
  auto replayer = eval::Replayer::create(b, *r, {.speed = 0.0});
  ASSERT_TRUE(replayer.ok()) << replayer.error();
  EXPECT_EQ((*replayer)->matched(), (std::pair<std::size_t, std::size_t>{5, 5}));
  std::size_t replayed = 0;
  auto n = (*replayer)->run({}, [&](const RecordedMessage&) {
    if (++replayed % 2 == 0) b.spin_until_idle();  // keep within the collector's depth
  });
  ASSERT_TRUE(n.ok()) << n.error();
  EXPECT_EQ(*n, published.size());
  b.spin_until_idle();
  ASSERT_EQ(collector.seen.size(), published.size());
  for (std::size_t i = 0; i < published.size(); ++i) {
    EXPECT_EQ(collector.seen[i].topic, published[i].topic) << i;
    EXPECT_TRUE(collector.seen[i].message == published[i].message) << i;
  }
  for (const auto& c : (*replayer)->counts()) EXPECT_EQ(c.failed, 0U) << c.topic.topic;
}

TEST_F(RecorderTest, ReplayKeepsTheRelativeTimingScaledBySpeed) {
  const auto path = file("timing.db");
  {
    auto w = make_writer(path);
    for (int i = 0; i <= 4; ++i)
      ASSERT_TRUE(w->write("v2x/clock", msg::Clock{i, static_cast<std::uint64_t>(i)},
                           i * 100'000'000LL, 0));  // 0.4 s in all
  }
  auto r = open(path);
  bus::InProcessBus b;
  auto replayer = eval::Replayer::create(b, *r, {.speed = 4.0});
  ASSERT_TRUE(replayer.ok());
  std::vector<std::chrono::steady_clock::time_point> at;
  auto n = (*replayer)->run(
      {}, [&](const RecordedMessage&) { at.push_back(std::chrono::steady_clock::now()); });
  ASSERT_TRUE(n.ok());
  ASSERT_EQ(at.size(), 5U);
  const auto span = at.back() - at.front();
  EXPECT_GE(span, 95ms) << "0.4 s at 4x is 0.1 s";
  EXPECT_LT(span, 2s);
  for (std::size_t i = 1; i < at.size(); ++i) EXPECT_GE(at[i] - at[0], 25ms * i - 1ms);

  // keep_going stops a replay early.
  auto stopped = eval::Replayer::create(b, *r, {.speed = 0.01});
  ASSERT_TRUE(stopped.ok());
  int asked = 0;
  auto m = (*stopped)->run([&] { return ++asked < 3; });
  ASSERT_TRUE(m.ok());
  EXPECT_EQ(*m, 1U);
}

TEST_F(RecorderTest, RecorderStopsAfterMaxTicks) {
  const auto path = file("max.db");
  SimClock sim;
  bus::InProcessBus a(sim);
  auto w = make_writer(path);
  eval::Recorder recorder(a, *w, eval::default_recorded_topics(), {.max_ticks = 2});
  auto clock_pub = a.advertise<msg::Clock>("v2x/clock", bus::QoS::reliable());
  auto status_pub = a.advertise<msg::Status>("v2x/status", bus::QoS::reliable());
  for (std::uint64_t tick = 1; tick <= 4; ++tick) {
    clock_pub.publish({0, tick});
    clock_pub.publish({0, tick});  // re-sent
    status_pub.publish(sample_status(static_cast<int>(tick)));
    a.spin_until_idle();
  }
  EXPECT_TRUE(recorder.finished());
  EXPECT_EQ(recorder.ticks(), 2U);
  EXPECT_EQ(recorder.messages(), 6U);
  ASSERT_TRUE(w->close());
  EXPECT_EQ(query_int(path, "SELECT max(tick) FROM clock"), 2);
}

// A recorder config's metadata entries land in run_metadata (a value may hold '='); a
// malformed entry or one of the recorder's own keys is refused naming it.
TEST(RecordConfigMetadata, EntriesAreCheckedAndStored) {
  eval::RecordConfig c;
  c.output = "run.db";
  c.metadata = {"perception=v2x", "run_config={\"a\": \"x=y\"}"};
  EXPECT_EQ(eval::validate(c), std::nullopt);
  const eval::RunMetadata meta = eval::process_metadata("cooperrisk test", "cyclone", c, 7);
  EXPECT_EQ(meta.extra.at("perception"), "v2x");
  EXPECT_EQ(meta.extra.at("run_config"), "{\"a\": \"x=y\"}");
  EXPECT_EQ(meta.extra.at("dds_domain"), "7");
  for (const char* bad : {"no_equals_sign", "=value", "bad key=1"}) {
    c.metadata = {bad};
    const auto e = eval::validate(c);
    ASSERT_TRUE(e.has_value()) << bad;
    EXPECT_NE(e->find(bad), std::string::npos) << *e;
  }
  c.metadata = {"scenario=t_junction"};
  ASSERT_TRUE(eval::validate(c).has_value());
  EXPECT_NE(eval::validate(c)->find("scenario:"), std::string::npos);
  c.metadata = {"closed_cleanly=1"};
  EXPECT_TRUE(eval::validate(c).has_value());
}

TEST(RecordingSchema, ParsesMessageTypeNames) {
  msg::MessageType t{};
  EXPECT_TRUE(eval::parse_message_type("v2x::RiskMap", t));
  EXPECT_EQ(t, msg::MessageType::kRiskMap);
  EXPECT_TRUE(eval::parse_message_type("GroundTruth", t));
  EXPECT_EQ(t, msg::MessageType::kGroundTruth);
  EXPECT_TRUE(eval::parse_message_type("detection_frame", t));
  EXPECT_EQ(t, msg::MessageType::kDetectionFrame);
  EXPECT_FALSE(eval::parse_message_type("Bogus", t));
}

}  // namespace
}  // namespace cooperrisk::test
