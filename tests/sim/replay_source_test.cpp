// Tests of the replay world sources: the real CommonRoad sample (values read off the XML),
// a tracks CSV and an OPV2V scenario written here, with hand-computed expectations.
#include "cooperrisk/sim/replay_source.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "../io/temp_dir.hpp"
#include "cooperrisk/core/config.hpp"
#include "cooperrisk/io/commonroad.hpp"
#include "cooperrisk/io/opv2v.hpp"
#include "cooperrisk/io/tracks_csv.hpp"

namespace cooperrisk::sim {
namespace {

constexpr double kTol = 1e-9;
constexpr double kDeg = std::numbers::pi / 180.0;

// A copy: callers pass the temporary objects() returns.
std::optional<msg::GroundTruthObject> find_object(
    const std::vector<msg::GroundTruthObject>& objects, std::uint32_t id) {
  for (const auto& o : objects) {
    if (o.object_id == id) return o;
  }
  return std::nullopt;
}

std::vector<std::uint32_t> ids_of(const std::vector<msg::GroundTruthObject>& objects) {
  std::vector<std::uint32_t> ids;
  ids.reserve(objects.size());
  for (const auto& o : objects) ids.push_back(o.object_id);
  return ids;
}

std::vector<std::string> agent_ids(const std::vector<AgentState>& agents) {
  std::vector<std::string> ids;
  ids.reserve(agents.size());
  for (const auto& a : agents) ids.push_back(a.agent_id);
  return ids;
}

// ---------------------------------------------------------------- CommonRoad sample

const std::string kSample = std::string(COOPERRISK_REPLAY_TEST_DATA_DIR) + "/USA_Peach-4_8_T-1.xml";

class CommonRoadReplayTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto r = io::read_commonroad_file(kSample);
    ASSERT_TRUE(r.ok()) << r.error;
    scenario_ = new io::CommonRoadScenario(std::move(*r.value));
  }
  static void TearDownTestSuite() {
    delete scenario_;
    scenario_ = nullptr;
  }

  static ReplayResult make(const io::CommonRoadScenario& s,
                           const std::vector<ReplayAgentConfig>& agents = {}) {
    auto graph = io::to_lane_graph(s);
    EXPECT_TRUE(graph.ok()) << graph.error;
    return make_commonroad_replay(s, std::move(*graph.graph), CommonRoadReplayConfig{agents});
  }
  static std::unique_ptr<WorldSource> make_ok(const std::vector<ReplayAgentConfig>& agents = {}) {
    auto r = make(*scenario_, agents);
    EXPECT_TRUE(r.ok()) << r.error;
    return std::move(r.source);
  }
  static const io::CommonRoadObstacle& obstacle(io::CommonRoadId id) {
    for (const auto& o : scenario_->obstacles) {
      if (o.id == id) return o;
    }
    throw std::runtime_error("no obstacle " + std::to_string(id));
  }
  static ReplayAgentConfig cav(const std::string& id, std::int64_t obstacle_id) {
    ReplayAgentConfig c;
    c.id = id;
    c.take_over_obstacle_id = obstacle_id;
    return c;
  }
  static ReplayAgentConfig rsu(const std::string& id, double x, double y, double yaw) {
    ReplayAgentConfig c;
    c.id = id;
    c.kind = AgentKind::kRsu;
    c.x_m = x;
    c.y_m = y;
    c.yaw_rad = yaw;
    return c;
  }

  static io::CommonRoadScenario* scenario_;
};
io::CommonRoadScenario* CommonRoadReplayTest::scenario_ = nullptr;

TEST_F(CommonRoadReplayTest, AllNineObstaclesArePresentAtTheFirstStep) {
  auto source = make_ok();
  // The sample's 9 dynamic obstacles, all cars, all recorded from time step 0.
  const auto objects = source->objects();
  EXPECT_EQ(ids_of(objects),
            (std::vector<std::uint32_t>{507, 512, 520, 560, 564, 566, 569, 601, 605}));
  const auto o = find_object(objects, 564);
  ASSERT_TRUE(o.has_value());
  EXPECT_EQ(o->object_class, msg::ObjectClass::kCar);
  EXPECT_EQ(o->box.length_m, 5.5474);  // <rectangle><length>
  EXPECT_EQ(o->box.width_m, 2.0422);
  EXPECT_EQ(o->box.height_m, 1.5);
  EXPECT_EQ(o->box.z_m, 0.75);
  EXPECT_TRUE(o->agent_id.empty());
  EXPECT_EQ(source->time_s(), 0.0);
  ASSERT_NE(source->lane_graph(), nullptr);
  EXPECT_EQ(source->lane_graph()->lanes().size(), 79U);
  EXPECT_EQ(source->end_time_s(), std::optional<double>(60 * 0.1));  // last step 60
  EXPECT_TRUE(source->agents().empty());
}

