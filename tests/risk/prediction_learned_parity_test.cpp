// Eigen inference equals libtorch's forward pass on the same weights and inputs within
// 1e-4 (built only when libtorch is found): the weights go through export_weights and a
// safetensors file, exactly as the trainer ships them.
#include <gtest/gtest.h>

#include <filesystem>

#include "cooperrisk/prediction/learned_features.hpp"
#include "cooperrisk/prediction/learned_lstm.hpp"
#include "cooperrisk/prediction/learned_transformer.hpp"
#include "cooperrisk/prediction/safetensors.hpp"
#include "torch_models.hpp"

namespace cooperrisk::train {
namespace {

namespace fs = std::filesystem;
using namespace prediction::learned;

std::string temp_file(const char* name) {
  return (fs::temp_directory_path() /
          (std::string("cooperrisk_parity_") + name + "_" + std::to_string(::getpid())))
      .string();
}

Matrix to_matrix(const torch::Tensor& t) {
  const auto c = t.contiguous();
  return Eigen::Map<const Matrix>(c.data_ptr<float>(), c.size(0), c.numel() / c.size(0));
}

TEST(LearnedParityTest, LstmEigenEqualsTorch) {
  torch::manual_seed(3);
  LstmModel model(32);
  model->eval();
  // Inputs in the features' range, some rows with padded (zero) steps.
  auto history = torch::randn({17, kHistorySteps, kStepFeatures});
  history.index_put_({torch::indexing::Slice(0, 4), 0}, 0.0);
  const std::string path = temp_file("lstm.safetensors");
  prediction::write_safetensors(path, export_weights(*model),
                                {{"model", "lstm"}, {"hidden", "32"}});
  const auto net = LstmNet::load(prediction::read_safetensors(path));
  fs::remove(path);
  torch::NoGradGuard no_grad;
  const Matrix expected = to_matrix(model->forward(history).reshape({17, -1}));
  const Matrix got = net.forward(to_matrix(history.reshape({17, -1})));
  ASSERT_EQ(got.rows(), expected.rows());
  ASSERT_EQ(got.cols(), expected.cols());
  EXPECT_LE((got - expected).cwiseAbs().maxCoeff(), 1e-4F);
  EXPECT_GT(expected.cwiseAbs().maxCoeff(), 1e-3F);  // not trivially zero
}

// One scene of n objects: history features with padded steps, scene features.
std::pair<torch::Tensor, torch::Tensor> scene_inputs(int n) {
  auto history = torch::randn({1, n, kHistorySteps, kStepFeatures});
  history.select(-1, kStepFeatures - 1).fill_(1.0);
  history.index_put_({0, torch::indexing::Slice(0, 2), 0}, 0.0);  // two short histories
  return {history, torch::randn({1, n, kSceneFeatures})};
}

void expect_transformer_parity(bool joint) {
  torch::manual_seed(joint ? 5 : 6);
  const int modes = 6;
  TransformerModel model(32, 4, modes, 2, 2, joint, torch::randn({modes, 2}) * 10.0);
  model->eval();
  const char* name = joint ? "cooperrisk" : "cooperrisk_marginal";
  const std::string path = temp_file(name);
  prediction::write_safetensors(path, export_weights(*model),
                                {{"model", name},
                                 {"hidden", "32"},
                                 {"heads", "4"},
                                 {"modes", std::to_string(modes)},
                                 {"encoder_layers", "2"},
                                 {"decoder_layers", "2"}});
  const auto net = TransformerNet::load(prediction::read_safetensors(path), name);
  fs::remove(path);
  const int n = 9;
  const auto [history, scene] = scene_inputs(n);
  torch::NoGradGuard no_grad;
  const auto out = model->forward(history, scene, torch::ones({1, n}, torch::kBool));
  const SceneOutput got =
      net.forward(to_matrix(history.reshape({n, -1})), to_matrix(scene.reshape({n, -1})));
  const Matrix raw = to_matrix(out.raw.reshape({n * modes, -1}));
  ASSERT_EQ(got.raw.rows(), raw.rows());
  ASSERT_EQ(got.raw.cols(), raw.cols());
  EXPECT_LE((got.raw - raw).cwiseAbs().maxCoeff(), 1e-4F) << name;
  EXPECT_GT(raw.cwiseAbs().maxCoeff(), 1e-3F);
  EXPECT_LE((got.dense - to_matrix(out.dense.reshape({n, -1}))).cwiseAbs().maxCoeff(), 1e-4F);
  const auto probs = joint ? torch::softmax(out.logits, -1).expand({n, modes})
                           : torch::softmax(out.logits, -1).reshape({n, modes});
  EXPECT_LE((got.weights - to_matrix(probs.contiguous())).cwiseAbs().maxCoeff(), 1e-5F) << name;
}

TEST(LearnedParityTest, CooperRiskEigenEqualsTorch) { expect_transformer_parity(true); }
TEST(LearnedParityTest, CooperRiskMarginalEigenEqualsTorch) { expect_transformer_parity(false); }

// Padding objects in a torch batch change nothing for the real ones (the trainer pads
// scenes; the Eigen inference never does).
TEST(LearnedParityTest, PaddedObjectsDoNotChangeTheScene) {
  torch::manual_seed(8);
  TransformerModel model(32, 4, 6, 2, 2, true, torch::randn({6, 2}));
  model->eval();
  torch::NoGradGuard no_grad;
  const auto [history, scene] = scene_inputs(5);
  const auto alone = model->forward(history, scene, torch::ones({1, 5}, torch::kBool));
  const auto padded_history =
      torch::cat({history, torch::zeros({1, 3, kHistorySteps, kStepFeatures})}, 1);
  const auto padded_scene = torch::cat({scene, torch::zeros({1, 3, kSceneFeatures})}, 1);
  auto valid = torch::ones({1, 8}, torch::kBool);
  valid.index_put_({0, torch::indexing::Slice(5, 8)}, false);
  const auto padded = model->forward(padded_history, padded_scene, valid);
  EXPECT_LE((padded.raw.slice(1, 0, 5) - alone.raw).abs().max().item<float>(), 1e-5F);
  EXPECT_LE((padded.logits - alone.logits).abs().max().item<float>(), 1e-5F);
}

}  // namespace
}  // namespace cooperrisk::train
