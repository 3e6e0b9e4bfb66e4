// The CI smoke training (label "train", a few seconds on 2 cores): a few epochs on one
// short world must lower the loss, and the exported weights must load through the
// registry and predict finite forecasts for every object (export -> load -> infer).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "cooperrisk/core/config.hpp"
#include "cooperrisk/io/commonroad.hpp"
#include "cooperrisk/io/tracks_csv.hpp"
#include "cooperrisk/prediction/registry.hpp"
#include "trainer.hpp"
#include "training_data.hpp"

namespace cooperrisk::train {
namespace {

namespace fs = std::filesystem;

class SmokeData : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string dir = COOPERRISK_MODEL_SUITE_DIR;
    train_ = new Dataset(build_dataset(suite_worlds(dir + "/smoke_train.yaml"), 12.0, {}));
    val_ = new Dataset(build_dataset(suite_worlds(dir + "/smoke_val.yaml"), 8.0, {}));
  }
  static void TearDownTestSuite() {
    delete train_;
    delete val_;
  }
  static Dataset* train_;
  static Dataset* val_;
};

Dataset* SmokeData::train_ = nullptr;
Dataset* SmokeData::val_ = nullptr;

class TrainSmokeTest : public SmokeData, public ::testing::WithParamInterface<std::string> {};

TrainOptions smoke_options(const std::string& model) {
  TrainOptions o;
  o.model = model;
  o.out = (fs::temp_directory_path() / ("cooperrisk_smoke_" + model + ".safetensors")).string();
  o.epochs = model == "lstm" ? 6 : 4;
  o.lr = 3e-3;
  o.batch = model == "lstm" ? 32 : 4;
  o.hidden = 32;
  o.decay_every_epochs = 100;
  o.progress = false;
  return o;
}

TEST_P(TrainSmokeTest, LowersTheLossAndRoundTripsTheWeights) {
  ASSERT_GT(train_->scenes(), 5);
  ASSERT_GT(val_->objects(), 0);
  const TrainOptions o = smoke_options(GetParam());
  const TrainReport r = train_model(o, *train_, *val_);
  ASSERT_EQ(r.epochs.size(), static_cast<std::size_t>(o.epochs));
  EXPECT_LT(r.epochs.back().train_loss, r.epochs.front().train_loss);
  EXPECT_TRUE(std::isfinite(r.epochs.back().val_min_ade_m));

  const auto p = prediction::make_predictor(
      o.model, config::parse_string("weights_file: " + o.out, "settings"));
  // Infer on synthetic objects of the data's kind: a straight driver and a pedestrian.
  std::vector<msg::TrackedObject> objects(2);
  for (std::size_t i = 0; i < objects.size(); ++i) {
    auto& obj = objects[i];
    obj.track_id = static_cast<std::uint32_t>(i + 1);
    obj.object_class = i == 0 ? msg::ObjectClass::kCar : msg::ObjectClass::kPedestrian;
    const double v = i == 0 ? 8.0 : 1.2;
    obj.box = {
        10.0 * static_cast<double>(i), 3.0, 0.0, i == 0 ? 4.5 : 0.6, i == 0 ? 1.9 : 0.6, 1.6, 0.0};
    obj.vx_mps = v;
    for (int k = 4; k >= 0; --k) {
      obj.history.push_back({static_cast<std::int64_t>(1e9 * (5.0 - 0.5 * k)),
                             obj.box.x_m - v * 0.5 * k, 3.0, 0.0, v, 0.0});
    }
  }
  const auto result = p->predict({"cav1", 5'000'000'000, {}, objects, nullptr});
  ASSERT_TRUE(result.error.empty()) << result.error;
  ASSERT_EQ(result.set.objects.size(), objects.size());
  for (const auto& obj : result.set.objects) {
    double sum = 0.0;
    for (const auto& m : obj.modes) {
      sum += m.weight;
      for (const auto& s : m.steps) ASSERT_TRUE(std::isfinite(s.x_m) && std::isfinite(s.y_m));
    }
    EXPECT_NEAR(sum, 1.0, 1e-5);
  }
  fs::remove(o.out);
}

// The joint model trains with either extra term of its loss (a per-object NLL, the
// footprint overlap within its joint modes); each weight is refused where it means
// nothing (another model) or is not a weight.
TEST_F(SmokeData, TheJointLossTakesItsExtraTermsForTheJointModelOnly) {
  for (double TrainOptions::*weight :
       {&TrainOptions::object_loss_weight, &TrainOptions::overlap_loss_weight}) {
    TrainOptions o = smoke_options("cooperrisk");
    o.*weight = 1.0;
    const TrainReport r = train_model(o, *train_, *val_);
    ASSERT_EQ(r.epochs.size(), static_cast<std::size_t>(o.epochs));
    EXPECT_LT(r.epochs.back().train_loss, r.epochs.front().train_loss);
    EXPECT_TRUE(std::isfinite(r.epochs.back().val_min_ade_m));
    fs::remove(o.out);

    for (const double bad : {-0.5, std::nan(""), HUGE_VAL}) {
      o.*weight = bad;
      EXPECT_THROW((void)train_model(o, *train_, *val_), std::invalid_argument) << bad;
    }
    for (const char* other : {"lstm", "cooperrisk_marginal"}) {
      TrainOptions m = smoke_options(other);
      m.*weight = 1.0;
      try {
        (void)train_model(m, *train_, *val_);
        ADD_FAILURE() << other << ": accepted";
      } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("cooperrisk model only"), std::string::npos)
            << e.what();
      }
    }
  }
}