TEST_F(CommonRoadReplayTest, ARecordedStepIsTheFileStateExactly) {
  auto source = make_ok();
  // Ten 0.1 s ticks summed are 0.9999999999999999 s, not 10 * 0.1 = 1: still step 10.
  for (int i = 0; i < 10; ++i) source->advance_to(source->time_s() + 0.1);
  ASSERT_NE(source->time_s(), 1.0);
  const auto o = find_object(source->objects(), 520);
  ASSERT_TRUE(o.has_value());
  // <dynamicObstacle id="520">, the state with <time><exact>10</exact>.
  EXPECT_EQ(o->box.x_m, -1.9339);
  EXPECT_EQ(o->box.y_m, 8.3888);
  EXPECT_EQ(o->box.yaw_rad, -1.6877);
  EXPECT_NEAR(o->vx_mps, 11.1587 * std::cos(-1.6877), 1e-12);
  EXPECT_NEAR(o->vy_mps, 11.1587 * std::sin(-1.6877), 1e-12);
  // And every state of every obstacle, at t = step * 0.1.
  for (const auto& obs : scenario_->obstacles) {
    auto s = make_ok();
    for (const auto& st : obs.states) {
      s->advance_to(st.time_step * scenario_->time_step_s);
      const auto x = find_object(s->objects(), static_cast<std::uint32_t>(obs.id));
      ASSERT_TRUE(x.has_value()) << obs.id << " step " << st.time_step;
      EXPECT_EQ(x->box.x_m, st.x_m);
      EXPECT_EQ(x->box.y_m, st.y_m);
      EXPECT_EQ(x->box.yaw_rad, st.orientation_rad);
    }
  }
}

TEST_F(CommonRoadReplayTest, HalfwayBetweenStepsIsTheMidpoint) {
  auto source = make_ok();
  source->advance_to(0.55);
  const auto o = find_object(source->objects(), 512);
  ASSERT_TRUE(o.has_value());
  // Steps 5 and 6 of obstacle 512: x -3.1296 / -3.1442, y -6.5769 / -7.7312,
  // orientation -1.5834 / -1.5832, velocity 11.177 / 11.174.
  EXPECT_NEAR(o->box.x_m, -3.1369, kTol);
  EXPECT_NEAR(o->box.y_m, -7.15405, kTol);
  EXPECT_NEAR(o->box.yaw_rad, -1.5833, kTol);
  EXPECT_NEAR(std::hypot(o->vx_mps, o->vy_mps), 11.1755, kTol);
  EXPECT_NEAR(o->vx_mps, 11.1755 * std::cos(-1.5833), kTol);
}

TEST_F(CommonRoadReplayTest, HeadingInterpolationTakesTheShortWayAcrossPi) {
  io::CommonRoadScenario s = *scenario_;
  for (auto& o : s.obstacles) {
    if (o.id != 507) continue;  // states at steps 0, 1, 2
    o.states[0].orientation_rad = 3.0;
    o.states[1].orientation_rad = -3.1;
    o.states[2].orientation_rad = 3.0;
  }
  auto r = make(s);
  ASSERT_TRUE(r.ok()) << r.error;
  // 3.0 -> -3.1 the short way is +(2 pi - 6.1) = +0.18318...; half of it past 3.0 is
  // 3.0915926535897932 (the long way would give -0.05).
  const double mid = 3.0 + (2.0 * std::numbers::pi - 6.1) / 2.0;
  r.source->advance_to(0.05);
  const auto a = find_object(r.source->objects(), 507);
  ASSERT_TRUE(a.has_value());
  EXPECT_NEAR(a->box.yaw_rad, mid, kTol);
  EXPECT_NEAR(a->vx_mps, 6.9799 * std::cos(mid), kTol);
  EXPECT_NEAR(a->vy_mps, 6.9799 * std::sin(mid), kTol);
  // Back again (-3.1 -> 3.0): the same point of the circle, wrapped into [-pi, pi).
  r.source->advance_to(0.15);
  const auto b = find_object(r.source->objects(), 507);
  ASSERT_TRUE(b.has_value());
  EXPECT_NEAR(b->box.yaw_rad, mid, kTol);
  r.source->advance_to(0.2);
  EXPECT_EQ(find_object(r.source->objects(), 507)->box.yaw_rad, 3.0);
}

