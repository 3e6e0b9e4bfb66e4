// The risk node on the in-process bus with hand-built views: a prediction and a map per
// ego view, keyed by ego and carrying the view's stamps; a map that is non-zero near the
// objects and zero without any; bad objects counted while the others are predicted and
// non-finite forecasts kept out of the map; the ego speed from the ground truth or from
// pose differences; lock-step waits for every view the fusion node published for the
// tick, is not held up by reports it never saw, gives up after its timeout; a re-sent
// tick is answered again. Then the whole pipeline in one process (world, agents, fusion,
// risk) in lock-step: a prediction and a map for every ego at every tick.
#include "cooperrisk/risk/risk_node.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "cooperrisk/bus/inproc_bus.hpp"
#include "cooperrisk/core/config.hpp"
#include "cooperrisk/eval/perception_pipeline.hpp"
#include "cooperrisk/prediction/map_predictor.hpp"
#include "cooperrisk/sim/world_node.hpp"

namespace cooperrisk::risk {
namespace {

using namespace std::chrono_literals;
constexpr std::int64_t kTick = 100'000'000;  // 10 Hz
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

std::int64_t stamp_of(std::uint64_t tick) { return static_cast<std::int64_t>(tick) * kTick; }

// A car at (x, y) in the ego frame driving along +x at `vx` with 2 s of 2 Hz history.
msg::TrackedObject car(std::uint32_t id, double x, double y, double vx, std::int64_t stamp_ns) {
  msg::TrackedObject o;
  o.track_id = id;
  o.object_class = msg::ObjectClass::kCar;
  o.score = 0.9F;
  o.box = {x, y, 0.75, 4.5, 1.8, 1.5, 0.0};
  o.vx_mps = vx;
  for (int k = 4; k >= 0; --k) {
    o.history.push_back({stamp_ns - k * kTick * 5, x - vx * 0.5 * k, y, 0.0, vx, 0.0});
  }
  return o;
}

msg::FusedObjects view_of(const std::string& ego, std::uint64_t tick,
                          std::vector<msg::TrackedObject> objects, double ego_x = 0.0) {
  msg::FusedObjects v;
  v.ego_id = ego;
  v.stamp_ns = stamp_of(tick);
  v.capture_stamp_ns = v.stamp_ns - 30'000'000;
  v.ego_pose = {ego_x, ego == "cav1" ? 0.0 : 50.0, 0.0, 0.0, 0.0, 0.0};
  v.perception_mode = "v2x";
  v.agents_fused = 2;
  v.objects = std::move(objects);
  return v;
}

std::optional<std::uint64_t> counter(const msg::Status& s, std::string_view name) {
  for (const msg::Counter& c : s.counters)
    if (c.name == name) return c.value;
  return std::nullopt;
}

// Cell value of `map` at step `step` and ego-frame point (x, y).
double cell_at(const msg::RiskMap& map, std::size_t step, double x, double y) {
  const auto col = static_cast<std::size_t>(std::floor((x - map.origin_x_m) / map.cell_size_m));
  const auto row = static_cast<std::size_t>(std::floor((y - map.origin_y_m) / map.cell_size_m));
  return decode_cells(map)[(step * map.rows + row) * map.cols + col];
}

struct RiskNodeFixture : ::testing::Test {
  void drain() { bus.spin_until_idle(); }
  std::unique_ptr<RiskNode> make_node(const RiskNodeConfig& c = {}) {
    return std::make_unique<RiskNode>(
        bus, c, std::make_unique<prediction::MapPredictor>(prediction::MapConfig{}), nullptr);
  }
  // The world's tick k; `speeds` = the egos' speeds along +x (their heading).
  void publish_truth(std::uint64_t tick, std::vector<std::pair<std::string, double>> speeds = {}) {
    msg::GroundTruth g;
    g.frame = tick;
    g.stamp_ns = stamp_of(tick);
    std::uint32_t id = 100;
    for (const auto& [ego, speed] : speeds) {
      msg::GroundTruthObject o;
      o.object_id = id++;
      o.agent_id = ego;
      o.object_class = msg::ObjectClass::kCar;
      o.box = {0.0, 0.0, 0.75, 4.5, 1.8, 1.5, 0.0};
      o.vx_mps = speed;
      g.objects.push_back(o);
    }
    truth_pub.publish(g);
  }
  // The fusion node's lock-step report: `views` and `ticks` are its cumulative counters.
  void publish_fusion_report(std::uint64_t tick, std::uint64_t views, std::uint64_t ticks) {
    msg::Status s;
    s.node_name = "fusion";
    s.counters = {{"ticks", ticks}, {"views", views}};
    sim::report_tick(s, tick);
    status_pub.publish(s);
  }
  const msg::PredictionSet* prediction_of(const std::string& ego) const {
    for (auto it = predictions.rbegin(); it != predictions.rend(); ++it)
      if (it->ego_id == ego) return &*it;
    return nullptr;
  }
  const msg::RiskMap* map_of(const std::string& ego) const {
    for (auto it = maps.rbegin(); it != maps.rend(); ++it)
      if (it->ego_id == ego) return &*it;
    return nullptr;
  }

