// Validation of received messages: every rule, with the message naming the field.

#include "cooperrisk/msg/validate.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "../bus/sample_messages.hpp"

namespace cooperrisk::test {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

template <class T>
std::string error_of(const T& m) {
  auto e = msg::validate(m);
  return e ? *e : std::string("<valid>");
}

TEST(Validate, EveryFixtureIsValid) {
  msg::for_each_message_type([]<class T>() {
    EXPECT_EQ(error_of(sample<T>(1)), "<valid>") << msg::MessageTraits<T>::wire_name;
  });
  EXPECT_EQ(error_of(sample_risk_map(1)), "<valid>");
}

TEST(Validate, NanAndInfinityNameTheirField) {
  auto f = sample_detection_frame(1);
  f.detections[2].box.yaw_rad = kNan;
  EXPECT_EQ(error_of(f), "DetectionFrame.detections[2].box.yaw_rad: NaN where a finite number is expected");
  auto t = sample_fused_objects(1);
  t.objects[1].covariance[5] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(error_of(t), "FusedObjects.objects[1].covariance[5]: infinite where a finite number is expected");
  auto p = sample_prediction_set(1);
  p.objects[0].modes[1].steps[3].x_m = kNan;
  EXPECT_EQ(error_of(p), "PredictionSet.objects[0].modes[1].steps[3].x_m: NaN where a finite number is expected");
  auto r = sample_risk_map(1, "cav1", msg::CellEncoding::kFloat32, 10, 10);
  r.step_times_s[6] = kNan;
  EXPECT_EQ(error_of(r), "RiskMap.step_times_s[6]: NaN where a finite number is expected");
}

TEST(Validate, RangeRules) {
  auto f = sample_detection_frame(1);
  f.detections[0].score = 1.5F;
  EXPECT_EQ(error_of(f), "DetectionFrame.detections[0].score: must be in [0, 1]");
  f = sample_detection_frame(1);
  f.detections[1].box.width_m = -1;
  EXPECT_EQ(error_of(f), "DetectionFrame.detections[1].box: box sizes must be >= 0");
  auto p = sample_prediction_set(1);
  p.objects[1].modes[0].steps[0].rho = 1.0;
  EXPECT_EQ(error_of(p), "PredictionSet.objects[1].modes[0].steps[0].rho: must be in (-1, 1)");
  p = sample_prediction_set(1);
  p.objects[0].modes[2].steps[1].sigma_y_m = -0.1;
  EXPECT_EQ(error_of(p), "PredictionSet.objects[0].modes[2].steps[1]: sigmas must be >= 0");
  p = sample_prediction_set(1);
  p.objects[0].modes[2].weight = 1.01;
  EXPECT_EQ(error_of(p), "PredictionSet.objects[0].modes[2].weight: must be in [0, 1]");
}

TEST(Validate, KeysMustNotBeEmpty) {
  EXPECT_EQ(error_of(sample_agent_info(1, "")), "AgentInfo.agent_id: key must not be empty");
  EXPECT_EQ(error_of(sample_plan(1, "")), "Plan.ego_id: key must not be empty");
  EXPECT_EQ(error_of(sample_status(1, "")), "Status.node_name: key must not be empty");
}

TEST(Validate, EnumOutOfRangeIsRejected) {
  auto g = sample_ground_truth(1);
  g.objects[3].object_class = static_cast<msg::ObjectClass>(7);
  EXPECT_EQ(error_of(g), "GroundTruth.objects[3].object_class: enumerator 7 is out of range");
  auto s = sample_status(1);
  s.health = static_cast<msg::Health>(4);
  EXPECT_EQ(error_of(s), "Status.health: enumerator 4 is out of range");
}

TEST(Validate, RiskMapGeometryMustMatchItsCells) {
  auto r = sample_risk_map(1, "cav1", msg::CellEncoding::kFloat32, 10, 10);
  r.cols = 100'000;
  r.rows = 10'000;
  r.step_times_s = {0.0};
  EXPECT_EQ(error_of(r), "RiskMap: declares 1000000000 cells (steps x rows x cols), over the limit of 16777216");
  r = sample_risk_map(1, "cav1", msg::CellEncoding::kFloat32, 10, 10);
  r.cells_f32.pop_back();
  EXPECT_EQ(error_of(r), "RiskMap.cells_f32: holds 699 cells but its geometry declares 700");
  r = sample_risk_map(1, "cav1", msg::CellEncoding::kUint16, 10, 10);
  r.cells_f32 = {1.0F};
  EXPECT_EQ(error_of(r), "RiskMap.cells_f32: must be empty for this encoding");
  r = sample_risk_map(1, "cav1", msg::CellEncoding::kUint16, 10, 10);
  r.scale = 0;
  EXPECT_EQ(error_of(r), "RiskMap.scale: must be > 0 for uint16 cells");
  r = sample_risk_map(1, "cav1", msg::CellEncoding::kFloat32, 10, 10);
  r.cells_f32[3] = -1.0F;
  EXPECT_EQ(error_of(r), "RiskMap.cells_f32[3]: risk must be >= 0");
  r.cells_f32[3] = 0.0F;
  r.cell_size_m = 0.0;
  EXPECT_EQ(error_of(r), "RiskMap.cell_size_m: must be > 0");
}

TEST(Validate, LengthLimits) {
  msg::ValidationLimits limits;
  limits.max_sequence_length = 2;
  EXPECT_EQ(*msg::validate(sample_detection_frame(1), limits),
            "DetectionFrame.detections: list of 3 elements exceeds the limit of 2");
  limits = {};
  limits.max_string_length = 3;
  EXPECT_EQ(*msg::validate(sample_status(1), limits),
            "Status.node_name: string of 13 bytes exceeds the limit of 3");
}

}  // namespace
}  // namespace cooperrisk::test