TEST_F(CommonRoadReplayTest, AnObstacleDisappearsAfterItsLastState) {
  auto source = make_ok();
  source->advance_to(0.2);  // obstacle 507's last state (step 2)
  const auto o = find_object(source->objects(), 507);
  ASSERT_TRUE(o.has_value());
  EXPECT_EQ(o->box.x_m, -9.1267);
  source->advance_to(0.21);
  EXPECT_FALSE(find_object(source->objects(), 507).has_value());
  EXPECT_EQ(source->objects().size(), 8U);
  source->advance_to(0.95);  // 512 ended at step 9
  EXPECT_FALSE(find_object(source->objects(), 512).has_value());
  source->advance_to(6.0);  // the end: the five obstacles recorded to step 60
  EXPECT_EQ(ids_of(source->objects()), (std::vector<std::uint32_t>{560, 564, 566, 569, 605}));
  source->advance_to(6.01);
  EXPECT_TRUE(source->objects().empty());
  source->advance_to(1.0);  // earlier: ignored
  EXPECT_EQ(source->time_s(), 6.01);
}

TEST_F(CommonRoadReplayTest, ACavTakingOverAnObstacleIsThatObjectAndAnAgent) {
  auto source = make_ok({cav("cav1", 560), rsu("rsu1", 1.0, 2.0, 0.5)});
  source->advance_to(0.3);
  const auto objects = source->objects();
  EXPECT_EQ(objects.size(), 8U);  // 507 has ended; the CAV is not an extra object
  for (const auto& o : objects)
    EXPECT_EQ(o.agent_id, o.object_id == 560 ? "cav1" : "") << o.object_id;
  const auto& step3 = obstacle(560).states.at(3);
  ASSERT_EQ(step3.time_step, 3);
  const auto agents = source->agents();
  ASSERT_EQ(agent_ids(agents), (std::vector<std::string>{"cav1", "rsu1"}));
  EXPECT_EQ(agents[0].kind, AgentKind::kCav);
  EXPECT_EQ(agents[0].object_id, 560U);
  EXPECT_EQ(agents[0].pose,
            (msg::Pose3{step3.x_m, step3.y_m, 0.0, 0.0, 0.0, step3.orientation_rad}));
  EXPECT_EQ(agents[0].speed_mps, step3.velocity_mps);
  EXPECT_EQ(find_object(objects, 560)->box.x_m, step3.x_m);
  EXPECT_EQ(agents[1].kind, AgentKind::kRsu);
  EXPECT_EQ(agents[1].object_id, 0U);
  // An RSU's pose is its sensor mount: z = the mast height (default 5 m).
  EXPECT_EQ(agents[1].pose, (msg::Pose3{1.0, 2.0, 5.0, 0.0, 0.0, 0.5}));
  EXPECT_FALSE(source->set_cav_state("rsu1", 0, 0, 0, 0));
  EXPECT_FALSE(source->set_cav_state("cav9", 0, 0, 0, 0));
}

TEST_F(CommonRoadReplayTest, ClosedLoopTheCallerPlacesTheCavFromThenOn) {
  auto source = make_ok({cav("cav1", 507)});  // 507 is recorded up to t = 0.2 only
  source->advance_to(0.1);
  ASSERT_TRUE(source->set_cav_state("cav1", 100.0, 200.0, 0.25, 7.0));
  source->advance_to(1.0);
  const auto o = find_object(source->objects(), 507);
  ASSERT_TRUE(o.has_value());
  EXPECT_EQ(o->agent_id, "cav1");
  EXPECT_EQ(o->box.x_m, 100.0);
  EXPECT_EQ(o->box.y_m, 200.0);
  EXPECT_EQ(o->box.yaw_rad, 0.25);
  EXPECT_EQ(o->box.length_m, 4.572);
  EXPECT_NEAR(o->vx_mps, 7.0 * std::cos(0.25), 1e-15);
  EXPECT_NEAR(o->vy_mps, 7.0 * std::sin(0.25), 1e-15);
  const auto agents = source->agents();
  ASSERT_EQ(agents.size(), 1U);
  EXPECT_EQ(agents[0].pose, (msg::Pose3{100.0, 200.0, 0.0, 0.0, 0.0, 0.25}));
  EXPECT_EQ(agents[0].speed_mps, 7.0);
  EXPECT_FALSE(source->set_cav_state("cav1", std::nan(""), 0, 0, 0));
}