  SystemClock clock;
  bus::InProcessBus bus{clock};
  bus::Publisher<msg::GroundTruth> truth_pub =
      bus.advertise<msg::GroundTruth>("v2x/ground_truth", bus::QoS::reliable());
  // As the fusion node's writer: transient-local, the newest view per ego kept.
  bus::Publisher<msg::FusedObjects> views_pub =
      bus.advertise<msg::FusedObjects>("v2x/fused_objects", bus::QoS::latched(1));
  /// A fresh writer (a restarted fusion server): its history starts empty.
  void restart_fusion_writer() {
    views_pub = bus.advertise<msg::FusedObjects>("v2x/fused_objects", bus::QoS::latched(1));
  }
  bus::Publisher<msg::Status> status_pub =
      bus.advertise<msg::Status>("v2x/status", bus::QoS::reliable());
  std::vector<msg::PredictionSet> predictions;
  std::vector<msg::RiskMap> maps;
  std::vector<msg::Status> reports;
  bus::Subscription<msg::PredictionSet> predictions_sub = bus.subscribe<msg::PredictionSet>(
      "v2x/predictions", bus::QoS::reliable(100),
      [this](const msg::PredictionSet& p, const bus::SampleInfo&) { predictions.push_back(p); });
  bus::Subscription<msg::RiskMap> maps_sub = bus.subscribe<msg::RiskMap>(
      "v2x/risk_map", bus::QoS::reliable(100),
      [this](const msg::RiskMap& m, const bus::SampleInfo&) { maps.push_back(m); });
  bus::Subscription<msg::Status> reports_sub = bus.subscribe<msg::Status>(
      "v2x/status", bus::QoS::reliable(100), [this](const msg::Status& s, const bus::SampleInfo&) {
        if (s.node_name == "risk") reports.push_back(s);
      });
};

TEST_F(RiskNodeFixture, APredictionAndAMapPerEgoViewKeyedByEgo) {
  auto node = make_node();
  publish_truth(0, {{"cav1", 0.0}, {"cav2", 0.0}});
  drain();
  ASSERT_EQ(node->last_tick(), 0u);  // no wait_for: reported at once
  views_pub.publish(view_of("cav1", 1, {car(7, 10.0, 0.0, 5.0, stamp_of(1))}));
  views_pub.publish(view_of("cav2", 1, {}));
  drain();
  ASSERT_EQ(predictions.size(), 2u);
  ASSERT_EQ(maps.size(), 2u);
  const msg::PredictionSet* p1 = prediction_of("cav1");
  ASSERT_NE(p1, nullptr);
  EXPECT_EQ(p1->stamp_ns, stamp_of(1));
  EXPECT_EQ(p1->capture_stamp_ns, stamp_of(1) - 30'000'000);
  EXPECT_EQ(p1->predictor, "map");
  ASSERT_EQ(p1->objects.size(), 1u);
  EXPECT_EQ(p1->objects[0].track_id, 7u);
  ASSERT_NE(prediction_of("cav2"), nullptr);
  EXPECT_TRUE(prediction_of("cav2")->objects.empty());

  const msg::RiskMap* m1 = map_of("cav1");
  ASSERT_NE(m1, nullptr);
  EXPECT_EQ(m1->stamp_ns, stamp_of(1));
  EXPECT_EQ(m1->capture_stamp_ns, p1->capture_stamp_ns);
  EXPECT_EQ(m1->cols, 282u);
  EXPECT_EQ(m1->rows, 160u);
  EXPECT_EQ(m1->step_times_s.size(), 7u);
  EXPECT_EQ(m1->encoding, msg::CellEncoding::kFloat32);
  // Near the car the risk is high, and it falls off with the distance; at 3 s the car
  // has moved 15 m on, and so has its risk.
  const double at_car = cell_at(*m1, 0, 10.1, 0.1);
  EXPECT_GT(at_car, 1.0);
  EXPECT_GT(at_car, 5.0 * cell_at(*m1, 0, -60.0, 35.0));
  EXPECT_GT(cell_at(*m1, 6, 25.1, 0.1), cell_at(*m1, 6, 10.1, 0.1));
  const msg::RiskMap* m2 = map_of("cav2");
  ASSERT_NE(m2, nullptr);
  for (const double v : decode_cells(*m2)) ASSERT_EQ(v, 0.0);

  const EgoCounters& e1 = node->ego_counters().at("cav1");
  EXPECT_EQ(e1.views, 1u);
  EXPECT_EQ(e1.maps, 1u);
  EXPECT_GT(e1.risk_map_s_max, 0.0);
  EXPECT_EQ(node->counters().objects_predicted, 1u);
}

TEST_F(RiskNodeFixture, MapsAreQuantisedToUint16WhenConfiguredAndSkippedWhenOff) {
  RiskNodeConfig c;
  c.risk_map.encoding = MapEncoding::kUint16;
  auto node = make_node(c);
  views_pub.publish(view_of("cav1", 0, {car(1, 10.0, 0.0, 5.0, 0)}));
  drain();
  ASSERT_EQ(maps.size(), 1u);
  EXPECT_EQ(maps[0].encoding, msg::CellEncoding::kUint16);
  EXPECT_EQ(maps[0].cells_u16.size(), 282u * 160u * 7u);
  EXPECT_GT(cell_at(maps[0], 0, 10.1, 0.1), 1.0);

  node.reset();
  restart_fusion_writer();  // else the new node gets the last view replayed (transient-local)
  c.publish_maps = false;
  node = make_node(c);
  views_pub.publish(view_of("cav1", 1, {car(1, 10.0, 0.0, 5.0, stamp_of(1))}));
  drain();
  EXPECT_EQ(predictions.size(), 2u);
  EXPECT_EQ(maps.size(), 1u);  // none from the second node
}

TEST_F(RiskNodeFixture, ObjectsThePredictorRejectsAreCountedAndTheOthersPredicted) {
  auto node = make_node();
  msg::TrackedObject bad = car(2, 20.0, 3.0, 5.0, 0);
  bad.history[3].x_m = kNan;  // the bus would drop such a view whole: hand it in directly
  node->process_view(view_of("cav1", 0, {car(1, 10.0, 0.0, 5.0, 0), bad, car(3, -10.0, 0, 2, 0)}));
  drain();
  ASSERT_EQ(predictions.size(), 1u);
  ASSERT_EQ(predictions[0].objects.size(), 2u);
  EXPECT_EQ(predictions[0].objects[0].track_id, 1u);
  EXPECT_EQ(predictions[0].objects[1].track_id, 3u);
  EXPECT_EQ(maps.size(), 1u);
  EXPECT_EQ(node->counters().objects_rejected, 1u);
  EXPECT_EQ(node->counters().prediction_errors, 1u);

  // Over the bus the same view is dropped by its validation and counted per topic; the
  // other ego's view is still served.
  views_pub.publish(view_of("cav2", 1, {bad}));
  views_pub.publish(view_of("cav1", 1, {car(1, 10.0, 0.0, 5.0, stamp_of(1))}));
  publish_truth(1);
  drain();
  EXPECT_EQ(predictions.size(), 2u);
  ASSERT_FALSE(reports.empty());
  const msg::Status& s = reports.back();
  EXPECT_EQ(counter(s, "bus_rejected.v2x/fused_objects"), 1u);
  EXPECT_EQ(counter(s, "objects_rejected"), 1u);
  EXPECT_EQ(s.health, msg::Health::kDegraded);
  EXPECT_NE(s.detail.find("object 2: history[3].x_m"), std::string::npos) << s.detail;
}

TEST_F(RiskNodeFixture, NonFiniteForecastsNeverReachTheMapNorThePublishedSet) {
  auto node = make_node();
  // Finite, so the bus lets it through, but its forecast overflows (x + v t > 1.8e308).
  msg::TrackedObject wild = car(9, 5.0, 5.0, 0.0, 0);
  wild.vx_mps = 1.5e308;
  views_pub.publish(view_of("cav1", 0, {car(1, 10.0, 0.0, 5.0, 0), wild}));
  drain();
  ASSERT_EQ(predictions.size(), 1u) << "a non-finite set would have been dropped by the bus";
  ASSERT_EQ(predictions[0].objects.size(), 1u);
  EXPECT_EQ(predictions[0].objects[0].track_id, 1u);
  EXPECT_EQ(node->counters().predictions_rejected, 1u);
  ASSERT_EQ(maps.size(), 1u);
  for (const double v : decode_cells(maps[0])) ASSERT_TRUE(std::isfinite(v));
  EXPECT_GT(cell_at(maps[0], 0, 10.1, 0.1), 1.0);
}

TEST_F(RiskNodeFixture, EgoSpeedComesFromTheGroundTruthElseFromPoseDifferences) {
  // A standing car 10 m ahead: the faster the ego, the larger Delta-v and the risk there.
  RiskNodeConfig c;
  c.ego_speed = EgoSpeedSource::kPoseDifference;
  c.severity_min_ego_speed_mps = 0.0;  // the measured speed only
  auto node = make_node(c);
  views_pub.publish(view_of("cav1", 0, {car(1, 10.0, 0.0, 0.0, 0)}, 0.0));
  drain();
  views_pub.publish(view_of("cav1", 1, {car(1, 10.0, 0.0, 0.0, stamp_of(1))}, 1.0));  // 10 m/s
  drain();
  ASSERT_EQ(maps.size(), 2u);
  EXPECT_EQ(node->counters().ego_speed_unknown, 1u);
  EXPECT_EQ(node->counters().ego_speed_from_poses, 1u);
  const double at_rest = cell_at(maps[0], 0, 10.1, 0.1);
  const double moving = cell_at(maps[1], 0, 10.1, 0.1);
  EXPECT_GT(moving, 2.0 * at_rest);

  // From the ground truth: 10 m/s from the first view on, the same map as above.
  node.reset();
  restart_fusion_writer();
  c.ego_speed = EgoSpeedSource::kGroundTruth;
  node = make_node(c);
  publish_truth(0, {{"cav1", 10.0}});
  drain();
  views_pub.publish(view_of("cav1", 0, {car(1, 10.0, 0.0, 0.0, 0)}, 0.0));
  drain();
  ASSERT_EQ(maps.size(), 3u);
  EXPECT_EQ(node->counters().ego_speed_unknown, 0u);
  EXPECT_EQ(node->counters().ego_speed_from_poses, 0u);
  EXPECT_NEAR(cell_at(maps[2], 0, 10.1, 0.1), moving, 1e-4 * moving);
}

TEST_F(RiskNodeFixture, SeverityIsRatedForAnEgoAtLeastAsFastAsTheFloor) {
  // A standing ego behind a standing car: with the default floor (10 m/s) the map is
  // the one of an ego at 10 m/s; an ego faster than the floor keeps its own speed.
  const auto map_for = [&](double ego_speed, double floor_mps) {
    RiskNodeConfig c;
    c.severity_min_ego_speed_mps = floor_mps;
    restart_fusion_writer();
    auto node = make_node(c);
    const std::uint64_t tick = maps.size() + 1;
    publish_truth(tick, {{"cav1", ego_speed}});
    drain();
    views_pub.publish(view_of("cav1", tick, {car(1, 10.0, 0.0, 0.0, stamp_of(tick))}, 0.0));
    drain();
    EXPECT_EQ(node->counters().ego_speed_unknown, 0u);
    return cell_at(maps.back(), 0, 10.1, 0.1);
  };
  const double floor = RiskNodeConfig{}.severity_min_ego_speed_mps;
  ASSERT_EQ(floor, 10.0);
  const double standing_measured = map_for(0.0, 0.0);
  const double standing = map_for(0.0, floor);
  const double at_floor = map_for(10.0, 0.0);
  const double faster = map_for(14.0, floor);
  EXPECT_NEAR(standing, at_floor, 1e-9 * at_floor);
  EXPECT_GT(standing, 2.0 * standing_measured);
  EXPECT_NEAR(faster, map_for(14.0, 0.0), 1e-9 * faster);
  EXPECT_GT(faster, standing);

  RiskNodeConfig bad;
  bad.severity_min_ego_speed_mps = kNan;
  EXPECT_NE(validate(bad)->find("severity_min_ego_speed_mps"), std::string::npos);
  bad.severity_min_ego_speed_mps = -1.0;
  EXPECT_NE(validate(bad)->find("severity_min_ego_speed_mps"), std::string::npos);
}

TEST_F(RiskNodeFixture, OnlyTheConfiguredEgosAreServed) {
  RiskNodeConfig c;
  c.egos = {"cav1"};
  auto node = make_node(c);
  views_pub.publish(view_of("cav1", 0, {}));
  views_pub.publish(view_of("cav2", 0, {}));
  drain();
  ASSERT_EQ(predictions.size(), 1u);
  EXPECT_EQ(predictions[0].ego_id, "cav1");
  EXPECT_EQ(node->counters().views, 2u);
  EXPECT_EQ(node->counters().views_ignored, 1u);
}

TEST_F(RiskNodeFixture, LockStepReportsATickOnceEveryViewOfItArrived) {
  RiskNodeConfig c;
  c.wait_for = {"fusion"};
  auto node = make_node(c);
  publish_truth(0);
  publish_fusion_report(0, 2, 1);  // its first tick: two views
  views_pub.publish(view_of("cav1", 0, {car(1, 10.0, 0.0, 5.0, 0)}));
  drain();
  EXPECT_FALSE(node->last_tick().has_value());  // cav2's view is still missing
  views_pub.publish(view_of("cav2", 0, {}));
  drain();
  ASSERT_EQ(node->last_tick(), 0u);
  ASSERT_EQ(reports.size(), 1u);
  EXPECT_EQ(sim::reported_tick(reports[0]), 0u);
  EXPECT_EQ(counter(reports[0], "predictions"), 2u);
  EXPECT_EQ(counter(reports[0], "maps"), 2u);
  EXPECT_EQ(counter(reports[0], "ego.cav2.maps"), 1u);
  std::vector<std::string> stages;
  for (const msg::StageLatency& l : reports[0].latencies) stages.push_back(l.stage);
  EXPECT_EQ(stages, (std::vector<std::string>{"predict.cav1", "risk_map.cav1", "predict.cav2",
                                              "risk_map.cav2"}));

  // Tick 1: the report comes first (DDS orders samples per topic only), then the views.
  publish_truth(1);
  publish_fusion_report(1, 4, 2);
  views_pub.publish(view_of("cav2", 1, {}));
  drain();
  EXPECT_EQ(node->last_tick(), 0u);
  views_pub.publish(view_of("cav1", 0, {}));  // a late view of tick 0 does not count for 1
  drain();
  EXPECT_EQ(node->last_tick(), 0u);
  views_pub.publish(view_of("cav1", 1, {}));
  drain();
  EXPECT_EQ(node->last_tick(), 1u);
  // Tick 2: one ego had no view (the fusion node published one): one view is enough.
  publish_truth(2);
  publish_fusion_report(2, 5, 3);
  views_pub.publish(view_of("cav1", 2, {}));
  drain();
  EXPECT_EQ(node->last_tick(), 2u);
  EXPECT_EQ(node->counters().wait_timeouts, 0u);
}

TEST_F(RiskNodeFixture, LockStepIsNotHeldUpByReportsItNeverSaw) {
  RiskNodeConfig c;
  c.wait_for = {"fusion"};
  auto node = make_node(c);
  // Joined late: the first report seen is the fusion node's fifth tick, its views of
  // the earlier ticks unknown. That tick is reported on the report alone...
  publish_truth(4);
  publish_fusion_report(4, 10, 5);
  drain();
  EXPECT_EQ(node->last_tick(), 4u);
  // ...the next one waits for its two views again.
  publish_truth(5);
  publish_fusion_report(5, 12, 6);
  views_pub.publish(view_of("cav1", 5, {}));
  drain();
  EXPECT_EQ(node->last_tick(), 4u);
  views_pub.publish(view_of("cav2", 5, {}));
  drain();
  EXPECT_EQ(node->last_tick(), 5u);
  EXPECT_EQ(node->counters().wait_timeouts, 0u);
}

TEST_F(RiskNodeFixture, LockStepGivesUpAfterItsTimeoutAndCountsIt) {
  RiskNodeConfig c;
  c.wait_for = {"fusion"};  // never reports
  c.wait_timeout_s = 0.05;
  auto node = make_node(c);
  publish_truth(0);
  views_pub.publish(view_of("cav1", 0, {}));
  drain();
  EXPECT_FALSE(node->last_tick().has_value());
  EXPECT_EQ(predictions.size(), 1u);  // views are served at once; only the report waits
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (!node->last_tick() && std::chrono::steady_clock::now() < deadline) {
    bus.spin_once(5ms);
    node->poll();
  }
  drain();
  ASSERT_EQ(node->last_tick(), 0u);
  EXPECT_EQ(node->counters().wait_timeouts, 1u);
  ASSERT_EQ(reports.size(), 1u);
  EXPECT_EQ(counter(reports[0], "wait_timeouts"), 1u);
}

TEST_F(RiskNodeFixture, AReSentTickIsAnsweredAgain) {
  auto node = make_node();
  publish_truth(0);
  drain();
  ASSERT_EQ(reports.size(), 1u);
  publish_truth(0);  // the world re-sends while it waits for a lost report
  drain();
  ASSERT_EQ(reports.size(), 2u);
  EXPECT_EQ(reports[1], reports[0]);
  EXPECT_EQ(node->counters().ticks, 1u);
}

TEST(RiskNodeConfigTest, ValidateNamesTheKeyAndTheYamlKeysLoad) {
  RiskNodeConfig c;
  EXPECT_FALSE(validate(c).has_value());
  c.wait_timeout_s = 0.0;
  EXPECT_NE(validate(c)->find("wait_timeout_s"), std::string::npos);
  c = {};
  c.risk.c3 = -1.0;
  EXPECT_NE(validate(c)->find("risk.c3"), std::string::npos);
  c = {};
  c.risk_map.cols = 0;
  EXPECT_NE(validate(c)->find("risk_map.cols"), std::string::npos);
  c = {};
  c.risk_map_topic = "v2x.risk";
  EXPECT_NE(validate(c)->find("risk_map_topic"), std::string::npos);

  const auto loaded = config::load_string<RiskNodeConfig>(
      "wait_for: [fusion]\nego_speed: pose_difference\nrisk: {c3: 0.05}\n"
      "risk_map: {encoding: uint16, threads: 1}\n",
      "risk.yaml");
  EXPECT_EQ(loaded.wait_for, std::vector<std::string>{"fusion"});
  EXPECT_EQ(loaded.ego_speed, EgoSpeedSource::kPoseDifference);
  EXPECT_EQ(loaded.risk.c3, 0.05);
  EXPECT_EQ(loaded.risk_map.encoding, MapEncoding::kUint16);
  EXPECT_THROW(config::load_string<RiskNodeConfig>("risk: {c9: 1}\n", "risk.yaml"),
               config::ConfigError);

  SystemClock clock;
  bus::InProcessBus bus(clock);
  EXPECT_THROW(RiskNode(bus, {}, nullptr, nullptr), std::invalid_argument);
  RiskNodeConfig bad;
  bad.risk.softening_m = 0.0;
  EXPECT_THROW(
      RiskNode(bus, bad, std::make_unique<prediction::MapPredictor>(prediction::MapConfig{}),
               nullptr),
      std::invalid_argument);
}

// The whole pipeline in one process: world, four agents, fusion and the risk node (on
// the scenario's lane graph), the world lock-stepping on all of them.
TEST(RiskPipelineTest, PredictionsAndMapsForEveryEgoAtEveryTickInLockStep) {
  struct Stage {
    std::unique_ptr<RiskNode> node;
    bus::Subscription<msg::PredictionSet> predictions_sub;
    bus::Subscription<msg::RiskMap> maps_sub;
  };
  std::map<std::int64_t, std::set<std::string>> predicted;  // stamp -> egos
  std::map<std::int64_t, std::set<std::string>> mapped;
  std::size_t objects = 0;
  double peak = 0.0;
  RiskNodeCounters counters;
  eval::PipelineSettings s;
  s.scenario_file = std::string(COOPERRISK_SCENARIO_DIR) + "/crossroad_signal.yaml";
  s.duration_s = 3.0;
  s.fusions = {fusion::FusionNodeConfig{}};
  s.add_nodes = [&](bus::Bus& bus, const sim::WorldSource& world) {
    RiskNodeConfig c;
    c.wait_for = {"fusion"};
    auto stage = std::shared_ptr<Stage>(new Stage{}, [&counters](Stage* st) {
      counters = st->node->counters();
      delete st;
    });
    stage->node = std::make_unique<RiskNode>(
        bus, c, std::make_unique<prediction::MapPredictor>(prediction::MapConfig{}),
        world.lane_graph());
    stage->predictions_sub =
        bus.subscribe<msg::PredictionSet>("v2x/predictions", bus::QoS::reliable(100),
                                          [&](const msg::PredictionSet& p, const bus::SampleInfo&) {
                                            predicted[p.stamp_ns].insert(p.ego_id);
                                            objects += p.objects.size();
                                          });
    stage->maps_sub =
        bus.subscribe<msg::RiskMap>("v2x/risk_map", bus::QoS::reliable(100),
                                    [&](const msg::RiskMap& m, const bus::SampleInfo&) {
                                      mapped[m.stamp_ns].insert(m.ego_id);
                                      for (const float v : m.cells_f32)
                                        peak = std::max(peak, static_cast<double>(v));
                                    });
    return eval::AddedNodes{{"risk"}, stage};
  };
  const eval::PipelineResult r = eval::run_pipeline(s);  // throws if not lock-step

  const std::set<std::string> egos{"cav1", "cav2"};
  ASSERT_EQ(r.ticks.at("fusion").size(), 30u);
  for (const eval::ViewRecord& tick : r.ticks.at("fusion")) {
    EXPECT_EQ(predicted[tick.truth.stamp_ns], egos) << "tick " << tick.truth.frame;
    EXPECT_EQ(mapped[tick.truth.stamp_ns], egos) << "tick " << tick.truth.frame;
  }
  EXPECT_EQ(counters.ticks, 30u);
  EXPECT_EQ(counters.maps, 60u);
  EXPECT_EQ(counters.wait_timeouts, 0u);
  EXPECT_EQ(counters.objects_rejected, 0u);
  EXPECT_EQ(counters.predictions_rejected, 0u);
  EXPECT_GT(objects, 30u);  // the tracks, once confirmed, are predicted
  EXPECT_GT(peak, 1.0);
  std::printf("pipeline: %zu objects predicted over 60 views, map peak %.1f, wall %.1f s\n",
              objects, peak, r.wall_s);
}

}  // namespace
}  // namespace cooperrisk::risk
