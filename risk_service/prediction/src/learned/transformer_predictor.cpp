#include <algorithm>
#include <cmath>
#include <limits>

#include "cooperrisk/prediction/input_check.hpp"
#include "cooperrisk/prediction/learned_features.hpp"
#include "cooperrisk/prediction/learned_transformer.hpp"

namespace cooperrisk::prediction {
namespace learned {
namespace {

// Max over the rows of `x` whose `valid` flag is set (the current state always is).
RowVector masked_max(const Matrix& x, const float* valid_flags, int rows) {
  RowVector m = RowVector::Constant(x.cols(), -std::numeric_limits<float>::infinity());
  for (int r = 0; r < rows; ++r) {
    if (valid_flags[r * kStepFeatures + kStepFeatures - 1] > 0.5F) m = m.cwiseMax(x.row(r));
  }
  return m.allFinite() ? m : RowVector(RowVector::Zero(x.cols()));
}

Matrix softmax_rows(Matrix x) {
  for (Eigen::Index r = 0; r < x.rows(); ++r) {
    const float m = x.row(r).maxCoeff();
    x.row(r) = (x.row(r).array() - m).exp().matrix();
    x.row(r) /= x.row(r).sum();
  }
  return x;
}

}  // namespace

TransformerNet TransformerNet::load(const TensorFile& f, std::string_view expected_model) {
  const std::string& model = f.require_metadata("model");
  if (model != expected_model) {
    throw SafetensorsError(f.path() + ": model \"" + model + "\", expected \"" +
                           std::string(expected_model) + "\"");
  }
  TransformerNet n;
  n.joint_ = model == "cooperrisk";
  const int d = n.hidden_ = f.require_metadata_int("hidden");
  n.heads_ = f.require_metadata_int("heads");
  n.modes_ = f.require_metadata_int("modes");
  const int enc_layers = f.require_metadata_int("encoder_layers");
  const int dec_layers = f.require_metadata_int("decoder_layers");
  if (d < 1 || n.heads_ < 1 || d % n.heads_ != 0 || n.modes_ < 1 || enc_layers < 0 ||
      dec_layers < 1) {
    throw SafetensorsError(f.path() + ": inconsistent sizes in the metadata");
  }
  constexpr int kDense = kFutureSteps * 2;
  n.poly1_ = Linear::load(f, "poly1", kStepFeatures, d);
  n.poly2_ = Linear::load(f, "poly2", 2 * d, d);
  n.poly3_ = Linear::load(f, "poly3", d, d);
  n.pos1_ = Linear::load(f, "pos1", kSceneFeatures, d);
  n.pos2_ = Linear::load(f, "pos2", d, d);
  for (int l = 0; l < enc_layers; ++l) {
    const std::string p = "encoder." + std::to_string(l) + ".";
    n.encoder_.push_back({Attention::load(f, p + "attn", d, n.heads_),
                          LayerNorm::load(f, p + "norm1", d), LayerNorm::load(f, p + "norm2", d),
                          Linear::load(f, p + "ff1", d, 2 * d),
                          Linear::load(f, p + "ff2", 2 * d, d)});
  }
  n.dense_ = Linear::load(f, "dense", d, kDense);
  n.fuse_ = Linear::load(f, "fuse", d + kDense, d);
  n.fuse_norm_ = LayerNorm::load(f, "fuse_norm", d);
  n.intention_points_ = load_matrix(f, "intention_points", n.modes_, 2);
  n.int1_ = Linear::load(f, "int1", 2, d);
  n.int2_ = Linear::load(f, "int2", d, d);
  for (int l = 0; l < dec_layers; ++l) {
    const std::string p = "decoder." + std::to_string(l) + ".";
    DecoderLayer layer{Attention::load(f, p + "agent_attn", d, n.heads_),
                       Attention::load(f, p + "cross_attn", d, n.heads_),
                       {},
                       LayerNorm::load(f, p + "norm1", d),
                       LayerNorm::load(f, p + "norm2", d),
                       {},
                       LayerNorm::load(f, p + "norm4", d),
                       Linear::load(f, p + "ff1", d, 2 * d),
                       Linear::load(f, p + "ff2", 2 * d, d)};
    if (n.joint_) {
      layer.scene_attn = Attention::load(f, p + "scene_attn", d, n.heads_);
      layer.norm3 = LayerNorm::load(f, p + "norm3", d);
    }
    n.decoder_.push_back(std::move(layer));
  }
  n.reg1_ = Linear::load(f, "reg1", d, d);
  n.reg2_ = Linear::load(f, "reg2", d, kFutureSteps * kGaussianParams);
  n.score1_ = Linear::load(f, "score1", d, d);
  n.score2_ = Linear::load(f, "score2", d, 1);
  return n;
}

Matrix TransformerNet::polyline(const Matrix& history) const {
  const Eigen::Index n = history.rows();
  // All steps of all objects at once: (N * steps) x kStepFeatures (row-major reshape).
  const Matrix steps = Eigen::Map<const Matrix>(history.data(), n * kHistorySteps, kStepFeatures);
  const Matrix p = relu(poly1_(steps));
  Matrix cat(n * kHistorySteps, 2 * hidden_);
  for (Eigen::Index i = 0; i < n; ++i) {
    const float* flags = history.row(i).data();
    const RowVector g =
        masked_max(p.middleRows(i * kHistorySteps, kHistorySteps), flags, kHistorySteps);
    cat.block(i * kHistorySteps, 0, kHistorySteps, hidden_) =
        p.middleRows(i * kHistorySteps, kHistorySteps);
    cat.block(i * kHistorySteps, hidden_, kHistorySteps, hidden_) = g.replicate(kHistorySteps, 1);
  }
  const Matrix q = relu(poly2_(cat));
  Matrix pooled(n, hidden_);
  for (Eigen::Index i = 0; i < n; ++i) {
    pooled.row(i) = masked_max(q.middleRows(i * kHistorySteps, kHistorySteps),
                               history.row(i).data(), kHistorySteps);
  }
  return poly3_(pooled);
}

SceneOutput TransformerNet::forward(const Matrix& history, const Matrix& scene) const {
  const Eigen::Index n = history.rows();
  const Eigen::Index m = modes_;
  const Matrix pc = pos2_(relu(pos1_(scene)));
  Matrix x = polyline(history);
  for (const EncoderLayer& l : encoder_) {
    const Matrix xp = x + pc;
    x = l.norm1(x + l.attn(xp, xp, x));
    x = l.norm2(x + l.ff2(relu(l.ff1(x))));
  }
  SceneOutput out;
  out.dense = dense_(x);
  Matrix cat(n, hidden_ + out.dense.cols());
  cat << x, out.dense;
  const Matrix fc = fuse_norm_(x + fuse_(cat));
  const Matrix e = int2_(relu(int1_(intention_points_ / kOutputScale)));
  // Queries and their position embeddings, row i * M + j.
  Matrix q(n * m, hidden_);
  Matrix pi(n * m, hidden_);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < m; ++j) {
      q.row(i * m + j) = fc.row(i);
      pi.row(i * m + j) = e.row(j) + pc.row(i);
    }
  }
  const Matrix keys = fc + pc;
  for (const DecoderLayer& l : decoder_) {
    // Eq. 1: among the M intentions of each object.
    Matrix a(n * m, hidden_);
    const Matrix qp = q + pi;
    for (Eigen::Index i = 0; i < n; ++i) {
      a.middleRows(i * m, m) =
          l.agent_attn(qp.middleRows(i * m, m), qp.middleRows(i * m, m), q.middleRows(i * m, m));
    }
    q = l.norm1(q + a);
    // Eq. 2: every intention to the scene context.
    q = l.norm2(q + l.cross_attn(q + pi, keys, fc));
    // Eq. 3: among the objects within each mode (the M x N view).
    if (joint_) {
      Matrix s(n * m, hidden_);
      Matrix view(n, hidden_);
      Matrix view_pos(n, hidden_);
      for (Eigen::Index j = 0; j < m; ++j) {
        for (Eigen::Index i = 0; i < n; ++i) {
          view.row(i) = q.row(i * m + j);
          view_pos.row(i) = q.row(i * m + j) + pi.row(i * m + j);
        }
        const Matrix r = l.scene_attn(view_pos, view_pos, view);
        for (Eigen::Index i = 0; i < n; ++i) s.row(i * m + j) = r.row(i);
      }
      q = l.norm3(q + s);
    }
    q = l.norm4(q + l.ff2(relu(l.ff1(q))));
  }
  out.raw = reg2_(relu(reg1_(q)));
  const Matrix score = score2_(relu(score1_(q)));  // (N * M) x 1
  Matrix logits = Eigen::Map<const Matrix>(score.data(), n, m);
  if (joint_) {
    const RowVector mean = logits.colwise().mean();
    out.weights = softmax_rows(mean).replicate(n, 1);
  } else {
    out.weights = softmax_rows(logits);
  }
  return out;
}

}  // namespace learned