TEST_F(CommonRoadReplayTest, OpenLoopCavLeavesWithItsObstacle) {
  auto source = make_ok({cav("cav1", 507)});
  source->advance_to(0.3);
  EXPECT_TRUE(source->agents().empty());
  EXPECT_FALSE(find_object(source->objects(), 507).has_value());
}

TEST_F(CommonRoadReplayTest, AgentErrorsNameTheField) {
  const auto error = [](const std::vector<ReplayAgentConfig>& agents) {
    auto r = make(*scenario_, agents);
    EXPECT_FALSE(r.ok());
    return r.error;
  };
  EXPECT_EQ(error({cav("cav1", 999)}),
            "agents[0].take_over_obstacle_id: no obstacle 999 in scenario USA_Peach-4_8_T-1");
  EXPECT_EQ(error({cav("cav1", 560), cav("cav1", 564)}),
            "agents[1].id: duplicate agent id \"cav1\" (also agents[0])");
  EXPECT_EQ(error({cav("cav1", 560), cav("cav2", 560)}),
            "agents[1].take_over_obstacle_id: obstacle 560 is already taken over by agents[0] "
            "(\"cav1\")");
  ReplayAgentConfig no_obstacle;
  no_obstacle.id = "cav3";
  EXPECT_EQ(error({no_obstacle}),
            "agents[0].take_over_obstacle_id: cav \"cav3\" needs the id of a recorded obstacle to "
            "take over");
  auto rsu_taking = rsu("rsu1", 0, 0, 0);
  rsu_taking.take_over_obstacle_id = 560;
  EXPECT_EQ(error({rsu_taking}),
            "agents[0].take_over_obstacle_id: only a cav takes over a recorded obstacle (\"rsu1\" "
            "is an rsu)");
  EXPECT_EQ(error({rsu("", 0, 0, 0)}), "agents[0].id: empty (every agent needs an id)");
}

TEST_F(CommonRoadReplayTest, DataErrorsNameTheObstacle) {
  io::CommonRoadScenario s = *scenario_;
  s.obstacles[1].id = s.obstacles[0].id;
  EXPECT_EQ(make(s).error, "obstacle 507: duplicate id in scenario USA_Peach-4_8_T-1");
  s = *scenario_;
  s.obstacles[0].id = -4;
  EXPECT_EQ(make(s).error, "obstacle -4: id does not fit an object id [0, 4294967295]");
}

TEST(ReplayConfigTest, AgentsLoadFromYamlAndRoundTrip) {
  const auto c = config::load_string<CommonRoadReplayConfig>(
      "agents:\n"
      "  - {id: cav1, take_over_obstacle_id: 560}\n"
      "  - {id: rsu1, kind: rsu, x_m: 1.5, y_m: -2, yaw_rad: 0.5, mast_height_m: 6}\n",
      "scenario.yaml");
  ASSERT_EQ(c.agents.size(), 2U);
  EXPECT_EQ(c.agents[0].kind, AgentKind::kCav);
  EXPECT_EQ(c.agents[0].take_over_obstacle_id, std::optional<std::int64_t>(560));
  EXPECT_EQ(c.agents[1].kind, AgentKind::kRsu);
  EXPECT_FALSE(c.agents[1].take_over_obstacle_id.has_value());
  EXPECT_EQ(c.agents[1].y_m, -2.0);
  EXPECT_EQ(c.agents[1].mast_height_m, 6.0);
  const auto again = config::load_string<CommonRoadReplayConfig>(config::to_yaml(c), "again.yaml");
  ASSERT_EQ(again.agents.size(), 2U);
  EXPECT_EQ(again.agents[1].x_m, 1.5);
  EXPECT_EQ(again.agents[0].take_over_obstacle_id, c.agents[0].take_over_obstacle_id);
  EXPECT_THROW((void)config::load_string<CommonRoadReplayConfig>("agents: [{id: a, kind: car}]\n",
                                                                 "bad.yaml"),
               config::ConfigError);
  EXPECT_THROW((void)config::load_string<TracksCsvReplayConfig>("agents: []\n", "no_scene.yaml"),
               config::ConfigError);
  const auto o = config::load_string<Opv2vReplayConfig>("speed_in_km_per_h: false\n", "o.yaml");
  EXPECT_FALSE(o.speed_in_km_per_h);
}

// ---------------------------------------------------------------- tracks CSV

