#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "cooperrisk/agents/link_config.hpp"
#include "cooperrisk/agents/v2x_link.hpp"
#include "cooperrisk/core/config.hpp"

namespace cooperrisk::agents {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr std::int64_t kTickNs = 100'000'000;  // the 10 Hz stream

// A frame of agent cav1 captured at tick `tick`: body at (10, 20) heading 30 deg, the
// sensor 1.9 m above the body origin, two detections.
LinkFrame make_frame(std::uint32_t tick) {
  LinkFrame f;
  f.info.agent_id = "cav1";
  f.info.stamp_ns = tick * kTickNs;
  f.info.shared_pose = {10.0, 20.0, 0.0, 0.0, 0.0, 30.0 * kDeg};
  f.info.sensor_extrinsics = {0.0, 0.0, 1.9, 0.0, 0.0, 0.0};
  f.info.sensor_range_m = 120.0;
  f.detections.agent_id = "cav1";
  f.detections.sequence_number = tick;
  f.detections.capture_stamp_ns = tick * kTickNs;
  f.detections.sensor_pose = {10.0, 20.0, 1.9, 0.0, 0.0, 30.0 * kDeg};
  msg::Detection d;
  d.object_class = msg::ObjectClass::kCar;
  d.score = 0.9F;
  d.box = {12.0, -3.0, -1.1, 4.5, 1.8, 1.5, 0.2};
  f.detections.detections = {d, d};
  f.detections.detections[1].box.x_m = 25.0;
  return f;
}

LinkConfig clean_config() {
  LinkConfig c = LinkConfig::perfect();
  c.seed = 42;
  return c;
}

// Sample mean and standard deviation.
struct Moments {
  double mean = 0.0;
  double stddev = 0.0;
};
Moments moments(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x;
  const double mean = sum / static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - mean) * (x - mean);
  return {mean, std::sqrt(ss / static_cast<double>(v.size() - 1))};
}

// Tolerances for the statistical tests: 4 standard errors (a fixed seed makes them
// deterministic; 4 SE keeps them valid for any seed with probability > 0.9999).
double mean_tolerance(double sigma, std::size_t n) {
  return 4.0 * sigma / std::sqrt(static_cast<double>(n));
}
double stddev_tolerance(double sigma, std::size_t n) {
  return 4.0 * sigma / std::sqrt(2.0 * static_cast<double>(n));
}

TEST(V2xLinkTest, FixedLatencyOf300MsArrivesThreeTicksLateInSimTime) {
  LinkConfig c = clean_config();
  c.latency_fixed_s = 0.3;
  V2xLink link(c);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> arrivals;  // (captured, popped) ticks
  for (std::uint32_t tick = 0; tick < 20; ++tick) {
    if (tick < 15) {
      const SubmitResult r = link.submit(make_frame(tick));
      ASSERT_EQ(r.status, SubmitStatus::kScheduled);
      EXPECT_EQ(r.latency_ns, 300'000'000);
      EXPECT_EQ(r.delivery_ns, (tick + 3) * kTickNs);
    }
    for (const LinkFrame& f : link.pop_due(tick * kTickNs)) {
      arrivals.emplace_back(f.detections.sequence_number, tick);
      EXPECT_EQ(f.detections.publish_stamp_ns, tick * kTickNs);
      EXPECT_EQ(f.detections.capture_stamp_ns, (tick - 3) * kTickNs);
    }
  }
  ASSERT_EQ(arrivals.size(), 15U);
  for (const auto& [captured, popped] : arrivals) EXPECT_EQ(popped, captured + 3);
  EXPECT_EQ(link.counters(), (LinkCounters{15, 15, 0, 0}));
}

TEST(V2xLinkTest, NothingArrivesBeforeItsDeliveryTime) {
  LinkConfig c = clean_config();
  c.latency_fixed_s = 0.25;
  V2xLink link(c);
  ASSERT_EQ(link.submit(make_frame(0)).status, SubmitStatus::kScheduled);
  EXPECT_EQ(link.next_delivery_ns(), 250'000'000);
  EXPECT_TRUE(link.pop_due(249'999'999).empty());
  EXPECT_EQ(link.pending(), 1U);
  EXPECT_EQ(link.pop_due(250'000'000).size(), 1U);
  EXPECT_EQ(link.next_delivery_ns(), std::nullopt);
}