// Histories with detector and tracker noise: the fusion server's tracks of the world's
// agents, matched to ground-truth futures. Different data from the ground-truth samples of
// the same world, labelled apart (so a cache of one is never taken for the other), and
// every object near its future's start (the 2 m matching gate).
TEST(TrainingData, FusedHistoriesComeFromTheFusionServersTracks) {
  const std::string dir = COOPERRISK_MODEL_SUITE_DIR;
  const auto worlds = suite_worlds(dir + "/smoke_train.yaml");
  const Dataset gt = build_dataset(worlds, 8.0, {});
  const Dataset v2x = build_dataset(worlds, 8.0, {}, fusion::PerceptionMode::kV2x);
  ASSERT_GT(v2x.objects(), 20);
  ASSERT_EQ(v2x.worlds.size(), 1U);
  EXPECT_EQ(v2x.worlds[0], worlds[0].label + "@v2x");
  EXPECT_EQ(gt.worlds[0], worlds[0].label);
  EXPECT_NE(v2x.scene, gt.scene);
  for (std::int64_t a = 0; a < v2x.objects(); ++a) {
    const float* f = &v2x.future[static_cast<std::size_t>(a) * 12];
    for (int k = 0; k < 12; ++k) ASSERT_TRUE(std::isfinite(f[k])) << a;
    // 0.5 s after a track within 2 m of the object: at most 2 m + 0.5 s x 20 m/s away.
    EXPECT_LT(std::hypot(f[0], f[1]), 2.0 + 0.5 * 20.0) << a;
  }
}

// Recordings join the training worlds: a CommonRoad file, and a tracks CSV file scene by
// scene (the same recording gives the same objects); a file that does not read is named.
TEST(TrainingData, RecordingsJoinTheTrainingWorlds) {
  const std::string sample = std::string(COOPERRISK_MODEL_SUITE_DIR) +
                             "/../data/commonroad/USA_Peach-4_8_T-1.xml";
  const auto xml = recorded_worlds({sample}, {});
  ASSERT_EQ(xml.size(), 1U);
  EXPECT_EQ(xml[0].label, "USA_Peach-4_8_T-1.xml");
  const Dataset from_xml = build_dataset(xml, 0.0, {}, fusion::PerceptionMode::kV2x);
  ASSERT_GT(from_xml.objects(), 0);
  EXPECT_EQ(from_xml.worlds[0], "USA_Peach-4_8_T-1.xml");  // recordings: ground truth

  const auto scenario = io::read_commonroad_file(sample);
  ASSERT_TRUE(scenario.ok()) << scenario.error;
  const auto tmp = fs::temp_directory_path() / "cooperrisk_train_peachtree.csv";
  ASSERT_TRUE(io::write_tracks_csv_file(tmp.string(), io::tracks_from_commonroad(*scenario.value)).ok());
  const auto csv = recorded_worlds({}, {tmp.string()});
  ASSERT_EQ(csv.size(), 1U);
  EXPECT_EQ(build_dataset(csv, 0.0, {}).objects(), from_xml.objects());

  std::ofstream(tmp) << "not,a,tracks,file\n";
  try {
    (void)recorded_worlds({}, {tmp.string()});
    ADD_FAILURE() << "a broken tracks CSV was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(tmp.filename().string()), std::string::npos) << e.what();
  }
  fs::remove(tmp);
  EXPECT_THROW((void)recorded_worlds({"/no/such/file.xml"}, {}), std::invalid_argument);
}

INSTANTIATE_TEST_SUITE_P(Models, TrainSmokeTest,
                         ::testing::Values("lstm", "cooperrisk", "cooperrisk_marginal"),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

}  // namespace
}  // namespace cooperrisk::train
