// cooperrisk_experiment: run configs, the metrics row, a run rebuilt from its recording
// (against the live run it recorded), and the sweep grid.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

#include "cooperrisk/core/config.hpp"
#include "cooperrisk/eval/recorded_run.hpp"
#include "cooperrisk/eval/recorder.hpp"
#include "cooperrisk/eval/run_config.hpp"
#include "cooperrisk/eval/run_metrics.hpp"
#include "cooperrisk/eval/sweep.hpp"

namespace cooperrisk::eval {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() /
                     ("cooperrisk_experiment_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }

// Every key of `a` equals the same key of `b` (numbers within 1e-9 relative), but `skip`.
void expect_same_row(const nlohmann::json& a, const nlohmann::json& b,
                     const std::vector<std::string>& skip) {
  ASSERT_TRUE(a.is_object() && b.is_object());
  for (const auto& [key, value] : a.items()) {
    if (std::find(skip.begin(), skip.end(), key) != skip.end()) continue;
    ASSERT_TRUE(b.contains(key)) << key;
    if (value.is_number_float()) {
      ASSERT_TRUE(b[key].is_number()) << key;
      EXPECT_NEAR(value.get<double>(), b[key].get<double>(),
                  1e-9 * std::max(1.0, std::abs(value.get<double>())))
          << key;
    } else if (value.is_object()) {
      expect_same_row(value, b[key], {});
    } else {
      EXPECT_EQ(value, b[key]) << key;
    }
  }
  EXPECT_EQ(a.size(), b.size());
}

// A short run of the shipped T-junction with planners, recorded in-process.
struct RecordedLiveRun {
  PlanningResult live;
  RunLabels labels;
  fs::path recording;
};

const RecordedLiveRun& recorded_live_run() {
  static const RecordedLiveRun run = [] {
    RecordedLiveRun r;
    RunConfig c;
    c.duration_s = 5.0;
    c.snapshot_time_s = 2.0;
    const auto scenario = config::load_file<sim::ScenarioConfig>(fs::path(COOPERRISK_DEPLOY_DIR) /
                                                                 "scenarios/t_junction.yaml");
    PlanningSettings s = planning_settings(c, scenario);
    r.labels = {s.pipeline.scenario.name, "v2x", c.predictor, {}, 0.0};
    for (const PlannerVariant& v : s.variants) r.labels.variants.push_back(v.name);
    r.recording = temp_dir("live") / "run.db";
    SystemClock clock;
    RunMetadata meta;
    meta.tool_version = "test";
    meta.bus_kind = "inproc";
    meta.extra = run_metadata_of(r.labels, false, nlohmann::json::object());
    auto writer = RecordingWriter::create(r.recording.string(), meta, clock);
    EXPECT_TRUE(writer) << writer.error();
    s.observe = [&](bus::Bus& bus) -> std::shared_ptr<void> {
      std::vector<RecordedTopic> topics = default_recorded_topics();
      topics.push_back({variant_plan_topic(s.variants, 1), msg::MessageType::kPlan});
      return std::make_shared<Recorder>(bus, **writer, topics);
    };
    r.live = run_planning(s);
    EXPECT_TRUE((*writer)->close()) << (*writer)->error();
    return r;
  }();
  return run;
}

TEST(RecordedRun, MetricsFromTheRecordingEqualTheLiveRunsMetrics) {
  const RecordedLiveRun& live = recorded_live_run();
  const nlohmann::json live_row = run_metrics_row(live.labels, live.live, nullptr);
  // The live run has everything the row scores: otherwise equality would prove little.
  ASSERT_TRUE(live_row["ap50"].is_number());
  ASSERT_TRUE(live_row["min_ade"].is_number());
  ASSERT_TRUE(live_row["cr"].is_number());
  ASSERT_TRUE(live_row["cr_risk_blind"].is_number());
  ASSERT_GT(live_row["plans"].get<std::size_t>(), 40U);
  ASSERT_FALSE(live_row["latency_ms"].empty());

  auto rebuilt = load_recorded_run(live.recording.string());
  ASSERT_TRUE(rebuilt) << rebuilt.error();
  EXPECT_EQ(rebuilt->labels.variants, live.labels.variants);
  EXPECT_EQ(rebuilt->labels.scenario, live.labels.scenario);
  EXPECT_EQ(rebuilt->unmatched_views, 0U);
  EXPECT_EQ(rebuilt->result.truth.size(), live.live.truth.size());
  const nlohmann::json row = run_metrics_row(rebuilt->labels, rebuilt->result, nullptr);
  expect_same_row(live_row, row, {"wall_s"});
  // The closed-loop keys come from the same truth either way.
  const nlohmann::json live_driven = run_metrics_row(live.labels, live.live, &live.live);
  const nlohmann::json driven = run_metrics_row(rebuilt->labels, rebuilt->result, &rebuilt->result);
  EXPECT_EQ(live_driven["closed_loop_collisions"], driven["closed_loop_collisions"]);
  EXPECT_EQ(live_driven["progress_m"], driven["progress_m"]);
}

TEST(RecordedRun, ReceiveOrderAcrossTopicsDoesNotChangeTheMetrics) {
  // A replay over DDS interleaves topics differently (ordering is per instance only):
  // shuffle the receive times across topics, keeping each topic's own order.
  const RecordedLiveRun& live = recorded_live_run();
  auto reader = RecordingReader::open(live.recording.string());
  ASSERT_TRUE(reader) << reader.error();
  auto messages = (*reader)->read_all();
  ASSERT_TRUE(messages) << messages.error();
  std::map<std::string, std::vector<std::int64_t>> times;
  for (const RecordedMessage& m : *messages) times[m.topic].push_back(m.receive_time_ns);
  std::mt19937 rng(7);
  std::map<std::string, std::size_t> next;
  for (auto& [topic, t] : times) {
    for (auto& x : t) x += static_cast<std::int64_t>(rng() % 400'000'000);  // up to 0.4 s late
    std::sort(t.begin(), t.end());
  }
  for (RecordedMessage& m : *messages) m.receive_time_ns = times[m.topic][next[m.topic]++];
  const RecordedRun original = rebuild_run(*(*reader)->read_all(), (*reader)->metadata());
  const RecordedRun shuffled = rebuild_run(*messages, (*reader)->metadata());
  const nlohmann::json a = run_metrics_row(original.labels, original.result, nullptr);
  const nlohmann::json b = run_metrics_row(shuffled.labels, shuffled.result, nullptr);
  // Stage latencies are means over reports in receive order: equal up to rounding.
  expect_same_row(a, b, {"wall_s"});
}

TEST(RecordedRun, AForeignOrEmptyFileGetsAClearError) {
  const fs::path d = temp_dir("foreign");
  write(d / "notes.db", "not a database at all, just text\n");
  auto r = load_recorded_run((d / "notes.db").string());
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().find("notes.db"), std::string::npos) << r.error();
  EXPECT_NE(r.error().find("not a SQLite database"), std::string::npos) << r.error();

  // A valid recording without ground truth: nothing to score against.
  SystemClock clock;
  {
    auto w = RecordingWriter::create((d / "empty.db").string(), RunMetadata{}, clock);
    ASSERT_TRUE(w) << w.error();
    ASSERT_TRUE((*w)->close());
  }
  auto e = load_recorded_run((d / "empty.db").string());
  ASSERT_FALSE(e);
  EXPECT_NE(e.error().find("no ground truth"), std::string::npos) << e.error();
}

TEST(RunMetricsRow, NoPlannersGiveNullCrNeverZero) {
  PlanningResult empty;
  const nlohmann::json row =
      run_metrics_row({"s", "v2x", "map", {"risk_aware"}, 0.0}, empty, nullptr);
  EXPECT_TRUE(row["cr"].is_null());
  EXPECT_TRUE(row["ap50"].is_null());
  EXPECT_TRUE(row["min_ade"].is_null());
  EXPECT_TRUE(row["epa"].is_null());
  EXPECT_EQ(row["frames"], 0);
  for (const char* key : {"scenario", "perception", "predictor", "frames", "ap50", "min_ade",
                          "min_fde", "epa", "tor", "cr"})
    EXPECT_TRUE(row.contains(key)) << key;
}

TEST(RunConfig, LoadsRelativeScenarioAndRejectsBadValuesNamingTheKey) {
  const fs::path d = temp_dir("config");
  write(d / "run.yaml", "scenario: ../scenarios/x.yaml\nduration_s: 4\npredictor: cv\n");
  const RunConfig c = load_run_config(d / "run.yaml");
  EXPECT_EQ(fs::path(c.scenario), (d.parent_path() / "scenarios/x.yaml").lexically_normal());
  EXPECT_EQ(c.predictor, "cv");
  EXPECT_DOUBLE_EQ(c.duration_s, 4.0);

  write(d / "typo.yaml", "duration: 4\n");
  try {
    (void)load_run_config(d / "typo.yaml");
    FAIL() << "unknown key accepted";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("duration_s"), std::string::npos) << e.what();
  }
  write(d / "predictor.yaml", "predictor: oracle\n");
  try {
    (void)load_run_config(d / "predictor.yaml");
    FAIL() << "unknown predictor accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("predictor: unknown predictor 'oracle'"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("predictor.yaml"), std::string::npos) << e.what();
  }
  write(d / "loop.yaml", "planning: false\nclosed_loop: true\n");
  EXPECT_THROW((void)load_run_config(d / "loop.yaml"), std::invalid_argument);
  write(d / "long.yaml", "duration_s: 0\n");
  EXPECT_THROW((void)load_run_config(d / "long.yaml"), std::invalid_argument);
}