TEST(V2xLinkTest, PositionNoiseHasTheConfiguredSpreadAndIsFreshEveryFrame) {
  LinkConfig c = clean_config();
  c.position_noise_m = 0.5;
  c.heading_noise_deg = 0.8;
  V2xLink link(c);
  constexpr std::size_t kFrames = 4000;
  std::vector<double> dx;
  std::vector<double> dy;
  std::vector<double> dyaw;
  const LinkFrame clean = make_frame(0);
  for (std::uint32_t i = 0; i < kFrames; ++i) {
    ASSERT_EQ(link.submit(make_frame(i)).status, SubmitStatus::kScheduled);
    for (const LinkFrame& f : link.pop_due(i * kTickNs)) {
      dx.push_back(f.info.shared_pose.x_m - clean.info.shared_pose.x_m);
      dy.push_back(f.info.shared_pose.y_m - clean.info.shared_pose.y_m);
      dyaw.push_back(std::remainder(f.info.shared_pose.yaw_rad - clean.info.shared_pose.yaw_rad,
                                    2.0 * std::numbers::pi));
    }
  }
  ASSERT_EQ(dx.size(), kFrames);
  for (const auto& [values, sigma] :
       {std::pair{&dx, 0.5}, std::pair{&dy, 0.5}, std::pair{&dyaw, 0.8 * kDeg}}) {
    const Moments m = moments(*values);
    EXPECT_NEAR(m.mean, 0.0, mean_tolerance(sigma, kFrames));
    EXPECT_NEAR(m.stddev, sigma, stddev_tolerance(sigma, kFrames));
  }
  // Fresh draw per frame (no OpenCOOD-style constant bias): consecutive errors and the
  // x and y errors are uncorrelated, |r| < 4 / sqrt(N).
  double lag1 = 0.0;
  double xy = 0.0;
  for (std::size_t i = 0; i < kFrames; ++i) {
    if (i > 0) lag1 += dx[i] * dx[i - 1];
    xy += dx[i] * dy[i];
  }
  const double norm = static_cast<double>(kFrames) * 0.25;
  EXPECT_LT(std::abs(lag1 / norm), 4.0 / std::sqrt(static_cast<double>(kFrames)));
  EXPECT_LT(std::abs(xy / norm), 4.0 / std::sqrt(static_cast<double>(kFrames)));
}

TEST(V2xLinkTest, SharedPoseAndSensorPoseGetTheSameDrawAndDetectionsStayInTheSensorFrame) {
  LinkConfig c = clean_config();
  c.position_noise_m = 0.7;
  c.heading_noise_deg = 1.0;
  V2xLink link(c);
  const LinkFrame clean = make_frame(0);
  const SubmitResult r = link.submit(clean);
  ASSERT_EQ(r.status, SubmitStatus::kScheduled);
  const std::vector<LinkFrame> out = link.pop_due(0);
  ASSERT_EQ(out.size(), 1U);
  const msg::Pose3& body = out[0].info.shared_pose;
  const msg::Pose3& sensor = out[0].detections.sensor_pose;
  // The sensor sits above the body origin: both get exactly the drawn (dx, dy, dyaw).
  EXPECT_DOUBLE_EQ(body.x_m, 10.0 + r.noise.dx_m);
  EXPECT_DOUBLE_EQ(body.y_m, 20.0 + r.noise.dy_m);
  EXPECT_DOUBLE_EQ(body.yaw_rad, 30.0 * kDeg + r.noise.dyaw_rad);
  EXPECT_DOUBLE_EQ(sensor.x_m, body.x_m);
  EXPECT_DOUBLE_EQ(sensor.y_m, body.y_m);
  EXPECT_DOUBLE_EQ(sensor.z_m, 1.9);
  EXPECT_DOUBLE_EQ(sensor.yaw_rad, body.yaw_rad);
  EXPECT_NE(body, clean.info.shared_pose);  // the clean pose never leaves
  EXPECT_EQ(out[0].detections.detections, clean.detections.detections);
  EXPECT_EQ(out[0].info.sensor_extrinsics, clean.info.sensor_extrinsics);
}

