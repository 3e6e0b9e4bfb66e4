// Bad input never crashes a receiving node: it is rejected, counted and reported,
// and the next good sample still arrives.
//   * Semantic: NaN fields, a risk map declaring 10^9 cells — on every bus pair.
//   * Wire: a RiskMap payload whose cells sequence declares 10^9 elements, sent
//     raw by a Fast DDS writer to a Fast DDS and a Cyclone subscriber.

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bus_test_support.hpp"
#include "cooperrisk/bus/bus_factory.hpp"
#include "raw_fastdds_writer.hpp"
#include "sample_messages.hpp"

namespace cooperrisk::test {
namespace {

using namespace std::chrono_literals;
using bus::BusKind;
using bus::QoS;

struct Receiver {
  std::vector<std::int64_t> stamps;
  std::vector<bus::Problem> problems;
};

class MalformedInput : public ::testing::TestWithParam<std::pair<BusKind, BusKind>> {
 protected:
  void SetUp() override {
    const auto config = loopback_dds_config();
    pub_ = bus::make_bus(GetParam().first, config, "bad_pub", clock_);
    sub_ = GetParam().first == BusKind::kInProcess
               ? nullptr
               : bus::make_bus(GetParam().second, config, "bad_sub", clock_);
  }
  bus::Bus& sub() { return sub_ ? *sub_ : *pub_; }

  // Publishes `bad` then a valid map; expects only the valid one delivered.
  void expect_rejected(const msg::RiskMap& bad, const std::string& reason_part) {
    const std::string topic = unique_topic("risk_map");
    Receiver r;
    sub().set_problem_callback([&](const bus::Problem& p) { r.problems.push_back(p); });
    auto s = sub().subscribe<msg::RiskMap>(topic, QoS::reliable(),
                                           [&](const msg::RiskMap& m, const bus::SampleInfo&) {
                                             r.stamps.push_back(m.stamp_ns);
                                           });
    auto p = pub_->advertise<msg::RiskMap>(topic, QoS::reliable());
    ASSERT_TRUE(spin_until({&sub()}, [&] { return p.status().matched == 1 && s.status().matched == 1; }));
    const auto good = sample_risk_map(5, "cav1", msg::CellEncoding::kFloat32, 20, 10);
    ASSERT_TRUE(p.publish(bad));
    ASSERT_TRUE(p.publish(good));
    ASSERT_TRUE(spin_until({&sub()}, [&] { return !r.stamps.empty() && !r.problems.empty(); }));
    EXPECT_EQ(r.stamps, std::vector<std::int64_t>{good.stamp_ns});
    EXPECT_EQ(s.status().rejected, 1U);
    ASSERT_EQ(r.problems.size(), 1U);
    EXPECT_EQ(r.problems[0].topic, topic);
    EXPECT_NE(r.problems[0].reason.find(reason_part), std::string::npos) << r.problems[0].reason;
  }