// Track 1 drives east, then turns; track 2 (a pedestrian) walks north with a heading
// across +-pi; scene b is only there to be listed.
constexpr const char* kCsv =
    "scene_id,track_id,timestamp_s,type,x_m,y_m,heading_rad,speed_mps,length_m,width_m\n"
    "a,1,100.0,car,0,0,0,10,4.5,1.8\n"
    "a,2,100.5,pedestrian,5,5,2.9,1.2,0.5,0.5\n"
    "a,1,101.0,car,10,0,0,10,4.5,1.8\n"
    "a,2,101.5,pedestrian,5,6,-3.0,1.4,0.5,0.5\n"
    "a,1,102.0,car,20,4,1.0,6,4.5,1.8\n"
    "b,9,0,truck,0,0,0,0,10,2.5\n"
    "c,9,0,truck,0,0,0,0,10,2.5\n";

std::vector<io::TrackRow> csv_rows() {
  io::test::TempDir dir;
  const std::string path = dir.write("tracks.csv", kCsv);
  auto r = io::read_tracks_csv_file(path);
  EXPECT_TRUE(r.ok()) << r.error;
  return r.ok() ? r.value->rows : std::vector<io::TrackRow>{};
}

TEST(TracksCsvReplayTest, InterpolatesTheRowsOfTheChosenScene) {
  TracksCsvReplayConfig config;
  config.scene_id = "a";
  auto r = make_tracks_csv_replay(csv_rows(), std::nullopt, config);
  ASSERT_TRUE(r.ok()) << r.error;
  auto& s = *r.source;
  EXPECT_EQ(s.lane_graph(), nullptr);
  EXPECT_EQ(s.end_time_s(), std::optional<double>(2.0));            // 102 - 100
  EXPECT_EQ(ids_of(s.objects()), (std::vector<std::uint32_t>{1}));  // t = 0 is timestamp 100

  s.advance_to(0.5);
  auto objects = s.objects();
  ASSERT_EQ(ids_of(objects), (std::vector<std::uint32_t>{1, 2}));
  EXPECT_NEAR(objects[0].box.x_m, 5.0, kTol);  // halfway 0 -> 10
  EXPECT_NEAR(objects[0].vx_mps, 10.0, kTol);
  EXPECT_EQ(objects[1].box, (msg::Box3{5.0, 5.0, 0.875, 0.5, 0.5, 1.75, 2.9}));  // first row
  EXPECT_EQ(objects[1].object_class, msg::ObjectClass::kPedestrian);

  s.advance_to(1.25);
  objects = s.objects();
  ASSERT_EQ(objects.size(), 2U);
  // Track 2 three quarters of the way from (5, 5, 2.9 rad, 1.2 m/s) to (5, 6, -3.0 rad,
  // 1.4 m/s): the heading goes the short way, 2.9 + 0.75 * (2 pi - 5.9) = 3.187 rad, which
  // is reported wrapped into [-pi, pi) (the long way would pass through 0).
  EXPECT_NEAR(objects[1].box.y_m, 5.75, kTol);
  EXPECT_NEAR(objects[1].box.yaw_rad,
              2.9 + 0.75 * (2.0 * std::numbers::pi - 5.9) - 2.0 * std::numbers::pi, kTol);
  EXPECT_NEAR(std::hypot(objects[1].vx_mps, objects[1].vy_mps), 1.35, kTol);

  s.advance_to(1.5);
  s.advance_to(1.0);  // earlier: ignored
  EXPECT_EQ(s.time_s(), 1.5);
  objects = s.objects();
  ASSERT_EQ(objects.size(), 2U);
  // Track 1 halfway between (10, 0, 0 rad, 10 m/s) and (20, 4, 1 rad, 6 m/s).
  EXPECT_NEAR(objects[0].box.x_m, 15.0, kTol);
  EXPECT_NEAR(objects[0].box.y_m, 2.0, kTol);
  EXPECT_NEAR(objects[0].box.yaw_rad, 0.5, kTol);
  EXPECT_NEAR(objects[0].vx_mps, 8.0 * std::cos(0.5), kTol);
  EXPECT_NEAR(objects[0].vy_mps, 8.0 * std::sin(0.5), kTol);
  EXPECT_EQ(objects[0].box.height_m, 1.5);
  // Track 2's last row, exactly.
  EXPECT_EQ(objects[1].box.y_m, 6.0);
  EXPECT_EQ(objects[1].box.yaw_rad, -3.0);
  s.advance_to(1.51);
  EXPECT_EQ(ids_of(s.objects()), (std::vector<std::uint32_t>{1}));
}