// Every shipped experiment file loads: run configs as run configs, sweep files (those
// with table1 / figure4) as sweeps whose runs expand.
TEST(RunConfig, EveryShippedExperimentLoads) {
  int runs = 0;
  int sweeps = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(COOPERRISK_DEPLOY_DIR) / "experiments")) {
    if (entry.path().extension() != ".yaml") continue;
    std::ifstream in(entry.path());
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    SCOPED_TRACE(entry.path().string());
    if (text.find("\ntable1:") != std::string::npos || text.find("\nfigure4:") != std::string::npos) {
      RunConfig base;
      const SweepConfig sweep = load_sweep_config(entry.path(), base);
      EXPECT_FALSE(expand_sweep(sweep, base).empty());
      ++sweeps;
    } else {
      EXPECT_NO_THROW((void)load_run_config(entry.path()));
      ++runs;
    }
  }
  EXPECT_GE(runs, 4);
  EXPECT_GE(sweeps, 3);
}

TEST(RunConfig, PlanningSettingsCarryEveryChoice) {
  RunConfig c;
  c.seed = 42;
  c.perception = PerceptionMode::kSingle;
  c.predictor = "cv";
  c.link.latency_fixed_s = 0.3;
  c.mpc.risk_weight = 7.0;
  c.planning = false;
  sim::ScenarioConfig scenario;
  scenario.seed = 1;
  const PlanningSettings s = planning_settings(c, scenario);
  EXPECT_EQ(s.pipeline.scenario.seed, 42U);
  EXPECT_EQ(s.perception, PerceptionMode::kSingle);
  EXPECT_EQ(s.predictor, "cv");
  EXPECT_DOUBLE_EQ(s.pipeline.link.latency_fixed_s, 0.3);
  EXPECT_DOUBLE_EQ(s.planner.mpc.risk_weight, 7.0);
  EXPECT_TRUE(s.variants.empty());
}

