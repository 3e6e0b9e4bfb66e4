// The learned predictors' shared parts without libtorch: features and their frame,
// the ego-frame conversion of the Gaussian outputs, and the lstm predictor on weights
// written here (errors naming the file; rigid-motion equivariance of the forecast).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>

#include "cooperrisk/core/config.hpp"
#include "cooperrisk/prediction/learned_features.hpp"
#include "cooperrisk/prediction/learned_lstm.hpp"
#include "cooperrisk/prediction/registry.hpp"
#include "cooperrisk/prediction/safetensors.hpp"

namespace cooperrisk::prediction {
namespace {

namespace fs = std::filesystem;
using namespace learned;

msg::TrackedObject moving_object(std::uint32_t id, double x, double y, double heading,
                                 double speed) {
  msg::TrackedObject o;
  o.track_id = id;
  o.object_class = msg::ObjectClass::kCar;
  o.box = {x, y, 0.0, 4.5, 1.9, 1.6, heading};
  o.vx_mps = speed * std::cos(heading);
  o.vy_mps = speed * std::sin(heading);
  for (int k = 4; k >= 0; --k) {
    const double t = -0.5 * k;
    o.history.push_back({static_cast<std::int64_t>(1e9 * (10.0 + t)), x + o.vx_mps * t,
                         y + o.vy_mps * t, heading, o.vx_mps, o.vy_mps});
  }
  return o;
}

TEST(LearnedFeaturesTest, AgentFrameHistoryOfAStraightDriver) {
  const auto o = moving_object(1, 10.0, -5.0, std::numbers::pi / 3, 8.0);
  const AgentFrame f = agent_frame(o);
  EXPECT_NEAR(f.heading_rad, std::numbers::pi / 3, 1e-12);
  const auto h = history_features(o, f);
  for (int k = 0; k < kHistorySteps; ++k) {
    const float* row = h.data() + k * kStepFeatures;
    EXPECT_NEAR(row[0] * kPositionScale, -0.5 * (4 - k) * 8.0, 1e-4) << k;  // behind it
    EXPECT_NEAR(row[1], 0.0, 1e-6);
    EXPECT_NEAR(row[2], 1.0, 1e-6);
    EXPECT_NEAR(row[4] * kVelocityScale, 8.0, 1e-5);
    EXPECT_NEAR(row[5], 0.0, 1e-6);
    EXPECT_NEAR(row[6], 0.0, 1e-5);  // constant velocity
    EXPECT_NEAR(row[8] * kSizeScale, 4.5, 1e-5);
    EXPECT_EQ(row[12], 1.0F);
  }
}

TEST(LearnedFeaturesTest, ShortHistoriesArePaddedAtTheFront) {
  auto o = moving_object(1, 0.0, 0.0, 0.0, 5.0);
  o.history.erase(o.history.begin(), o.history.begin() + 3);  // keep the last 2
  const auto h = history_features(o, agent_frame(o));
  for (int k = 0; k < 3; ++k) {
    for (int j = 0; j < kStepFeatures; ++j) EXPECT_EQ(h[k * kStepFeatures + j], 0.0F);
  }
  EXPECT_EQ(h[3 * kStepFeatures + 12], 1.0F);
  EXPECT_NEAR(h[4 * kStepFeatures + 0], 0.0F, 1e-6);
}

TEST(LearnedFeaturesTest, EgoModeRotatesMeansAndCovariance) {
  // Agent heading +90 deg at (3, 4): agent x is ego y. Sigmas 2 (along) and 0.5.
  const AgentFrame f{3.0, 4.0, std::numbers::pi / 2};
  std::array<GaussianStep, kFutureSteps> steps;
  for (int k = 0; k < kFutureSteps; ++k) {
    steps[static_cast<std::size_t>(k)] = {2.0 * (k + 1), 0.0, std::log(2.0), std::log(0.5), 0.3};
  }
  const msg::PredictedMode m = to_ego_mode(steps, f, 0.7);
  EXPECT_DOUBLE_EQ(m.weight, 0.7);
  ASSERT_EQ(m.steps.size(), static_cast<std::size_t>(kFutureSteps));
  for (int k = 0; k < kFutureSteps; ++k) {
    const auto& s = m.steps[static_cast<std::size_t>(k)];
    EXPECT_NEAR(s.t_s, 0.5 * (k + 1), 1e-12);
    EXPECT_NEAR(s.x_m, 3.0, 1e-9);
    EXPECT_NEAR(s.y_m, 4.0 + 2.0 * (k + 1), 1e-9);
    EXPECT_NEAR(s.sigma_x_m, 0.5, 1e-9);
    EXPECT_NEAR(s.sigma_y_m, 2.0, 1e-9);
    EXPECT_NEAR(s.rho, -0.3, 1e-9);  // the x/y swap with a sign flip of one axis
    EXPECT_NEAR(s.heading_rad, std::numbers::pi / 2, 1e-9);
    EXPECT_NEAR(s.speed_mps, 4.0, 1e-9);
  }
}

TEST(LearnedFeaturesTest, DecodeClipsSigmasAndRho) {
  const float raw[kGaussianParams] = {0.5F, -0.25F, -9.0F, 9.0F, 0.9F};
  const GaussianStep g = decode_step(raw);
  EXPECT_FLOAT_EQ(static_cast<float>(g.mu_x_m), 5.0F);
  EXPECT_FLOAT_EQ(static_cast<float>(g.mu_y_m), -2.5F);
  EXPECT_FLOAT_EQ(static_cast<float>(g.log_sigma_x), kLogSigmaMin);
  EXPECT_FLOAT_EQ(static_cast<float>(g.log_sigma_y), kLogSigmaMax);
  EXPECT_FLOAT_EQ(static_cast<float>(g.rho), kRhoMax);
}

// Random weights with the layout of learned_lstm.hpp.
void write_random_lstm(const std::string& path, int hidden, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-0.3F, 0.3F);
  std::map<std::string, Tensor, std::less<>> t;
  const auto add = [&](const std::string& name, std::vector<std::int64_t> shape) {
    Tensor x{shape, {}};
    std::int64_t n = 1;
    for (auto d : shape) n *= d;
    for (std::int64_t i = 0; i < n; ++i) x.values.push_back(u(rng));
    t[name] = x;
  };
  add("embed.weight", {hidden, kStepFeatures});
  add("embed.bias", {hidden});
  for (const char* l : {"encoder", "decoder"}) {
    add(std::string(l) + ".weight_ih_l0", {4 * hidden, hidden});
    add(std::string(l) + ".weight_hh_l0", {4 * hidden, hidden});
    add(std::string(l) + ".bias_ih_l0", {4 * hidden});
    add(std::string(l) + ".bias_hh_l0", {4 * hidden});
  }
  add("head1.weight", {hidden, hidden});
  add("head1.bias", {hidden});
  add("head2.weight", {kGaussianParams, hidden});
  add("head2.bias", {kGaussianParams});
  write_safetensors(path, t, {{"model", "lstm"}, {"hidden", std::to_string(hidden)}});
}

class LstmPredictorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           (std::string("cooperrisk_lstm_") +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    weights_ = (dir_ / "lstm.safetensors").string();
    write_random_lstm(weights_, 16, 7);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::unique_ptr<Predictor> make(const std::string& file) {
    return make_predictor("lstm", config::parse_string("weights_file: " + file, "settings"));
  }
  fs::path dir_;
  std::string weights_;
};

TEST_F(LstmPredictorTest, PredictsOneFiniteModePerObject) {
  const std::vector<msg::TrackedObject> objects = {moving_object(3, 5.0, 2.0, 0.3, 9.0),
                                                   moving_object(8, -20.0, 7.0, 2.0, 0.0)};
  const auto p = make(weights_);
  EXPECT_EQ(p->name(), "lstm");
  const PredictionResult r = p->predict({"cav1", 10'000'000'000, {}, objects, nullptr});
  ASSERT_TRUE(r.error.empty()) << r.error;
  ASSERT_EQ(r.set.objects.size(), 2U);
  EXPECT_EQ(r.set.predictor, "lstm");
  EXPECT_FALSE(r.set.joint_modes);
  for (const auto& o : r.set.objects) {
    ASSERT_EQ(o.modes.size(), 1U);
    EXPECT_DOUBLE_EQ(o.modes[0].weight, 1.0);
    ASSERT_EQ(o.modes[0].steps.size(), static_cast<std::size_t>(kFutureSteps));
    for (const auto& s : o.modes[0].steps) {
      EXPECT_TRUE(std::isfinite(s.x_m) && std::isfinite(s.y_m));
      EXPECT_GE(s.sigma_x_m, 0.19);
      EXPECT_LT(std::abs(s.rho), 1.0);
    }
  }
  EXPECT_EQ(r.set.objects[0].track_id, 3U);
}

TEST_F(LstmPredictorTest, ForecastMovesWithTheEgoFrame) {
  // The same scene seen from an ego frame rotated by 1 rad and shifted: every forecast
  // is the first one rotated and shifted (agent-centric features).
  const double a = 1.0;
  const double tx = 12.0;
  const double ty = -3.0;
  const auto move = [&](double x, double y) {
    return std::pair{std::cos(a) * x - std::sin(a) * y + tx,
                     std::sin(a) * x + std::cos(a) * y + ty};
  };
  const auto base = moving_object(1, 5.0, 2.0, 0.3, 9.0);
  const auto [mx, my] = move(5.0, 2.0);
  auto moved = moving_object(1, mx, my, 0.3 + a, 9.0);
  const auto p = make(weights_);
  const std::vector<msg::TrackedObject> one{base};
  const std::vector<msg::TrackedObject> two{moved};
  const auto r1 = p->predict({"cav1", 0, {}, one, nullptr});
  const auto r2 = p->predict({"cav1", 0, {}, two, nullptr});
  for (int k = 0; k < kFutureSteps; ++k) {
    const auto& s1 = r1.set.objects[0].modes[0].steps[static_cast<std::size_t>(k)];
    const auto& s2 = r2.set.objects[0].modes[0].steps[static_cast<std::size_t>(k)];
    const auto [ex, ey] = move(s1.x_m, s1.y_m);
    EXPECT_NEAR(s2.x_m, ex, 1e-4);
    EXPECT_NEAR(s2.y_m, ey, 1e-4);
  }
}

TEST_F(LstmPredictorTest, BadWeightFilesNameTheFileAndTensor) {
  const std::string missing = (dir_ / "none.safetensors").string();
  try {
    (void)make(missing);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), (missing + ": no such file").c_str());
  }
  // A file of another hidden size than its metadata claims.
  write_random_lstm(weights_, 8, 1);
  auto file = read_safetensors(weights_);
  auto tensors = file.tensors();
  write_safetensors(weights_, tensors, {{"model", "lstm"}, {"hidden", "16"}});
  try {
    (void)make(weights_);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), (weights_ + ": tensor \"embed.weight\" has shape [8, 13], expected "
                                       "[16, 13]")
                               .c_str());
  }
  write_safetensors(weights_, tensors, {{"model", "cooperrisk"}, {"hidden", "8"}});
  EXPECT_THROW((void)make(weights_), SafetensorsError);
}

}  // namespace
}  // namespace cooperrisk::prediction