TEST(TracksCsvReplayTest, TimeOriginAndAgents) {
  TracksCsvReplayConfig config;
  config.scene_id = "a";
  config.time_origin_s = 99.0;
  ReplayAgentConfig cav;
  cav.id = "cav1";
  cav.take_over_obstacle_id = 2;
  config.agents = {cav};
  auto r = make_tracks_csv_replay(csv_rows(), std::nullopt, config);
  ASSERT_TRUE(r.ok()) << r.error;
  auto& s = *r.source;
  EXPECT_TRUE(s.objects().empty());  // timestamp 99: nothing recorded yet
  EXPECT_EQ(s.end_time_s(), std::optional<double>(3.0));
  s.advance_to(1.4);  // timestamp 100.4: track 1 only; the CAV (track 2) not yet
  EXPECT_EQ(ids_of(s.objects()), (std::vector<std::uint32_t>{1}));
  EXPECT_TRUE(s.agents().empty());
  s.advance_to(1.5);
  const auto agents = s.agents();
  ASSERT_EQ(agents.size(), 1U);
  EXPECT_EQ(agents[0].pose, (msg::Pose3{5.0, 5.0, 0.0, 0.0, 0.0, 2.9}));
  EXPECT_EQ(agents[0].object_id, 2U);
  EXPECT_EQ(find_object(s.objects(), 2)->agent_id, "cav1");
}

TEST(TracksCsvReplayTest, ErrorsListTheScenesAndNameTheTrack) {
  TracksCsvReplayConfig config;
  config.scene_id = "z";
  EXPECT_EQ(make_tracks_csv_replay(csv_rows(), std::nullopt, config).error,
            "scene_id: no rows of scene \"z\" (the tracks have scenes: a, b, c)");
  EXPECT_EQ(make_tracks_csv_replay({}, std::nullopt, config).error,
            "scene_id: no rows of scene \"z\" (the tracks have no rows)");
  config.scene_id = "b";
  ReplayAgentConfig cav;
  cav.id = "cav1";
  cav.take_over_obstacle_id = 1;  // track 1 is in scene a
  config.agents = {cav};
  EXPECT_EQ(make_tracks_csv_replay(csv_rows(), std::nullopt, config).error,
            "agents[0].take_over_obstacle_id: no track 1 in scene \"b\"");
}

// ---------------------------------------------------------------- OPV2V

constexpr const char* kScenario = "2021_08_16_22_26_54";

std::string vehicle(const std::string& id, const std::string& location, const std::string& center,
                    const std::string& extent, const std::string& yaw_deg,
                    const std::string& speed_kmh, const std::string& type = "") {
  return "  " + id + ":\n" + (type.empty() ? "" : "    obj_type: " + type + "\n") +
         "    angle: [0, " + yaw_deg + ", 0]\n    center: " + center + "\n    extent: " + extent +
         "\n    location: " + location + "\n    speed: " + speed_kmh + "\n";
}

// Files are CARLA (left-handed): the replay reports y and yaw negated.
// CAV 641 drives along CARLA +y (yaw 90 deg): y 20 at 000068, 22 at 000072.
std::string cav_yaml(const std::string& y) {
  return "lidar_pose: [10, " + y + ", 2, 0, 90, 0]\n" + "true_ego_pose: [10, " + y +
         ", 0.3, 0, 90, 0]\n" + "vehicles:\n" +
         vehicle("1045", "[13, 25, 0.5]", "[0, 0, 0.7]", "[2.4, 1.0, 0.75]", "100", "36") +
         vehicle("7", "[5, 18, 0]", "[0, 0, 0.9]", "[0.3, 0.3, 0.9]", "-90", "3.6", "Pedestrian");
}

// The RSU (folder -1, no true_ego_pose) at frame 000068 also sees vehicle 1045 (listed
// 0.2 m off: it wins, as agent -1 comes first), the CAV 641 and vehicle 2000.
std::string rsu_yaml_68() {
  return "lidar_pose: [0, 40, 5, 0, -90, 0]\nvehicles:\n" +
         vehicle("1045", "[13.2, 25, 0.5]", "[0, 0, 0.7]", "[2.4, 1.0, 0.75]", "100", "36") +
         vehicle("641", "[10, 20, 0]", "[0, 0, 0.8]", "[2.3, 1.0, 0.8]", "90", "18") +
         vehicle("2000", "[30, 40, 0]", "[0, 0, 0.75]", "[2, 1, 0.75]", "0", "0");
}

struct Opv2vFixture {
  io::test::TempDir dir;
  std::string root;