TEST(V2xLinkTest, PoseNoiseMovesAnOffsetSensorRigidlyWithTheBody) {
  // Sensor 1.5 m ahead and 0.5 m left of the body origin, body heading 90 deg: the
  // sensor is at (body.x - 0.5, body.y + 1.5). Turn the body by 10 deg and shift it.
  msg::Pose3 body{3.0, 4.0, 0.0, 0.0, 0.0, 90.0 * kDeg};
  msg::Pose3 sensor{2.5, 5.5, 1.7, 0.01, -0.02, 90.0 * kDeg};
  const PoseNoise noise{0.3, -0.2, 10.0 * kDeg};
  apply_pose_noise(noise, body, sensor);
  EXPECT_NEAR(body.x_m, 3.3, 1e-12);
  EXPECT_NEAR(body.y_m, 3.8, 1e-12);
  EXPECT_NEAR(body.yaw_rad, 100.0 * kDeg, 1e-12);
  // Lever arm (-0.5, 1.5) turned by 10 deg, from the noisy body origin.
  const double c = std::cos(10.0 * kDeg);
  const double s = std::sin(10.0 * kDeg);
  EXPECT_NEAR(sensor.x_m, 3.3 + (c * -0.5 - s * 1.5), 1e-12);
  EXPECT_NEAR(sensor.y_m, 3.8 + (s * -0.5 + c * 1.5), 1e-12);
  EXPECT_DOUBLE_EQ(sensor.z_m, 1.7);
  EXPECT_DOUBLE_EQ(sensor.roll_rad, 0.01);
  EXPECT_DOUBLE_EQ(sensor.pitch_rad, -0.02);
  EXPECT_NEAR(sensor.yaw_rad, 100.0 * kDeg, 1e-12);
}

TEST(V2xLinkTest, YawIsWrappedAfterNoiseAndAZeroErrorChangesNoBit) {
  msg::Pose3 body{0.1, 0.2, 0.3, 0.0, 0.0, 3.14};
  msg::Pose3 sensor{0.3, 0.7, 2.0, 0.0, 0.0, 3.14};
  const msg::Pose3 body0 = body;
  const msg::Pose3 sensor0 = sensor;
  apply_pose_noise({}, body, sensor);
  EXPECT_EQ(body, body0);
  EXPECT_EQ(sensor, sensor0);
  apply_pose_noise({0.0, 0.0, 0.01}, body, sensor);
  EXPECT_NEAR(body.yaw_rad, 3.15 - 2.0 * std::numbers::pi, 1e-12);
  EXPECT_NEAR(sensor.yaw_rad, 3.15 - 2.0 * std::numbers::pi, 1e-12);
}

TEST(V2xLinkTest, PerfectLinkPassesFramesThroughUnchanged) {
  V2xLink link(LinkConfig::perfect());
  for (std::uint32_t i = 0; i < 50; ++i) {
    LinkFrame f = make_frame(i);
    ASSERT_EQ(link.submit(f).status, SubmitStatus::kScheduled);
    const std::vector<LinkFrame> out = link.pop_due(f.detections.capture_stamp_ns);
    ASSERT_EQ(out.size(), 1U);
    f.detections.publish_stamp_ns = f.detections.capture_stamp_ns;
    EXPECT_EQ(out[0], f);
  }
  EXPECT_EQ(link.counters(), (LinkCounters{50, 50, 0, 0}));
}

TEST(V2xLinkTest, DropRateMatchesTheProbability) {
  LinkConfig c = clean_config();
  c.drop_probability = 0.2;
  V2xLink link(c);
  constexpr std::size_t kFrames = 5000;
  for (std::uint32_t i = 0; i < kFrames; ++i) {
    const SubmitStatus s = link.submit(make_frame(i)).status;
    ASSERT_NE(s, SubmitStatus::kRejected);
  }
  const double rate = static_cast<double>(link.counters().dropped) / kFrames;
  EXPECT_NEAR(rate, 0.2, 4.0 * std::sqrt(0.2 * 0.8 / kFrames));
  EXPECT_EQ(link.counters().dropped + link.pending(), kFrames);
  (void)link.pop_due(std::numeric_limits<std::int64_t>::max());
  const LinkCounters& n = link.counters();
  EXPECT_EQ(n.submitted, n.rejected + n.dropped + n.delivered);
}

