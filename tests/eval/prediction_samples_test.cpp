// Prediction samples: hand-built recordings (history and future grids, exclusions, ego
// and scene frames), then real worlds: the NGSIM CommonRoad sample, the same recording as
// a tracks CSV, a generated scenario, and bad files.
#include "cooperrisk/eval/prediction_samples.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "../io/temp_dir.hpp"
#include "cooperrisk/core/config.hpp"
#include "cooperrisk/io/commonroad.hpp"
#include "cooperrisk/io/tracks_csv.hpp"

namespace cooperrisk::eval {
namespace {

constexpr double kTol = 1e-9;
constexpr std::int64_t kTickNs = 100'000'000;  // 10 Hz
const std::string kDeploy = COOPERRISK_DEPLOY_DIR;
const std::string kCommonRoadSample = kDeploy + "/data/commonroad/USA_Peach-4_8_T-1.xml";

// An object moving at (vx, vy) from (x0, y0) at time 0, recorded from tick `first` to
// tick `last` (inclusive) at 10 Hz.
ObjectTrack moving(std::uint32_t id, int first, int last, double x0, double y0, double vx,
                   double vy) {
  ObjectTrack o;
  o.object_id = id;
  o.object_class = msg::ObjectClass::kCar;
  o.length_m = 4.0;
  o.width_m = 2.0;
  o.height_m = 1.5;
  for (int k = first; k <= last; ++k) {
    const double t = k * 0.1;
    o.states.push_back({k * kTickNs, x0 + vx * t, y0 + vy * t, std::atan2(vy, vx), vx, vy});
  }
  return o;
}

WorldRecording recording_of(std::vector<ObjectTrack> objects, int last_tick = 60) {
  WorldRecording r;
  for (int k = 0; k <= last_tick; ++k) r.tick_stamps_ns.push_back(k * kTickNs);
  r.objects = std::move(objects);
  return r;
}

CavTrack parked_cav(std::string id, std::uint32_t object_id, double x, double y, double yaw) {
  CavTrack c{std::move(id), object_id, {}};
  for (int k = 0; k <= 60; ++k) c.poses.push_back({k * kTickNs, x, y, yaw, 0.0, 0.0});
  return c;
}

const msg::TrackedObject* find(const PredictionSample& s, std::uint32_t id) {
  for (const auto& o : s.objects) {
    if (o.track_id == id) return &o;
  }
  return nullptr;
}

TEST(PredictionSamples, HistoryFiveStatesHalfASecondApartFutureSixSteps) {
  // 6 s at 10 Hz: sample times 2.0, 2.5 and 3.0 (3.0 + 3.0 = the last tick).
  const SampleSet set = make_samples(recording_of({moving(1, 0, 60, 0, 0, 10, 0)}));
  ASSERT_TRUE(set.ok()) << set.error;
  ASSERT_EQ(set.samples.size(), 3U);
  for (std::size_t n = 0; n < 3; ++n) {
    const PredictionSample& s = set.samples[n];
    EXPECT_NEAR(s.t_s, 2.0 + 0.5 * static_cast<double>(n), kTol);
    EXPECT_EQ(s.ego_id, kSceneFrameId);
    ASSERT_EQ(s.objects.size(), 1U);
    const msg::TrackedObject& o = s.objects[0];
    ASSERT_EQ(o.history.size(), 5U);
    for (std::size_t k = 0; k < 5; ++k) {
      EXPECT_EQ(o.history[k].stamp_ns, s.stamp_ns - static_cast<std::int64_t>(4 - k) * 500'000'000);
    }
    EXPECT_NEAR(o.history[4].x_m, o.box.x_m, kTol);
    EXPECT_NEAR(o.history[4].x_m - o.history[3].x_m, 5.0, 1e-9);  // 10 m/s over 0.5 s
    const GroundTruthFuture& f = s.futures[0];
    EXPECT_EQ(f.object_id, 1U);
    ASSERT_EQ(f.steps.size(), 6U);
    for (std::size_t k = 0; k < 6; ++k) {
      EXPECT_NEAR(f.steps[k].t_s, 0.5 * static_cast<double>(k + 1), kTol);
      EXPECT_NEAR(f.steps[k].x_m - o.box.x_m, 5.0 * static_cast<double>(k + 1), 1e-9);
      EXPECT_TRUE(f.steps[k].valid);
    }
    EXPECT_NEAR(o.vx_mps, 10.0, kTol);
    EXPECT_FLOAT_EQ(o.score, 1.0F);
    EXPECT_NEAR(o.box.length_m, 4.0, kTol);
  }
}

TEST(PredictionSamples, ObjectsWithoutEnoughHistoryOrFutureAreExcluded) {
  WorldRecording r = recording_of({
      moving(1, 0, 60, 0, 0, 1, 0),    // always in
      moving(2, 10, 60, 0, 5, 1, 0),   // from 1.0 s: history only from t = 3.0
      moving(3, 0, 55, 0, 10, 1, 0),   // until 5.5 s: future only up to t = 2.5
      moving(4, 0, 60, 500, 0, 1, 0),  // far outside the range of cav1 at the origin
  });
  r.cavs = {parked_cav("cav1", 99, 0, 0, 0)};
  const SampleSet set = make_samples(r);
  ASSERT_EQ(set.samples.size(), 3U);
  const auto ids = [](const PredictionSample& s) {
    std::vector<std::uint32_t> out;
    for (const auto& o : s.objects) out.push_back(o.track_id);
    return out;
  };
  EXPECT_EQ(ids(set.samples[0]), (std::vector<std::uint32_t>{1, 3}));
  EXPECT_EQ(ids(set.samples[1]), (std::vector<std::uint32_t>{1, 3}));
  EXPECT_EQ(ids(set.samples[2]), (std::vector<std::uint32_t>{1, 2}));
  EXPECT_EQ(set.excluded_short, 3U);         // 2 at 2.0 and 2.5, 3 at 3.0
  EXPECT_EQ(set.excluded_out_of_range, 3U);  // 4 at every time
}

TEST(PredictionSamples, AnObjectThatLeftTheDataForAWhileIsExcluded) {
  ObjectTrack gappy = moving(1, 0, 60, 0, 0, 1, 0);
  gappy.states.erase(gappy.states.begin() + 30, gappy.states.begin() + 33);  // 3.0-3.2 s
  const SampleSet set = make_samples(recording_of({gappy}));
  for (const PredictionSample& s : set.samples) EXPECT_TRUE(s.objects.empty()) << s.t_s;
}

TEST(PredictionSamples, EgoFrameIsTheFirstCavAndItsObjectIsNotASample) {
  // cav1 parked at (10, 5) facing north (+y); object 1 at (10, 25) + (1 m/s east) t.
  WorldRecording r = recording_of({moving(1, 0, 60, 10, 25, 1, 0), moving(7, 0, 60, 10, 5, 0, 0)});
  r.cavs = {parked_cav("cav1", 7, 10, 5, std::numbers::pi / 2), parked_cav("cav2", 99, 0, 0, 0)};
  const SampleSet set = make_samples(r);
  ASSERT_EQ(set.samples.size(), 3U);
  const PredictionSample& s = set.samples[0];
  EXPECT_EQ(s.ego_id, "cav1");
  EXPECT_NEAR(s.ego_pose.yaw_rad, std::numbers::pi / 2, kTol);
  ASSERT_EQ(s.objects.size(), 1U);  // not object 7, the ego itself
  // At t = 2: world (12, 25) is 20 m ahead and 2 m to the right: ego (20, -2).
  const msg::TrackedObject& o = s.objects[0];
  EXPECT_NEAR(o.box.x_m, 20.0, 1e-9);
  EXPECT_NEAR(o.box.y_m, -2.0, 1e-9);
  EXPECT_NEAR(o.box.yaw_rad, -std::numbers::pi / 2, 1e-9);
  EXPECT_NEAR(o.vx_mps, 0.0, 1e-9);  // east = the ego's right
  EXPECT_NEAR(o.vy_mps, -1.0, 1e-9);
  EXPECT_NEAR(o.history[0].y_m, 0.0, 1e-9);  // t = 0: world (10, 25)
  EXPECT_NEAR(s.futures[0].steps[5].y_m, -5.0, 1e-9);

  SampleConfig named;
  named.ego_id = "cav2";
  EXPECT_EQ(make_samples(r, named).samples[0].ego_id, "cav2");
  named.ego_id = "nobody";
  EXPECT_EQ(make_samples(r, named).samples[0].ego_id, kSceneFrameId);
}

TEST(PredictionSamples, SceneFrameIsCentredOnTheRecordedPositions) {
  const SampleSet set =
      make_samples(recording_of({moving(1, 0, 60, -10, 4, 0, 0), moving(2, 0, 60, 30, -6, 0, 0)}));
  const PredictionSample& s = set.samples[0];
  EXPECT_NEAR(s.ego_pose.x_m, 10.0, kTol);
  EXPECT_NEAR(s.ego_pose.y_m, -1.0, kTol);
  EXPECT_NEAR(s.ego_pose.yaw_rad, 0.0, kTol);
  ASSERT_NE(find(s, 1), nullptr);
  EXPECT_NEAR(find(s, 1)->box.x_m, -20.0, kTol);
  EXPECT_NEAR(find(s, 2)->box.y_m, -5.0, kTol);
}

TEST(PredictionSamples, ConfigurablePeriodsAndBadValues) {
  SampleConfig c;
  c.sample_period_s = 1.0;
  c.future_steps = 3;
  const SampleSet set = make_samples(recording_of({moving(1, 0, 60, 0, 0, 1, 0)}), c);
  ASSERT_EQ(set.samples.size(), 3U);  // 2, 3, 4 (4 + 1.5 <= 6)
  EXPECT_EQ(set.samples[0].futures[0].steps.size(), 3U);
  c.sample_period_s = 0.0;
  EXPECT_NE(make_samples(recording_of({}), c).error.find("sample_period_s"), std::string::npos);
  c = {};
  c.world_rate_hz = -1;
  EXPECT_NE(make_samples(recording_of({}), c).error.find("world_rate_hz"), std::string::npos);
}

std::unique_ptr<sim::WorldSource> world_of(const sim::ScenarioConfig& config,
                                           const std::string& path) {
  std::string error;
  auto world = sim::make_world(config, path, &error);
  EXPECT_NE(world, nullptr) << error;
  return world;
}

TEST(PredictionSamplesWorlds, CommonRoadScenarioYieldsSamplesInTheCavFrame) {
  const std::string file = kDeploy + "/scenarios/commonroad_peachtree.yaml";
  const auto config = config::load_file<sim::ScenarioConfig>(file);
  auto world = world_of(config, file);
  ASSERT_NE(world, nullptr);
  const SampleSet set = extract_samples(*world, config.duration_s);
  ASSERT_TRUE(set.ok()) << set.error;
  ASSERT_FALSE(set.samples.empty());
  std::size_t objects = 0;
  for (const PredictionSample& s : set.samples) {
    EXPECT_EQ(s.ego_id, "cav1");
    EXPECT_EQ(s.objects.size(), s.futures.size());
    for (const auto& o : s.objects) {
      EXPECT_NE(o.track_id, 560U);  // cav1's own vehicle
      EXPECT_EQ(o.history.size(), 5U);
    }
    objects += s.objects.size();
  }
  EXPECT_GT(objects, 0U);
}

TEST(PredictionSamplesWorlds, CommonRoadFileAndTheSameTracksCsvGiveTheSameSamples) {
  const auto cr_config = replay_scenario(sim::WorldKind::kCommonRoad, kCommonRoadSample);
  auto cr_world = world_of(cr_config, kCommonRoadSample);
  ASSERT_NE(cr_world, nullptr);
  const SampleSet from_xml = extract_samples(*cr_world, std::numeric_limits<double>::infinity());
  ASSERT_TRUE(from_xml.ok()) << from_xml.error;
  ASSERT_FALSE(from_xml.samples.empty());
  EXPECT_EQ(from_xml.samples[0].ego_id, kSceneFrameId);
  EXPECT_NE(cr_world->lane_graph(), nullptr);

  const auto scenario = io::read_commonroad_file(kCommonRoadSample);
  ASSERT_TRUE(scenario.ok()) << scenario.error;
  io::test::TempDir dir;
  const std::string csv = (dir.path() / "peachtree.csv").string();
  ASSERT_TRUE(io::write_tracks_csv_file(csv, io::tracks_from_commonroad(*scenario.value)).ok());
  std::string error;
  const auto scenes = tracks_csv_scenes(csv, &error);
  ASSERT_EQ(scenes.size(), 1U) << error;
  auto csv_world = world_of(replay_scenario(sim::WorldKind::kTracksCsv, csv, scenes[0]), csv);
  ASSERT_NE(csv_world, nullptr);
  const SampleSet from_csv = extract_samples(*csv_world, std::numeric_limits<double>::infinity());
  ASSERT_TRUE(from_csv.ok()) << from_csv.error;
  ASSERT_EQ(from_csv.samples.size(), from_xml.samples.size());
  for (std::size_t n = 0; n < from_xml.samples.size(); ++n) {
    const auto& a = from_xml.samples[n];
    const auto& b = from_csv.samples[n];
    ASSERT_EQ(a.objects.size(), b.objects.size());
    for (std::size_t i = 0; i < a.objects.size(); ++i) {
      EXPECT_EQ(a.objects[i].track_id, b.objects[i].track_id);
      EXPECT_NEAR(a.futures[i].steps[5].x_m, b.futures[i].steps[5].x_m, 1e-6);
    }
  }
}

TEST(PredictionSamplesWorlds, GeneratedScenarioYieldsSamples) {
  const std::string file = kDeploy + "/scenarios/t_junction.yaml";
  auto config = config::load_file<sim::ScenarioConfig>(file);
  config.warmup_s = 20.0;
  auto world = world_of(config, file);
  ASSERT_NE(world, nullptr);
  const SampleSet set = extract_samples(*world, 8.0);
  ASSERT_TRUE(set.ok()) << set.error;
  ASSERT_EQ(set.samples.size(), 7U);  // 2.0 ... 5.0
  EXPECT_EQ(set.samples[0].ego_id, "cav1");
  std::size_t objects = 0;
  for (const auto& s : set.samples) objects += s.objects.size();
  EXPECT_GT(objects, 0U);
}

TEST(PredictionSamplesWorlds, EndlessWorldNeedsADuration) {
  const std::string file = kDeploy + "/scenarios/t_junction.yaml";
  auto config = config::load_file<sim::ScenarioConfig>(file);
  config.warmup_s = 0.0;
  auto world = world_of(config, file);
  ASSERT_NE(world, nullptr);
  const SampleSet set = extract_samples(*world, std::numeric_limits<double>::infinity());
  EXPECT_NE(set.error.find("duration"), std::string::npos) << set.error;
}

TEST(PredictionSamplesWorlds, BadFilesGiveErrorsNamingTheFile) {
  io::test::TempDir dir;
  const std::string csv =
      dir.write("broken.csv", std::string(io::kTracksCsvHeader) + "\ns,1,0.0,car,abc,0,0,0,4,2\n");
  std::string error;
  EXPECT_TRUE(tracks_csv_scenes(csv, &error).empty());
  EXPECT_NE(error.find("broken.csv:2"), std::string::npos) << error;
  EXPECT_NE(error.find("x_m"), std::string::npos) << error;

  const std::string xml = dir.write("broken.xml", "<commonRoad><obstacle");
  error.clear();
  EXPECT_EQ(sim::make_world(replay_scenario(sim::WorldKind::kCommonRoad, xml), xml, &error),
            nullptr);
  EXPECT_NE(error.find("broken.xml"), std::string::npos) << error;

  const std::string missing = (dir.path() / "nope.xml").string();
  error.clear();
  EXPECT_EQ(sim::make_world(replay_scenario(sim::WorldKind::kCommonRoad, missing), missing, &error),
            nullptr);
  EXPECT_NE(error.find("nope.xml"), std::string::npos) << error;

  const std::string empty = dir.write("empty.csv", std::string(io::kTracksCsvHeader) + "\n");
  error.clear();
  EXPECT_TRUE(tracks_csv_scenes(empty, &error).empty());
  EXPECT_NE(error.find("no rows"), std::string::npos) << error;
}

}  // namespace
}  // namespace cooperrisk::eval
