// Input gate (fusion_server/fusion): every frame and detection rule with its counter
// and message, isolation between agents, silence timeout and resume, NaN handling,
// the agent limit and the config's validate().
#include "cooperrisk/fusion/input_gate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <string>

namespace cooperrisk::fusion {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kT0 = 1'000'000'000'000;

msg::Detection car(double x, double y) {
  return {msg::ObjectClass::kCar, 0.9F, {x, y, -1.0, 4.5, 1.8, 1.6, 0.0}, false, 0.0, 0.0};
}

msg::DetectionFrame frame_of(const std::string& id, std::uint32_t seq, std::int64_t capture_ns,
                             msg::Pose3 pose = {0, 0, 2, 0, 0, 0},
                             std::vector<msg::Detection> dets = {car(10, 0), car(20, 5)}) {
  // Published 50 ms after capture; saturated so the extreme stamps below stay defined.
  const std::int64_t latest = std::numeric_limits<std::int64_t>::max() - 50 * kMs;
  const std::int64_t publish_ns =
      capture_ns > latest ? std::numeric_limits<std::int64_t>::max() : capture_ns + 50 * kMs;
  return {id, seq, capture_ns, publish_ns, pose, std::move(dets)};
}

msg::AgentInfo info_of(const std::string& id, double range_m) {
  return {id, msg::AgentKind::kRsu, kT0, {}, {}, range_m};
}

std::map<std::string, std::uint64_t> nonzero(const GateCounters& c) {
  std::map<std::string, std::uint64_t> out;
  c.for_each([&](const char* name, std::uint64_t v) {
    if (v != 0) out[name] = v;
  });
  return out;
}

using Counts = std::map<std::string, std::uint64_t>;

TEST(InputGate, AcceptsACleanFrameAndServesIt) {
  InputGate gate;
  const FrameVerdict v = gate.on_frame(frame_of("cav1", 1, kT0), kT0 + 80 * kMs);
  EXPECT_TRUE(v.accepted());
  EXPECT_EQ(v.detections_accepted, 2U);
  EXPECT_TRUE(v.problem.empty());
  const auto frames = gate.active_frames(kT0 + 100 * kMs);
  ASSERT_EQ(frames.size(), 1U);
  EXPECT_EQ(frames[0].agent_id, "cav1");
  EXPECT_EQ(frames[0].capture_stamp_ns, kT0);
  EXPECT_EQ(frames[0].detections.size(), 2U);
  EXPECT_FALSE(frames[0].ego_own);
  EXPECT_EQ(nonzero(gate.agent("cav1")->counters),
            (Counts{{"frames_received", 1}, {"frames_accepted", 1}, {"detections_accepted", 2}}));
}

TEST(InputGate, ActiveFramesAreOrderedByIdAndMarkTheEgo) {
  InputGate gate;
  for (const char* id : {"rsu1", "cav2", "cav1"}) (void)gate.on_frame(frame_of(id, 1, kT0), kT0);
  const auto frames = gate.active_frames(kT0, "cav2");
  ASSERT_EQ(frames.size(), 3U);
  EXPECT_EQ(frames[0].agent_id, "cav1");
  EXPECT_EQ(frames[1].agent_id, "cav2");
  EXPECT_EQ(frames[2].agent_id, "rsu1");
  EXPECT_FALSE(frames[0].ego_own);
  EXPECT_TRUE(frames[1].ego_own);
  EXPECT_FALSE(frames[2].ego_own);
}

// Sends `bad` from rsu1 between clean frames of cav1, and checks the rejection is
// counted under `counter` with a message naming `field`, and that cav1 is untouched.
void expect_frame_rejected(const msg::DetectionFrame& bad, std::int64_t now_ns, FrameRejection why,
                           const std::string& counter, const std::string& field, InputGate& gate) {
  (void)gate.on_frame(frame_of("cav1", 1, now_ns - 100 * kMs), now_ns);
  const FrameVerdict v = gate.on_frame(bad, now_ns);
  EXPECT_EQ(v.rejection, why);
  EXPECT_FALSE(v.accepted());
  EXPECT_NE(v.problem.find("agent rsu1 frame " + std::to_string(bad.sequence_number) + ": "),
            std::string::npos)
      << v.problem;
  EXPECT_NE(v.problem.find(field), std::string::npos) << v.problem;
  EXPECT_NE(v.problem.find("; frame dropped"), std::string::npos) << v.problem;
  const GateCounters& c = gate.agent("rsu1")->counters;
  EXPECT_EQ(c.frames_rejected_pose + c.frames_rejected_future + c.frames_rejected_stale +
                c.frames_rejected_sequence + c.frames_rejected_speed,
            1U);
  EXPECT_EQ(nonzero(c)[counter], 1U) << counter;
  EXPECT_EQ(gate.agent("rsu1")->last_problem, v.problem);
  EXPECT_TRUE(gate.on_frame(frame_of("cav1", 2, now_ns), now_ns).accepted());
  EXPECT_EQ(nonzero(gate.agent("cav1")->counters),
            (Counts{{"frames_received", 2}, {"frames_accepted", 2}, {"detections_accepted", 4}}));
}

TEST(InputGate, RejectsANonFinitePose) {
  for (int field = 0; field < 6; ++field) {
    InputGate gate;
    msg::Pose3 pose{1, 2, 3, 0, 0.1, 0.2};
    double* fields[] = {&pose.x_m,      &pose.y_m,       &pose.z_m,
                        &pose.roll_rad, &pose.pitch_rad, &pose.yaw_rad};
    *fields[field] = field % 2 == 0 ? kNan : std::numeric_limits<double>::infinity();
    expect_frame_rejected(frame_of("rsu1", 5, kT0, pose), kT0, FrameRejection::kPose,
                          "frames_rejected_pose", "sensor_pose = (", gate);
    EXPECT_EQ(gate.active_frames(kT0).size(), 1U);  // only cav1
  }
}

TEST(InputGate, RejectsFutureAndStaleCaptureStamps) {
  InputGate gate;
  expect_frame_rejected(frame_of("rsu1", 1, kT0 + 51 * kMs), kT0, FrameRejection::kFuture,
                        "frames_rejected_future", "capture_stamp_ns = ", gate);
  InputGate gate2;
  expect_frame_rejected(frame_of("rsu1", 1, kT0 - 1001 * kMs), kT0, FrameRejection::kStale,
                        "frames_rejected_stale", "max_age_s = 1 s", gate2);
  // Within the skew allowance and exactly at the age limit: accepted.
  InputGate gate3;
  EXPECT_TRUE(gate3.on_frame(frame_of("rsu1", 1, kT0 + 50 * kMs), kT0).accepted());
  EXPECT_TRUE(gate3.on_frame(frame_of("rsu1", 2, kT0 - 1000 * kMs), kT0).accepted());
  // Extreme stamps are stale, without overflow.
  InputGate gate4;
  const FrameVerdict v =
      gate4.on_frame(frame_of("rsu1", 1, std::numeric_limits<std::int64_t>::min()), kT0);
  EXPECT_EQ(v.rejection, FrameRejection::kStale);
  EXPECT_EQ(
      gate4.on_frame(frame_of("rsu1", 2, std::numeric_limits<std::int64_t>::max()), kT0).rejection,
      FrameRejection::kFuture);
}

TEST(InputGate, RejectsRepeatedAndOldSequenceNumbers) {
  InputGate gate;
  ASSERT_TRUE(gate.on_frame(frame_of("rsu1", 17, kT0 - 200 * kMs), kT0).accepted());
  expect_frame_rejected(frame_of("rsu1", 17, kT0 - 100 * kMs), kT0, FrameRejection::kSequence,
                        "frames_rejected_sequence",
                        "sequence_number = 17, expected greater than 17", gate);
  EXPECT_EQ(gate.on_frame(frame_of("rsu1", 16, kT0 - 50 * kMs), kT0).rejection,
            FrameRejection::kSequence);
  EXPECT_TRUE(gate.on_frame(frame_of("rsu1", 18, kT0), kT0).accepted());
  EXPECT_EQ(gate.agent("rsu1")->counters.frames_rejected_sequence, 2U);
  // The kept frame is the newest accepted one.
  EXPECT_EQ(gate.active_frames(kT0)[1].capture_stamp_ns, kT0);
}

TEST(InputGate, RejectsAnImpliedAgentSpeedAboveTheLimit) {
  InputGate gate;
  ASSERT_TRUE(gate.on_frame(frame_of("rsu1", 1, kT0 - 100 * kMs), kT0).accepted());
  // 100 m in 0.1 s.
  expect_frame_rejected(frame_of("rsu1", 2, kT0, {100, 0, 2, 0, 0, 0}), kT0, FrameRejection::kSpeed,
                        "frames_rejected_speed", "sensor_pose moved 100 m", gate);
  // A 2.5 m pose-noise jump is within the 3 m allowance; 3 m + 6.9 m in 0.1 s at 70 m/s
  // too; 3 m + 7.2 m is not.
  EXPECT_TRUE(
      gate.on_frame(frame_of("rsu1", 3, kT0 + 100 * kMs, {2.5, 0, 2, 0, 0, 0}), kT0 + 100 * kMs)
          .accepted());
  EXPECT_TRUE(
      gate.on_frame(frame_of("rsu1", 4, kT0 + 200 * kMs, {12.4, 0, 2, 0, 0, 0}), kT0 + 200 * kMs)
          .accepted());
  EXPECT_EQ(
      gate.on_frame(frame_of("rsu1", 5, kT0 + 300 * kMs, {22.6, 0, 2, 0, 0, 0}), kT0 + 300 * kMs)
          .rejection,
      FrameRejection::kSpeed);
}

// One frame of rsu1 with a clean detection and `bad` at index 3.
FrameVerdict send_with_bad_detection(InputGate& gate, const msg::Detection& bad,
                                     msg::Pose3 pose = {0, 0, 2, 0, 0, 0}) {
  return gate.on_frame(frame_of("rsu1", 17, kT0, pose, {car(5, 0), car(6, 3), car(7, -3), bad}),
                       kT0);
}

TEST(InputGate, DropsAnOversizeDetectionWithTheDocumentedMessage) {
  InputGate gate;
  msg::Detection bad = car(30, 0);
  bad.box.length_m = 40.0;
  const FrameVerdict v = send_with_bad_detection(gate, bad);
  EXPECT_TRUE(v.accepted());
  EXPECT_EQ(v.detections_accepted, 3U);
  EXPECT_EQ(v.detections_rejected, 1U);
  EXPECT_EQ(v.problem,
            "agent rsu1 frame 17: detection 3: box.length_m = 40, expected in [0.2, 25] m; "
            "detection dropped");
  EXPECT_EQ(gate.agent("rsu1")->counters.detections_rejected_size, 1U);
  EXPECT_EQ(gate.active_frames(kT0)[0].detections.size(), 3U);
}

TEST(InputGate, EveryDetectionRuleHasItsCounter) {
  struct Case {
    const char* counter;
    const char* field;
    msg::Detection detection;
  };
  std::vector<Case> cases;
  auto add = [&](const char* counter, const char* field, auto edit) {
    msg::Detection d = car(30, 0);
    edit(d);
    cases.push_back({counter, field, d});
  };
  add("detections_rejected_nonfinite", "box.x_m = nan", [](auto& d) { d.box.x_m = kNan; });
  add("detections_rejected_nonfinite", "box.yaw_rad = inf",
      [](auto& d) { d.box.yaw_rad = std::numeric_limits<double>::infinity(); });
  add("detections_rejected_nonfinite", "score = nan",
      [](auto& d) { d.score = std::numeric_limits<float>::quiet_NaN(); });
  // NaN velocity is garbage even when has_velocity says it is not to be read.
  add("detections_rejected_nonfinite", "vy_mps = nan", [](auto& d) { d.vy_mps = kNan; });
  add("detections_rejected_class", "object_class = 99",
      [](auto& d) { d.object_class = static_cast<msg::ObjectClass>(99); });
  add("detections_rejected_score", "score = 1.5", [](auto& d) { d.score = 1.5F; });
  add("detections_rejected_score", "score = -0.1", [](auto& d) { d.score = -0.1F; });
  add("detections_rejected_size", "box.width_m = 0.1", [](auto& d) { d.box.width_m = 0.1; });
  add("detections_rejected_size", "box.height_m = -1.6", [](auto& d) { d.box.height_m = -1.6; });
  add("detections_rejected_speed", "|velocity| = 80", [](auto& d) {
    d.has_velocity = true;
    d.vx_mps = 48.0;
    d.vy_mps = 64.0;
  });
  for (const Case& c : cases) {
    InputGate gate;
    (void)gate.on_frame(frame_of("cav1", 1, kT0), kT0);
    const FrameVerdict v = send_with_bad_detection(gate, c.detection);
    EXPECT_TRUE(v.accepted()) << c.counter;
    EXPECT_EQ(v.detections_rejected, 1U) << c.counter;
    EXPECT_NE(v.problem.find(std::string("detection 3: ") + c.field), std::string::npos)
        << v.problem;
    const Counts counts = nonzero(gate.agent("rsu1")->counters);
    EXPECT_EQ(counts.count(c.counter), 1U) << v.problem;
    EXPECT_EQ(gate.agent("cav1")->counters.detections_accepted, 2U);
    EXPECT_TRUE(gate.agent("cav1")->first_problem.empty());
  }
}

TEST(InputGate, SensorRangeAppliesOnceDeclaredAndIsHorizontal) {
  InputGate gate;
  const msg::Detection far = car(60, 0);
  EXPECT_EQ(send_with_bad_detection(gate, far).detections_rejected, 0U);  // no info yet
  EXPECT_FALSE(gate.on_agent_info(info_of("rsu1", kNan), kT0));
  EXPECT_FALSE(gate.on_agent_info(info_of("rsu1", 0.0), kT0));
  EXPECT_EQ(gate.agent("rsu1")->counters.infos_rejected, 2U);
  EXPECT_FALSE(gate.agent("rsu1")->sensor_range_m.has_value());
  ASSERT_TRUE(gate.on_agent_info(info_of("rsu1", 50.0), kT0));
  EXPECT_EQ(gate.agent("rsu1")->kind, msg::AgentKind::kRsu);

  // Pitched 60 deg: a centre 56 m along the sensor's x is 28 m away horizontally.
  const double pitch = std::numbers::pi / 3;
  InputGate tilted;
  ASSERT_TRUE(tilted.on_agent_info(info_of("rsu1", 50.0), kT0));
  EXPECT_EQ(
      send_with_bad_detection(tilted, car(56, 0), {0, 0, 40, 0, pitch, 0}).detections_rejected, 0U);

  InputGate level;
  ASSERT_TRUE(level.on_agent_info(info_of("rsu1", 50.0), kT0));
  EXPECT_EQ(send_with_bad_detection(level, car(52.9, 0)).detections_rejected, 0U);  // margin
  const FrameVerdict v = level.on_frame(
      frame_of("rsu1", 18, kT0 + 100 * kMs, {0, 0, 2, 0, 0, 0}, {car(53.5, 0)}), kT0 + 100 * kMs);
  EXPECT_EQ(v.detections_rejected, 1U);
  EXPECT_NE(v.problem.find("horizontal range = 53.5"), std::string::npos) << v.problem;
  EXPECT_EQ(level.agent("rsu1")->counters.detections_rejected_range, 1U);
}

TEST(InputGate, RejectedFramesDoNotReplaceTheNewestOneAndNanNeverBecomesZero) {
  InputGate gate;
  ASSERT_TRUE(gate.on_frame(frame_of("rsu1", 1, kT0, {7, 8, 2, 0, 0, 0}), kT0).accepted());
  (void)gate.on_frame(frame_of("rsu1", 2, kT0 + 100 * kMs, {kNan, 8, 2, 0, 0, 0}), kT0 + 100 * kMs);
  const auto frames = gate.active_frames(kT0 + 100 * kMs);
  ASSERT_EQ(frames.size(), 1U);
  EXPECT_EQ(frames[0].sensor_pose.x_m, 7.0);
  EXPECT_EQ(frames[0].capture_stamp_ns, kT0);
}

TEST(InputGate, FirstAndLastProblemsAreKeptPerAgent) {
  InputGate gate;
  (void)gate.on_frame(frame_of("rsu1", 5, kT0 + 500 * kMs), kT0);
  (void)gate.on_frame(frame_of("rsu1", 6, kT0 - 5000 * kMs), kT0);
  const AgentGateStatus* s = gate.agent("rsu1");
  EXPECT_NE(s->first_problem.find("agent rsu1 frame 5: capture_stamp_ns"), std::string::npos);
  EXPECT_NE(s->last_problem.find("agent rsu1 frame 6: capture_stamp_ns"), std::string::npos);
  EXPECT_NE(s->last_problem.find("5 s old"), std::string::npos) << s->last_problem;
}

TEST(InputGate, SilentAgentIsDroppedAndComesBackWhenItResumes) {
  InputGate gate;
  ASSERT_TRUE(gate.on_frame(frame_of("rsu1", 100, kT0), kT0).accepted());
  ASSERT_TRUE(gate.on_frame(frame_of("cav1", 1, kT0), kT0).accepted());
  EXPECT_EQ(gate.active_frames(kT0 + 1000 * kMs).size(), 2U);  // exactly at the timeout
  ASSERT_TRUE(gate.on_frame(frame_of("cav1", 2, kT0 + 1500 * kMs), kT0 + 1500 * kMs).accepted());
  const auto later = gate.active_frames(kT0 + 1500 * kMs);
  ASSERT_EQ(later.size(), 1U);
  EXPECT_EQ(later[0].agent_id, "cav1");

  // rsu1 restarts: its sequence begins again at 0 and it stands elsewhere. Both would
  // be refused while it was active; after the timeout they start a fresh history.
  const std::int64_t back = kT0 + 2000 * kMs;
  const FrameVerdict v = gate.on_frame(frame_of("rsu1", 0, back, {200, 0, 2, 0, 0, 0}), back);
  EXPECT_TRUE(v.accepted()) << v.problem;
  EXPECT_EQ(gate.agent("rsu1")->counters.resumes, 1U);
  EXPECT_EQ(gate.active_frames(back).size(), 2U);
  EXPECT_EQ(gate.on_frame(frame_of("rsu1", 0, back + 100 * kMs), back + 100 * kMs).rejection,
            FrameRejection::kSequence);
}

TEST(InputGate, SequenceRestartWhileActiveIsRefusedUntilTheTimeout) {
  InputGate gate;
  ASSERT_TRUE(gate.on_frame(frame_of("rsu1", 500, kT0), kT0).accepted());
  for (int k = 1; k <= 10; ++k) {
    const std::int64_t now = kT0 + k * 100 * kMs;
    EXPECT_FALSE(
        gate.on_frame(frame_of("rsu1", static_cast<std::uint32_t>(k), now), now).accepted());
  }
  const std::int64_t now = kT0 + 1100 * kMs;
  EXPECT_TRUE(gate.on_frame(frame_of("rsu1", 11, now), now).accepted());
  EXPECT_EQ(gate.agent("rsu1")->counters.frames_rejected_sequence, 10U);
}

TEST(InputGate, NewAgentsBeyondTheLimitAreRefusedWithoutHarmingKnownOnes) {
  InputGateConfig config;
  config.max_agents = 2;
  InputGate gate(config);
  ASSERT_TRUE(gate.on_frame(frame_of("cav1", 1, kT0), kT0).accepted());
  ASSERT_TRUE(gate.on_agent_info(info_of("rsu1", 100.0), kT0));
  const FrameVerdict v = gate.on_frame(frame_of("x9", 1, kT0), kT0);
  EXPECT_EQ(v.rejection, FrameRejection::kAgentLimit);
  EXPECT_FALSE(gate.on_agent_info(info_of("x10", 100.0), kT0));
  EXPECT_EQ(gate.agent("x9"), nullptr);
  EXPECT_TRUE(gate.on_frame(frame_of("rsu1", 1, kT0), kT0).accepted());
  const GateCounters totals = gate.totals();
  EXPECT_EQ(totals.frames_rejected_agent_limit, 1U);
  EXPECT_EQ(totals.infos_rejected, 1U);
  EXPECT_EQ(totals.frames_accepted, 2U);
  EXPECT_EQ(totals.frames_received, 3U);
  EXPECT_EQ(gate.agents().size(), 2U);
}

TEST(InputGateConfigTest, ValidateNamesTheKeyAndTheConstructorRefuses) {
  EXPECT_FALSE(validate(InputGateConfig{}).has_value());
  InputGateConfig c;
  c.max_age_s = 0.0;
  EXPECT_EQ(validate(c).value_or(""), "input_gate.max_age_s = 0, expected finite and > 0");
  c = {};
  c.max_size_m = 0.1;
  EXPECT_EQ(validate(c).value_or(""),
            "input_gate.max_size_m = 0.1, expected finite and > min_size_m");
  c = {};
  c.max_speed_mps = kNan;
  EXPECT_EQ(validate(c).value_or(""), "input_gate.max_speed_mps = nan, expected finite and > 0");
  c = {};
  c.max_agents = 0;
  EXPECT_EQ(validate(c).value_or(""), "input_gate.max_agents = 0, expected >= 1");
  c = {};
  c.agent_timeout_s = -1.0;
  EXPECT_THROW({ const InputGate gate(c); }, std::invalid_argument);
}

}  // namespace
}  // namespace cooperrisk::fusion