TEST(V2xLinkTest, SameSeedAndCallsGiveTheSameRunAndAnotherSeedDoesNot) {
  LinkConfig c = clean_config();
  c.latency_fixed_s = 0.1;
  c.jitter = {JitterKind::kExponential, 0.0, 0.05, 0.0};
  c.drop_probability = 0.1;
  c.position_noise_m = 0.5;
  c.heading_noise_deg = 0.5;
  const auto run = [](const LinkConfig& config) {
    V2xLink link(config);
    std::vector<LinkFrame> out;
    for (std::uint32_t i = 0; i < 200; ++i) {
      (void)link.submit(make_frame(i));
      for (LinkFrame& f : link.pop_due(i * kTickNs)) out.push_back(std::move(f));
    }
    return out;
  };
  EXPECT_EQ(run(c), run(c));
  LinkConfig other = c;
  other.seed = 43;
  EXPECT_NE(run(c), run(other));
}

TEST(V2xLinkTest, SweepPointsShareTheirDrawsAcrossModels) {
  // Common random numbers: the pose error of frame i does not depend on the jitter or
  // loss model, and doubling sigma doubles the very same errors.
  LinkConfig a = clean_config();
  a.position_noise_m = 0.4;
  a.heading_noise_deg = 0.4;
  LinkConfig b = a;
  b.jitter = {JitterKind::kNormalTruncated, 0.0, 0.02, 0.05};
  b.drop_probability = 0.3;
  b.position_noise_m = 0.8;
  b.heading_noise_deg = 0.8;
  V2xLink la(a);
  V2xLink lb(b);
  for (std::uint32_t i = 0; i < 100; ++i) {
    const SubmitResult ra = la.submit(make_frame(i));
    const SubmitResult rb = lb.submit(make_frame(i));
    EXPECT_DOUBLE_EQ(rb.noise.dx_m, 2.0 * ra.noise.dx_m);
    EXPECT_DOUBLE_EQ(rb.noise.dy_m, 2.0 * ra.noise.dy_m);
    EXPECT_DOUBLE_EQ(rb.noise.dyaw_rad, 2.0 * ra.noise.dyaw_rad);
  }
}

// Latencies of `frames` frames under `config`, from submit().
std::vector<double> latencies_s(const LinkConfig& config, std::size_t frames) {
  V2xLink link(config);
  std::vector<double> out;
  for (std::uint32_t i = 0; i < frames; ++i) {
    out.push_back(static_cast<double>(link.submit(make_frame(i)).latency_ns) * 1e-9);
  }
  return out;
}

TEST(V2xLinkTest, UniformJitterSpansZeroToD) {
  LinkConfig c = clean_config();
  c.latency_fixed_s = 0.1;
  c.jitter = {JitterKind::kUniform, 0.2, 0.0, 0.0};
  constexpr std::size_t kN = 4000;
  const std::vector<double> l = latencies_s(c, kN);
  for (double x : l) {
    EXPECT_GE(x, 0.1);
    EXPECT_LE(x, 0.3);
  }
  const double sigma = 0.2 / std::sqrt(12.0);
  const Moments m = moments(l);
  EXPECT_NEAR(m.mean, 0.2, mean_tolerance(sigma, kN));
  EXPECT_NEAR(m.stddev, sigma, stddev_tolerance(sigma, kN));
}

TEST(V2xLinkTest, TruncatedNormalJitterIsNeverNegative) {
  // N(0, s) truncated at 0 is the half-normal: mean s sqrt(2/pi), sd s sqrt(1 - 2/pi).
  LinkConfig c = clean_config();
  c.latency_fixed_s = 0.05;
  c.jitter = {JitterKind::kNormalTruncated, 0.0, 0.0, 0.04};
  constexpr std::size_t kN = 4000;
  const std::vector<double> l = latencies_s(c, kN);
  std::vector<double> jitter;
  for (double x : l) {
    EXPECT_GE(x, 0.05);
    jitter.push_back(x - 0.05);
  }
  const double sd = 0.04 * std::sqrt(1.0 - 2.0 / std::numbers::pi);
  const Moments m = moments(jitter);
  EXPECT_NEAR(m.mean, 0.04 * std::sqrt(2.0 / std::numbers::pi), mean_tolerance(sd, kN));
  EXPECT_NEAR(m.stddev, sd, stddev_tolerance(sd, kN));
}

TEST(V2xLinkTest, ExponentialJitterHasItsMean) {
  LinkConfig c = clean_config();
  c.jitter = {JitterKind::kExponential, 0.0, 0.03, 0.0};
  constexpr std::size_t kN = 4000;
  const Moments m = moments(latencies_s(c, kN));
  EXPECT_NEAR(m.mean, 0.03, mean_tolerance(0.03, kN));
}

