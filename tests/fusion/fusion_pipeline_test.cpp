// The fusion server in the whole perception pipeline (world, four agents, fusion nodes on
// the in-process bus, lock-step): V2X fusion beats the ego alone, latency compensation pays
// at 300 ms, and a track keeps its id while the ego cannot see the object but a roadside
// unit can. The numbers are printed; docs/performance.md quotes them.
#include <gtest/gtest.h>

#include <cstdio>
#include <set>

#include "cooperrisk/eval/perception_pipeline.hpp"
#include "cooperrisk/geometry/transform.hpp"

namespace cooperrisk::fusion {
namespace {

using namespace cooperrisk::eval;

std::string scenario(const std::string& name) {
  return std::string(COOPERRISK_SCENARIO_DIR) + "/" + name + ".yaml";
}

agents::LinkConfig paper_link(double latency_s) {
  agents::LinkConfig link;
  link.latency_fixed_s = latency_s;
  link.position_noise_m = 0.2;
  link.heading_noise_deg = 0.2;
  return link;
}

void print(const char* what, const std::string& scene, const ViewScore& s) {
  std::printf("%-28s %-18s AP@0.5 %.3f  GT %zu  TP %zu  FP %zu  centre error %.3f m (%zu)\n", what,
              scene.c_str(), s.ap.ap.value_or(-1.0), s.ap.ground_truth, s.ap.true_positives,
              s.ap.false_positives, s.mean_position_error_m, s.position_matches);
}

TEST(FusionPipeline, V2xFusionBeatsTheEgoAloneOnTheShippedScenarios) {
  for (const std::string name : {"crossroad_signal", "t_junction", "roundabout"}) {
    PipelineSettings s;
    s.scenario_file = scenario(name);
    s.duration_s = 8.0;
    s.link = paper_link(0.1);
    s.fusions = {fusion_named("v2x", PerceptionMode::kV2x),
                 fusion_named("single", PerceptionMode::kSingle)};
    const PipelineResult r = run_pipeline(s);
    const EvaluationRange range;
    const ViewScore v2x = score_detections(r.ticks.at("v2x"), range);
    const ViewScore single = score_detections(r.ticks.at("single"), range);
    print("model v2x", name, v2x);
    print("model single", name, single);
    std::printf("  (%zu ticks in %.2f s wall)\n", r.ticks.at("v2x").size(), r.wall_s);
    ASSERT_TRUE(v2x.ap.ap && single.ap.ap);
    EXPECT_GT(*v2x.ap.ap, *single.ap.ap + 0.03) << name;
    EXPECT_EQ(r.fusion_counters.at("v2x").wait_timeouts, 0u);
    EXPECT_EQ(r.fusion_counters.at("v2x").frames_rejected, 0u);
  }
}

TEST(FusionPipeline, V2xFusionBeatsTheEgoAloneWithThePclDetector) {
  PipelineSettings s;
  s.scenario_file = scenario("crossroad_signal");
  s.duration_s = 3.0;
  s.detector = agents::DetectorKind::kPcl;
  s.link = paper_link(0.1);
  s.fusions = {fusion_named("v2x", PerceptionMode::kV2x),
               fusion_named("single", PerceptionMode::kSingle)};
  const PipelineResult r = run_pipeline(s);
  const EvaluationRange range;
  const ViewScore v2x = score_detections(r.ticks.at("v2x"), range);
  const ViewScore single = score_detections(r.ticks.at("single"), range);
  print("pcl v2x", "crossroad_signal", v2x);
  print("pcl single", "crossroad_signal", single);
  ASSERT_TRUE(v2x.ap.ap && single.ap.ap);
  EXPECT_GT(*v2x.ap.ap, *single.ap.ap + 0.03);
}

TEST(FusionPipeline, LatencyCompensationPaysAtThreeHundredMilliseconds) {
  PipelineSettings s;
  s.scenario_file = scenario("crossroad_signal");
  s.duration_s = 8.0;
  s.link = paper_link(0.3);
  FusionNodeConfig compensated = fusion_named("compensated", PerceptionMode::kV2x);
  FusionNodeConfig raw = fusion_named("raw", PerceptionMode::kV2x);
  raw.fusion.propagate_stale = false;
  s.fusions = {compensated, raw};
  const PipelineResult r = run_pipeline(s);
  const EvaluationRange range;
  const std::size_t settle = 20;  // tracks need a few ticks before they can tell velocities
  const ViewScore with = score_detections(r.ticks.at("compensated"), range, settle);
  const ViewScore without = score_detections(r.ticks.at("raw"), range, settle);
  print("300 ms, compensated", "crossroad_signal", with);
  print("300 ms, not compensated", "crossroad_signal", without);
  ASSERT_TRUE(with.ap.ap && without.ap.ap);
  EXPECT_GT(*with.ap.ap, *without.ap.ap);
  EXPECT_LT(with.mean_position_error_m, without.mean_position_error_m);
}

// An object the ego's own sensor misses for >= 1 s (10 ticks) while a roadside unit
// detects it: the v2x track matched to it keeps one id through the whole window.
TEST(FusionPipeline, TrackIdsSurviveAnOcclusionOfTheEgoThatARoadsideUnitSees) {
  PipelineSettings s;
  s.scenario_file = scenario("crossroad_signal");
  s.duration_s = 20.0;
  s.link = paper_link(0.1);
  s.fusions = {fusion_named("v2x", PerceptionMode::kV2x)};
  const PipelineResult r = run_pipeline(s);
  const std::vector<ViewRecord>& ticks = r.ticks.at("v2x");

  // Whether `agent` (within communication range of `ego_pose`, when given) detected
  // something within 2 m of `box`.
  auto world_detection_near = [](const std::vector<msg::DetectionFrame>& frames,
                                 const std::string& agent, const msg::Box3& box,
                                 const msg::Pose3* ego_pose = nullptr) {
    for (const msg::DetectionFrame& f : frames) {
      if (f.agent_id != agent) continue;
      if (ego_pose != nullptr &&
          std::hypot(f.sensor_pose.x_m - ego_pose->x_m, f.sensor_pose.y_m - ego_pose->y_m) >
              FusionConfig{}.communication_range_m)
        continue;
      const geometry::Transform3 t = geometry::to_transform(f.sensor_pose);
      for (const msg::Detection& d : f.detections) {
        const msg::Box3 w = geometry::box_to_parent(d.box, t);
        if (std::hypot(w.x_m - box.x_m, w.y_m - box.y_m) < 2.0) return true;
      }
    }
    return false;
  };
  auto track_near = [](const msg::FusedObjects& view,
                       const msg::Box3& local) -> std::optional<std::uint32_t> {
    for (const msg::TrackedObject& o : view.objects) {
      if (std::hypot(o.box.x_m - local.x_m, o.box.y_m - local.y_m) < 2.0) return o.track_id;
    }
    return std::nullopt;
  };

  std::size_t windows = 0, kept = 0;
  for (const std::string ego : {"cav1", "cav2"}) {
    std::map<std::uint32_t, int> hidden_run;               // object -> consecutive hidden ticks
    std::map<std::uint32_t, std::set<std::uint32_t>> ids;  // object -> track ids in the run
    for (std::size_t k = 20; k < ticks.size(); ++k) {      // after the tracks are born
      const ViewRecord& rec = ticks[k];
      const auto view = rec.objects.find(ego);
      if (view == rec.objects.end()) continue;
      const auto& own = r.own_frames.at(rec.truth.stamp_ns);
      const auto shared = r.shared_frames.find(rec.truth.stamp_ns);
      for (const msg::GroundTruthObject& o : rec.truth.objects) {
        if (!o.agent_id.empty()) continue;
        const msg::Box3 local = to_ego_frame(o.box, view->second.ego_pose);
        const bool near_ego = std::hypot(local.x_m, local.y_m) < 45.0;
        const bool ego_sees = world_detection_near(own, ego, o.box);
        bool rsu_sees = false;
        if (shared != r.shared_frames.end()) {
          for (const std::string rsu : {"rsu1", "rsu2"})
            rsu_sees = rsu_sees ||
                       world_detection_near(shared->second, rsu, o.box, &view->second.ego_pose);
        }
        const auto id = track_near(view->second, local);
        if (near_ego && !ego_sees && rsu_sees && id) {
          ++hidden_run[o.object_id];
          ids[o.object_id].insert(*id);
          continue;
        }
        if (hidden_run[o.object_id] >= 10) {  // a window of >= 1 s just ended
          ++windows;
          if (ids[o.object_id].size() == 1) ++kept;
        }
        hidden_run[o.object_id] = 0;
        ids[o.object_id].clear();
      }
    }
  }
  std::printf("occlusion windows >= 1 s seen only by a roadside unit: %zu, id kept in %zu\n",
              windows, kept);
  ASSERT_GE(windows, 3u);
  EXPECT_GE(static_cast<double>(kept), 0.9 * static_cast<double>(windows));
}

}  // namespace
}  // namespace cooperrisk::fusion