TEST(Sweep, ExpandsTable1AndSharesTheNoiseFreeFigure4Run) {
  SweepConfig sweep;
  sweep.table1.perception = {PerceptionMode::kV2x, PerceptionMode::kGroundTruth};
  sweep.table1.predictors = {"cv", "map"};
  sweep.figure4.predictors = {"map"};
  sweep.figure4.position_noise_m = {0.0, 0.5};
  sweep.figure4.heading_noise_deg = {0.0, 1.0};
  sweep.figure4.delay_s = {0.0, 0.2, 0.4};
  RunConfig base;
  base.link.latency_fixed_s = 0.1;  // the Figure-4 runs set every impairment themselves
  const std::vector<SweepRun> runs = expand_sweep(sweep, base);
  // 2 x 2 Table-1 runs + (1 shared clean run + 1 + 1 + 2) Figure-4 runs.
  ASSERT_EQ(runs.size(), 4U + 5U);
  EXPECT_EQ(runs[0].id, "table1_v2x_cv");
  EXPECT_EQ(runs[3].id, "table1_gt_map");
  EXPECT_EQ(runs[3].config.perception, PerceptionMode::kGroundTruth);
  EXPECT_TRUE(runs[3].config.planning);
  const SweepRun& clean = runs[4];
  EXPECT_EQ(clean.id, "figure4_position_noise_m_0_map");
  ASSERT_EQ(clean.points.size(), 3U);  // one point on each curve
  EXPECT_DOUBLE_EQ(clean.config.link.latency_fixed_s, 0.0);
  EXPECT_FALSE(clean.config.planning);
  const SweepRun& delayed = runs[8];
  EXPECT_EQ(delayed.id, "figure4_delay_s_0.4_map");
  EXPECT_DOUBLE_EQ(delayed.config.link.latency_fixed_s, 0.4);
  EXPECT_DOUBLE_EQ(delayed.config.link.position_noise_m, 0.0);
  EXPECT_DOUBLE_EQ(delayed.config.link.heading_noise_deg, 0.0);
  std::set<std::string> ids;
  for (const SweepRun& r : runs) ids.insert(r.id);
  EXPECT_EQ(ids.size(), runs.size());
}