TEST(V2xLinkTest, CompositeLatencyAddsPayloadOverBandwidthAndProcessing) {
  // REFERENCE §6: fixed + payload / bandwidth + processing. Two detections:
  // (256 + 2 * 96) bytes * 8 / 1 Mbit/s = 3.584 ms.
  LinkConfig c = clean_config();
  c.latency_fixed_s = 0.1;
  c.bandwidth_bps = 1e6;
  c.processing_s = 0.02;
  V2xLink link(c);
  EXPECT_EQ(link.submit(make_frame(0)).latency_ns, 123'584'000);
  LinkFrame empty = make_frame(1);
  empty.detections.detections.clear();
  EXPECT_EQ(link.submit(empty).latency_ns, 122'048'000);
}

// Runs 200 frames at 10 Hz with jitter up to 0.5 s (5 periods); returns the sequence
// numbers in the order they come out and checks the delivery stamps never go back.
std::vector<std::uint32_t> delivery_sequence(DeliveryOrder order) {
  LinkConfig c = clean_config();
  c.latency_fixed_s = 0.1;
  c.jitter = {JitterKind::kUniform, 0.5, 0.0, 0.0};
  c.order = order;
  V2xLink link(c);
  std::vector<std::uint32_t> seq;
  std::int64_t last_publish = 0;
  for (std::uint32_t tick = 0; tick < 210; ++tick) {
    if (tick < 200) {
      const SubmitResult r = link.submit(make_frame(tick));
      EXPECT_GE(r.delivery_ns, tick * kTickNs + r.latency_ns);
    }
    for (const LinkFrame& f : link.pop_due(tick * kTickNs)) {
      EXPECT_GE(f.detections.publish_stamp_ns, last_publish);
      EXPECT_LE(f.detections.publish_stamp_ns, tick * kTickNs);
      last_publish = f.detections.publish_stamp_ns;
      seq.push_back(f.detections.sequence_number);
    }
  }
  EXPECT_EQ(seq.size(), 200U);
  return seq;
}

TEST(V2xLinkTest, FifoNeverReordersEvenWithJitterAboveThePeriod) {
  const std::vector<std::uint32_t> seq = delivery_sequence(DeliveryOrder::kFifo);
  for (std::size_t i = 0; i < seq.size(); ++i) EXPECT_EQ(seq[i], i);
}

TEST(V2xLinkTest, ReorderPolicyLetsLaterCapturesOvertake) {
  const std::vector<std::uint32_t> seq = delivery_sequence(DeliveryOrder::kAllowReordering);
  int overtakes = 0;
  for (std::size_t i = 1; i < seq.size(); ++i) overtakes += seq[i] < seq[i - 1] ? 1 : 0;
  EXPECT_GT(overtakes, 10);
}