  Opv2vFixture() {
    root = dir.mkdir("test");
    put("641/000068.yaml", cav_yaml("20"));
    put("641/000070.yaml", cav_yaml("21"));
    put("641/000072.yaml", cav_yaml("22"));
    put("-1/000068.yaml", rsu_yaml_68());
    put("-1/000070.yaml", "lidar_pose: [0, 40, 5]\nvehicles: {}\n");  // bad: 3 of 6 numbers
    put("-1/000072.yaml",
        "lidar_pose: [0, 40, 5, 0, -90, 0]\nvehicles:\n" +
            vehicle("1045", "[13, 25, 0.5]", "[0, 0, 0.7]", "[2.4, 1.0, 0.75]", "100", "36"));
  }
  void put(const std::string& relative, const std::string& text) const {
    dir.write(std::string("test/") + kScenario + "/" + relative, text);
  }
  [[nodiscard]] ReplayResult replay() const {
    auto index = io::index_opv2v_dataset(root);
    EXPECT_TRUE(index.ok()) << index.error;
    return make_opv2v_replay(index.value->scenarios.at(0));
  }
};

TEST(Opv2vReplayTest, FramesAreTheUnionOfTheAgentsGroundTruth) {
  Opv2vFixture f;
  auto r = f.replay();
  ASSERT_TRUE(r.ok()) << r.error;
  auto& s = *r.source;
  EXPECT_EQ(s.end_time_s(), std::optional<double>(0.2));  // 3 stems: t = 0, 0.1, 0.2
  EXPECT_EQ(s.lane_graph(), nullptr);
  EXPECT_FALSE(s.set_cav_state("641", 0, 0, 0, 0));

  // t = 0 (000068): 7 from the CAV, 1045 from both (once), 641 and 2000 from the RSU.
  const auto objects = s.objects();
  ASSERT_EQ(ids_of(objects), (std::vector<std::uint32_t>{7, 641, 1045, 2000}));
  const auto& car = objects[2];
  EXPECT_EQ(car.object_class, msg::ObjectClass::kCar);
  EXPECT_TRUE(car.agent_id.empty());
  EXPECT_NEAR(car.box.x_m, 13.2, kTol);  // the RSU's listing
  EXPECT_NEAR(car.box.y_m, -25.0, kTol);
  EXPECT_NEAR(car.box.z_m, 1.2, kTol);  // location + center
  EXPECT_NEAR(car.box.length_m, 4.8, kTol);
  EXPECT_NEAR(car.box.height_m, 1.5, kTol);
  EXPECT_NEAR(car.box.yaw_rad, -100 * kDeg, kTol);
  EXPECT_NEAR(car.vx_mps, 10.0 * std::cos(-100 * kDeg), kTol);  // 36 km/h
  EXPECT_NEAR(car.vy_mps, 10.0 * std::sin(-100 * kDeg), kTol);
  const auto& self = objects[1];  // the CAV, as the RSU lists it
  EXPECT_EQ(self.agent_id, "641");
  EXPECT_NEAR(self.box.y_m, -20.0, kTol);
  EXPECT_NEAR(self.box.length_m, 4.6, kTol);
  EXPECT_NEAR(self.vy_mps, -5.0, kTol);
  EXPECT_EQ(objects[0].object_class, msg::ObjectClass::kPedestrian);
  EXPECT_NEAR(objects[0].box.yaw_rad, 90 * kDeg, kTol);

  const auto agents = s.agents();
  ASSERT_EQ(agent_ids(agents), (std::vector<std::string>{"-1", "641"}));  // RSUs first
  EXPECT_EQ(agents[0].kind, AgentKind::kRsu);
  EXPECT_EQ(agents[0].object_id, 0U);
  EXPECT_NEAR(agents[0].pose.y_m, -40.0, kTol);  // lidar_pose
  EXPECT_NEAR(agents[0].pose.z_m, 5.0, kTol);
  EXPECT_NEAR(agents[0].pose.yaw_rad, 90 * kDeg, kTol);
  EXPECT_EQ(agents[1].kind, AgentKind::kCav);
  EXPECT_EQ(agents[1].object_id, 641U);
  EXPECT_NEAR(agents[1].pose.x_m, 10.0, kTol);  // true_ego_pose
  EXPECT_NEAR(agents[1].pose.y_m, -20.0, kTol);
  EXPECT_NEAR(agents[1].pose.z_m, 0.3, kTol);
  EXPECT_NEAR(agents[1].pose.yaw_rad, -90 * kDeg, kTol);
  EXPECT_NEAR(agents[1].speed_mps, 5.0, kTol);  // the RSU's 18 km/h
}