TEST(Sweep, RejectsUnknownPredictorsAndNegativeLevels) {
  SweepConfig sweep;
  sweep.table1.predictors = {"map", "nope"};
  try {
    (void)expand_sweep(sweep, RunConfig{});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("nope"), std::string::npos) << e.what();
  }
  SweepConfig negative;
  negative.table1.perception.clear();
  negative.figure4.delay_s = {0.1, -0.1};
  try {
    (void)expand_sweep(negative, RunConfig{});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("figure4.delay_s"), std::string::npos) << e.what();
  }
}

TEST(Sweep, CsvKeepsFailuresAndNullsVisible) {
  SweepConfig sweep;
  sweep.table1.perception = {PerceptionMode::kV2x};
  sweep.table1.predictors = {"cv", "map"};
  sweep.figure4.predictors = {"cv"};
  sweep.figure4.position_noise_m = {0.0, 1.0};
  sweep.figure4.heading_noise_deg = {};
  sweep.figure4.delay_s = {};
  const std::vector<SweepRun> runs = expand_sweep(sweep, RunConfig{});
  ASSERT_EQ(runs.size(), 4U);
  std::vector<SweepOutcome> out(runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) out[i].run = &runs[i];
  out[0].row = {{"ap50", 0.5}, {"min_ade", 1.25}, {"epa", 0.25}, {"cr", nullptr}, {"frames", 60}};
  out[1].error = "exit 1: predictor, weights missing";
  out[2].row = {{"epa", 0.4}};
  out[3].row = {{"epa", 0.1}};
  EXPECT_EQ(table1_csv(out),
            "perception,predictor,ap50,min_ade,min_fde,epa,tor,cr,cr_risk_blind,frames,status\n"
            "v2x,cv,0.5,1.25,,0.25,,,,60,ok\n"
            "v2x,map,,,,,,,,,\"exit 1: predictor, weights missing\"\n");
  EXPECT_EQ(figure4_csv(out),
            "axis,level,predictor,epa,min_ade,min_fde,ap50,tor,status\n"
            "position_noise_m,0,cv,0.4,,,,,ok\n"
            "position_noise_m,1,cv,0.1,,,,,ok\n");
  const std::string md = table1_markdown(out);
  EXPECT_NE(md.find("| v2x | cv | 50.0 | 1.25 | - | 0.250 | - | - | - |"), std::string::npos) << md;
  EXPECT_NE(md.find("failed: exit 1"), std::string::npos) << md;
}

}  // namespace
}  // namespace cooperrisk::eval