namespace {
std::optional<std::string> check_file(const std::string& file, const char* name) {
  if (file.empty()) return std::string(name) + ".weights_file is empty";
  return std::nullopt;
}
}  // namespace

std::optional<std::string> validate(const CooperRiskConfig& c) {
  return check_file(c.weights_file, "cooperrisk");
}
std::optional<std::string> validate(const CooperRiskMarginalConfig& c) {
  return check_file(c.weights_file, "cooperrisk_marginal");
}

TransformerPredictor::TransformerPredictor(const std::string& weights_file, bool joint)
    : net_(learned::TransformerNet::load(read_safetensors(weights_file),
                                         joint ? "cooperrisk" : "cooperrisk_marginal")) {}

PredictionResult TransformerPredictor::predict(const PredictionInput& input) {
  using namespace learned;
  PredictionResult result;
  result.set.ego_id = input.ego_id;
  result.set.stamp_ns = input.stamp_ns;
  result.set.ego_pose = input.ego_pose;
  result.set.predictor = std::string(name());
  result.set.joint_modes = net_.joint();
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
  const auto n = static_cast<Eigen::Index>(objects.size());
  Matrix history(n, kHistorySteps * kStepFeatures);
  Matrix scene(n, kSceneFeatures);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& frame = frames[static_cast<std::size_t>(i)];
    const auto h = history_features(*objects[static_cast<std::size_t>(i)], frame);
    history.row(i) = Eigen::Map<const RowVector>(h.data(), static_cast<Eigen::Index>(h.size()));
    const auto s = scene_features(frame);
    scene.row(i) = Eigen::Map<const RowVector>(s.data(), kSceneFeatures);
  }
  const SceneOutput out = net_.forward(history, scene);
  const int m = net_.modes();
  for (Eigen::Index i = 0; i < n; ++i) {
    msg::ObjectPrediction p{objects[static_cast<std::size_t>(i)]->track_id,
                            objects[static_cast<std::size_t>(i)]->object_class,
                            {}};
    for (int j = 0; j < m; ++j) {
      std::array<GaussianStep, kFutureSteps> steps;
      const float* raw = out.raw.row(i * m + j).data();
      for (int k = 0; k < kFutureSteps; ++k) {
        steps[static_cast<std::size_t>(k)] = decode_step(raw + k * kGaussianParams);
      }
      p.modes.push_back(to_ego_mode(steps, frames[static_cast<std::size_t>(i)], out.weights(i, j)));
    }
    result.set.objects.push_back(std::move(p));
  }
  return result;
}

}  // namespace cooperrisk::prediction