TEST(Opv2vReplayTest, ABadFrameIsSkippedCountedAndTheLastGoodOneHeld) {
  Opv2vFixture f;
  auto r = f.replay();
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.report.frames, 3U);
  EXPECT_EQ(r.report.skipped_frames, 1U);
  EXPECT_EQ(r.report.skipped_files, 1U);
  ASSERT_EQ(r.report.problems.size(), 1U);
  EXPECT_NE(r.report.problems[0].find(std::string(kScenario) + "/-1/000070.yaml"),
            std::string::npos)
      << r.report.problems[0];
  auto& s = *r.source;
  const auto first = s.objects();
  s.advance_to(0.1);  // 000070: the RSU's file is bad, so frame 0 stays
  EXPECT_EQ(s.objects(), first);
  EXPECT_NEAR(s.agents().at(1).pose.y_m, -20.0, kTol);  // not the CAV's -21 of 000070

  s.advance_to(0.3 - 0.1);  // 0.19999999999999998: frame 2 all the same
  const auto objects = s.objects();
  ASSERT_EQ(ids_of(objects), (std::vector<std::uint32_t>{7, 641, 1045}));
  // Nobody lists 641 now: its box is built on its true_ego_pose with the default size,
  // its speed from the 2 m it moved since the last shown frame, 0.2 s before.
  const auto& self = objects[1];
  EXPECT_EQ(self.agent_id, "641");
  EXPECT_NEAR(self.box.x_m, 10.0, kTol);
  EXPECT_NEAR(self.box.y_m, -22.0, kTol);
  EXPECT_NEAR(self.box.z_m, 0.3 + 0.75, kTol);
  EXPECT_EQ(self.box.length_m, Opv2vReplayConfig{}.cav_length_m);
  EXPECT_NEAR(self.box.yaw_rad, -90 * kDeg, kTol);
  EXPECT_NEAR(self.vx_mps, 0.0, kTol);
  EXPECT_NEAR(self.vy_mps, -10.0, kTol);
  EXPECT_NEAR(s.agents().at(1).speed_mps, 10.0, kTol);
  EXPECT_NEAR(objects[2].box.x_m, 13.0, kTol);  // the RSU lists it at 13 now
  s.advance_to(100.0);                          // past the end: the last frame
  EXPECT_EQ(s.objects(), objects);
}

TEST(Opv2vReplayTest, BeforeTheFirstGoodFrameTheWorldIsEmpty) {
  Opv2vFixture f;
  f.put("641/000068.yaml", "vehicles: {}\n");  // no lidar_pose
  f.put("-1/000070.yaml", rsu_yaml_68());
  auto r = f.replay();
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.report.skipped_frames, 1U);
  EXPECT_TRUE(r.source->objects().empty());
  EXPECT_TRUE(r.source->agents().empty());
  r.source->advance_to(0.1);
  EXPECT_EQ(ids_of(r.source->objects()), (std::vector<std::uint32_t>{7, 641, 1045, 2000}));
  EXPECT_NEAR(r.source->agents().at(1).pose.y_m, -21.0, kTol);
}

TEST(Opv2vReplayTest, NoGoodFrameIsAnError) {
  Opv2vFixture f;
  for (const char* stem : {"000068", "000070", "000072"}) {
    f.put(std::string("641/") + stem + ".yaml", "vehicles: {}\n");
  }
  const auto r = f.replay();
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.error.rfind(std::string("scenario ") + kScenario +
                              ": no frame loaded (4 agent files skipped; first: " + kScenario +
                              "/641/000068.yaml",
                          0),
            0U)
      << r.error;
}

TEST(Opv2vReplayTest, AVehicleIdOutsideUint32MakesItsFileBad) {
  Opv2vFixture f;
  f.put("-1/000072.yaml",
        "lidar_pose: [0, 40, 5, 0, -90, 0]\nvehicles:\n" +
            vehicle("4294967296", "[1, 1, 0]", "[0, 0, 0]", "[1, 1, 1]", "0", "0"));
  const auto r = f.replay();
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.report.skipped_frames, 2U);
  EXPECT_EQ(r.report.skipped_files, 2U);
  ASSERT_EQ(r.report.problems.size(), 2U);
  EXPECT_EQ(r.report.problems[1], std::string(kScenario) +
                                      "/-1/000072.yaml: vehicles/4294967296: id does not fit an "
                                      "object id [0, 4294967295]");
}

}  // namespace
}  // namespace cooperrisk::sim