TEST(V2xLinkTest, NonFinitePoseIsRejectedWithAMessageAndCountedWithoutDrawing) {
  LinkConfig c = clean_config();
  c.position_noise_m = 0.5;
  V2xLink link(c);
  V2xLink reference(c);
  LinkFrame bad = make_frame(7);
  bad.info.shared_pose.x_m = std::numeric_limits<double>::quiet_NaN();
  SubmitResult r = link.submit(bad);
  EXPECT_EQ(r.status, SubmitStatus::kRejected);
  EXPECT_NE(r.error.find("'cav1' frame 7"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("info.shared_pose.x_m = nan"), std::string::npos) << r.error;

  bad = make_frame(8);
  bad.detections.sensor_pose.yaw_rad = std::numeric_limits<double>::infinity();
  r = link.submit(bad);
  EXPECT_EQ(r.status, SubmitStatus::kRejected);
  EXPECT_NE(r.error.find("detections.sensor_pose.yaw_rad = inf"), std::string::npos) << r.error;
  EXPECT_EQ(link.counters(), (LinkCounters{2, 0, 0, 2}));
  EXPECT_EQ(link.pending(), 0U);

  // Nothing was drawn: the next good frame gets the reference's first error.
  EXPECT_EQ(link.submit(make_frame(9)).noise, reference.submit(make_frame(9)).noise);
}

TEST(V2xLinkTest, BadTimesIdsAndFieldsAreRejected) {
  V2xLink link(clean_config());
  LinkFrame f = make_frame(1);
  f.detections.capture_stamp_ns = -5;
  EXPECT_NE(link.submit(f).error.find("capture_stamp_ns = -5"), std::string::npos);
  f = make_frame(1);
  f.detections.capture_stamp_ns = std::numeric_limits<std::int64_t>::max();
  EXPECT_EQ(link.submit(f).status, SubmitStatus::kRejected);
  f = make_frame(1);
  f.info.agent_id = "cav2";
  EXPECT_NE(link.submit(f).error.find("differs"), std::string::npos);
  f = make_frame(1);
  f.detections.detections[1].box.length_m = std::numeric_limits<double>::quiet_NaN();
  const SubmitResult r = link.submit(f);
  EXPECT_EQ(r.status, SubmitStatus::kRejected);
  EXPECT_NE(r.error.find("length_m"), std::string::npos) << r.error;
  EXPECT_EQ(link.counters().rejected, 4U);
}

TEST(V2xLinkTest, LatestStampWithTheLongestLatencyDoesNotOverflow) {
  constexpr std::int64_t kCap = std::int64_t{1} << 62;
  LinkConfig c = clean_config();
  c.bandwidth_bps = 1e-9;  // a payload takes ~6e12 s: the latency is capped at 2^62 ns
  V2xLink link(c);
  LinkFrame f = make_frame(0);
  f.detections.capture_stamp_ns = kCap;
  EXPECT_EQ(link.submit(f).status, SubmitStatus::kRejected);
  f.detections.capture_stamp_ns = kCap - 1;
  const SubmitResult r = link.submit(f);
  ASSERT_EQ(r.status, SubmitStatus::kScheduled);
  EXPECT_EQ(r.latency_ns, kCap);
  EXPECT_EQ(r.delivery_ns, std::numeric_limits<std::int64_t>::max());
  EXPECT_EQ(link.pop_due(std::numeric_limits<std::int64_t>::max()).size(), 1U);
}

TEST(LinkConfigTest, ValidateNamesTheKey) {
  EXPECT_EQ(validate(LinkConfig{}), std::nullopt);
  EXPECT_EQ(validate(LinkConfig::perfect()), std::nullopt);
  LinkConfig c;
  c.drop_probability = 1.5;
  ASSERT_TRUE(validate(c).has_value());
  EXPECT_EQ(*validate(c), "link.drop_probability = 1.5, expected in [0, 1]");
  EXPECT_THROW(V2xLink{c}, std::invalid_argument);
  c = LinkConfig{};
  c.jitter.stddev_s = -0.1;
  EXPECT_NE(validate(c).value_or("").find("link.jitter.stddev_s"), std::string::npos);
  c = LinkConfig{};
  c.bandwidth_bps = 0.0;
  EXPECT_NE(validate(c).value_or("").find("link.bandwidth_bps"), std::string::npos);
  c = LinkConfig{};
  c.heading_noise_deg = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(validate(c).value_or("").find("link.heading_noise_deg"), std::string::npos);
}

TEST(LinkConfigTest, LoadsFromYamlAndRoundTrips) {
  const LinkConfig c = config::load_string<LinkConfig>(
      "latency_fixed_s: 0.3\n"
      "jitter: {kind: normal_truncated, mean_s: 0.01, stddev_s: 0.02}\n"
      "bandwidth_bps: 6.0e6\n"
      "position_noise_m: 0.5\n"
      "heading_noise_deg: 1.0\n"
      "order: reorder\n",
      "link.yaml");
  EXPECT_DOUBLE_EQ(c.latency_fixed_s, 0.3);
  EXPECT_EQ(c.jitter.kind, JitterKind::kNormalTruncated);
  EXPECT_DOUBLE_EQ(c.jitter.stddev_s, 0.02);
  EXPECT_EQ(c.bandwidth_bps, 6.0e6);
  EXPECT_EQ(c.order, DeliveryOrder::kAllowReordering);
  EXPECT_DOUBLE_EQ(c.drop_probability, 0.0);  // default kept
  const LinkConfig back = config::load_string<LinkConfig>(config::to_yaml(c), "round trip");
  EXPECT_EQ(config::to_yaml(back), config::to_yaml(c));
  EXPECT_THROW((void)config::load_string<LinkConfig>("jitter: {kind: gamma}\n", "bad.yaml"),
               config::ConfigError);
}

}  // namespace
}  // namespace cooperrisk::agents