  SystemClock clock_;
  std::unique_ptr<bus::Bus> pub_;
  std::unique_ptr<bus::Bus> sub_;
};

TEST_P(MalformedInput, NanCellIsRejectedAndCounted) {
  auto bad = sample_risk_map(1, "cav1", msg::CellEncoding::kFloat32, 20, 10);
  bad.cells_f32[17] = std::numeric_limits<float>::quiet_NaN();
  expect_rejected(bad, "RiskMap.cells_f32[17]: NaN");
}

TEST_P(MalformedInput, NanPoseIsRejectedAndCounted) {
  auto bad = sample_risk_map(1, "cav1", msg::CellEncoding::kFloat32, 20, 10);
  bad.origin_x_m = std::numeric_limits<double>::infinity();
  expect_rejected(bad, "RiskMap.origin_x_m: infinite");
}

TEST_P(MalformedInput, AbsurdDeclaredCellCountIsRejectedAndCounted) {
  auto bad = sample_risk_map(1, "cav1", msg::CellEncoding::kFloat32, 20, 10);
  bad.cols = 100'000;
  bad.rows = 10'000;
  bad.step_times_s = {0.0};  // declares 10^9 cells, carries 1400
  expect_rejected(bad, "declares 1000000000 cells");
}

INSTANTIATE_TEST_SUITE_P(
    Buses, MalformedInput,
    ::testing::Values(std::pair{BusKind::kInProcess, BusKind::kInProcess},
                      std::pair{BusKind::kFastDds, BusKind::kFastDds},
                      std::pair{BusKind::kCyclone, BusKind::kCyclone},
                      std::pair{BusKind::kFastDds, BusKind::kCyclone},
                      std::pair{BusKind::kCyclone, BusKind::kFastDds}),
    [](const auto& param_info) {
      return std::string(bus::to_string(param_info.param.first)) + "_to_" +
             std::string(bus::to_string(param_info.param.second));
    });

// A RiskMap whose header is consistent but whose cells_f32 sequence declares
// `declared_cells` floats (for 1: carries one, 0.5, and an empty cells_u16).
std::vector<std::uint8_t> risk_map_payload(std::uint32_t declared_cells) {
  CdrBuilder w;
  w.string("cav1").i64(1).i64(1);       // ego_id, stamp_ns, capture_stamp_ns
  for (int i = 0; i < 6; ++i) w.f64(0.0);  // ego_pose
  w.f64(0.0).f64(0.0).f64(0.5);         // origin_x_m, origin_y_m, cell_size_m
  w.u32(1).u32(1);                      // cols, rows
  w.u32(1).f64(0.0);                    // step_times_s = {0.0}
  w.u32(0).f64(1.0);                    // encoding CELLS_FLOAT32, scale
  w.u32(declared_cells);                // cells_f32 length
  if (declared_cells == 1) w.f32(0.5F).u32(0);
  return w.bytes();
}

class WireMalformed : public ::testing::TestWithParam<BusKind> {};

TEST_P(WireMalformed, AbsurdSequenceLengthNeverCrashesAndGoodSamplesStillArrive) {
  SystemClock clock;
  const auto config = loopback_dds_config();
  auto sub = bus::make_bus(GetParam(), config, "wire_sub", clock);
  const std::string topic = unique_topic("risk_map");
  std::vector<msg::RiskMap> got;
  auto s = sub->subscribe<msg::RiskMap>(topic, QoS::reliable(), [&](const msg::RiskMap& m, const bus::SampleInfo&) {
    got.push_back(m);
  });
  RawFastDdsWriter raw({.domain_id = config.domain_id, .topic = topic, .type_name = "v2x::RiskMap",
                        .keyed = true, .multicast = false});
  ASSERT_TRUE(spin_until({sub.get()}, [&] { return raw.matched() >= 1 && s.status().matched >= 1; }));

  ASSERT_TRUE(raw.write(risk_map_payload(1'000'000'000U)));
  ASSERT_TRUE(raw.write(risk_map_payload(1)));  // the same map, well formed
  ASSERT_TRUE(spin_until({sub.get()}, [&] { return !got.empty(); }));
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0].cells_f32, std::vector<float>{0.5F});
  if (GetParam() == BusKind::kFastDds) {
    // Fast DDS hands us the payload; our type support counts the failed decode.
    EXPECT_TRUE(spin_until({sub.get()}, [&] { return s.status().rejected == 1; }));
  }
  // Cyclone drops such a payload in its own deserializer before any reader sees
  // it (no counter exists in 0.10.2; see common/bus/cyclone/README.md).
}

INSTANTIATE_TEST_SUITE_P(Buses, WireMalformed, ::testing::Values(BusKind::kFastDds, BusKind::kCyclone),
                         [](const auto& param_info) { return std::string(bus::to_string(param_info.param)); });

}  // namespace
}  // namespace cooperrisk::test
