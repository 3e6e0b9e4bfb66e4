#include <stdexcept>

#include "cooperrisk/prediction/input_check.hpp"
#include "cooperrisk/prediction/learned_features.hpp"
#include "cooperrisk/prediction/learned_lstm.hpp"

namespace cooperrisk::prediction {
namespace learned {

LstmNet LstmNet::load(const TensorFile& file) {
  if (const std::string& model = file.require_metadata("model"); model != "lstm") {
    throw SafetensorsError(file.path() + ": model \"" + model + "\", expected \"lstm\"");
  }
  LstmNet net;
  const int h = net.hidden_ = file.require_metadata_int("hidden");
  net.embed_ = Linear::load(file, "embed", kStepFeatures, h);
  net.encoder_ = LstmLayer::load(file, "encoder", h, h);
  net.decoder_ = LstmLayer::load(file, "decoder", h, h);
  net.head1_ = Linear::load(file, "head1", h, h);
  net.head2_ = Linear::load(file, "head2", h, kGaussianParams);
  return net;
}

Matrix LstmNet::forward(const Matrix& features) const {
  const Eigen::Index n = features.rows();
  Matrix h = Matrix::Zero(n, hidden_);
  Matrix c = Matrix::Zero(n, hidden_);
  for (int t = 0; t < kHistorySteps; ++t) {
    const Matrix x = relu(embed_(features.middleCols(t * kStepFeatures, kStepFeatures)));
    encoder_.step(x, h, c);
  }
  const Matrix context = h;
  Matrix out(n, kFutureSteps * kGaussianParams);
  for (int t = 0; t < kFutureSteps; ++t) {
    decoder_.step(context, h, c);
    out.middleCols(t * kGaussianParams, kGaussianParams) = head2_(relu(head1_(h)));
  }
  return out;
}

}  // namespace learned

std::optional<std::string> validate(const LstmConfig& config) {
  if (config.weights_file.empty()) return "lstm.weights_file is empty";
  return std::nullopt;
}

LstmPredictor::LstmPredictor(LstmConfig config)
    : config_(std::move(config)),
      net_(learned::LstmNet::load(read_safetensors(config_.weights_file))) {}

PredictionResult LstmPredictor::predict(const PredictionInput& input) {
  using namespace learned;
  PredictionResult result;
  result.set.ego_id = input.ego_id;
  result.set.stamp_ns = input.stamp_ns;
  result.set.ego_pose = input.ego_pose;
  result.set.predictor = std::string(name());
  std::vector<const msg::TrackedObject*> objects;
  std::vector<AgentFrame> frames;
  for (const msg::TrackedObject& o : input.objects) {
    if (auto problem = check_object(o)) {
      append_error(result.error, *problem);
      continue;
    }
    objects.push_back(&o);
    frames.push_back(agent_frame(o));
  }
  if (objects.empty()) return result;
  Matrix features(static_cast<Eigen::Index>(objects.size()), kHistorySteps * kStepFeatures);
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const auto f = history_features(*objects[i], frames[i]);
    features.row(static_cast<Eigen::Index>(i)) =
        Eigen::Map<const RowVector>(f.data(), static_cast<Eigen::Index>(f.size()));
  }
  const Matrix raw = net_.forward(features);
  for (std::size_t i = 0; i < objects.size(); ++i) {
    std::array<GaussianStep, kFutureSteps> steps;
    for (int k = 0; k < kFutureSteps; ++k) {
      steps[static_cast<std::size_t>(k)] =
          decode_step(raw.row(static_cast<Eigen::Index>(i)).data() + k * kGaussianParams);
    }
    result.set.objects.push_back(
        {objects[i]->track_id, objects[i]->object_class, {to_ego_mode(steps, frames[i], 1.0)}});
  }
  return result;
}

}  // namespace cooperrisk::prediction
