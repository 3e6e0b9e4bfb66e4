#include "cooperrisk/eval/prediction_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "cooperrisk/assignment/assignment.hpp"
#include "cooperrisk/geometry/bev_iou.hpp"

namespace cooperrisk::eval {
namespace {

// Steps of a predictor and of the ground truth are on the same grid; a larger gap means a
// predictor at another rate, whose step k is not the truth's step k.
constexpr double kStepTimeToleranceS = 1e-3;

bool covers(const msg::PredictedMode& mode, const GroundTruthFuture& truth) {
  if (mode.steps.size() < truth.steps.size()) return false;
  for (std::size_t k = 0; k < truth.steps.size(); ++k) {
    if (!(std::abs(mode.steps[k].t_s - truth.steps[k].t_s) <= kStepTimeToleranceS)) return false;
  }
  return true;
}

struct ModeErrors {
  std::optional<double> ade;
  std::optional<double> fde;
};

ModeErrors mode_errors(const msg::PredictedMode& mode, const GroundTruthFuture& truth) {
  double sum = 0.0;
  std::size_t valid = 0;
  for (std::size_t k = 0; k < truth.steps.size(); ++k) {
    const FuturePoint& g = truth.steps[k];
    if (!g.valid) continue;
    sum += std::hypot(mode.steps[k].x_m - g.x_m, mode.steps[k].y_m - g.y_m);
    ++valid;
  }
  ModeErrors e;
  if (valid > 0) e.ade = sum / static_cast<double>(valid);
  if (!truth.steps.empty() && truth.steps.back().valid) {
    const std::size_t last = truth.steps.size() - 1;
    e.fde = std::hypot(mode.steps[last].x_m - truth.steps[last].x_m,
                       mode.steps[last].y_m - truth.steps[last].y_m);
  }
  return e;
}

void keep_min(std::optional<double>& best, const std::optional<double>& candidate) {
  if (candidate && (!best || *candidate < *best)) best = candidate;
}

// Weights normalised to sum 1 (uniform when they do not have a positive sum).
std::vector<double> normalised_weights(const msg::ObjectPrediction& p, std::size_t modes) {
  std::vector<double> w(modes, 0.0);
  double sum = 0.0;
  for (std::size_t j = 0; j < modes; ++j) {
    w[j] = std::isfinite(p.modes[j].weight) ? std::max(0.0, p.modes[j].weight) : 0.0;
    sum += w[j];
  }
  for (double& x : w) x = sum > 0.0 ? x / sum : 1.0 / static_cast<double>(modes);
  return w;
}

msg::Box3 footprint(const msg::PredictedStep& step, const msg::Box3& size) {
  msg::Box3 b = size;
  b.x_m = step.x_m;
  b.y_m = step.y_m;
  b.yaw_rad = step.heading_rad;
  return b;
}

bool modes_overlap(const msg::PredictedMode& a, const msg::Box3& box_a, const msg::PredictedMode& b,
                   const msg::Box3& box_b) {
  const std::size_t steps = std::min(a.steps.size(), b.steps.size());
  for (std::size_t s = 0; s < steps; ++s) {
    if (geometry::bev_intersection_area(footprint(a.steps[s], box_a),
                                        footprint(b.steps[s], box_b)) > 0.0) {
      return true;
    }
  }
  return false;
}

// Axis-aligned bounds of every footprint of every mode: pairs whose bounds are apart
// cannot overlap, which skips most of the M^2 x steps box tests of a large scene.
struct Bounds {
  double min_x = std::numeric_limits<double>::infinity();
  double min_y = std::numeric_limits<double>::infinity();
  double max_x = -std::numeric_limits<double>::infinity();
  double max_y = -std::numeric_limits<double>::infinity();
  [[nodiscard]] bool intersects(const Bounds& o) const {
    return min_x <= o.max_x && o.min_x <= max_x && min_y <= o.max_y && o.min_y <= max_y;
  }
};

Bounds trajectory_bounds(const msg::ObjectPrediction& p, const msg::Box3& size) {
  const double r = 0.5 * std::hypot(size.length_m, size.width_m);
  Bounds b;
  for (const msg::PredictedMode& m : p.modes) {
    for (const msg::PredictedStep& s : m.steps) {
      b.min_x = std::min(b.min_x, s.x_m - r);
      b.min_y = std::min(b.min_y, s.y_m - r);
      b.max_x = std::max(b.max_x, s.x_m + r);
      b.max_y = std::max(b.max_y, s.y_m + r);
    }
  }
  return b;
}

// A prediction together with the track it was made from.
struct PredictedAgent {
  const msg::ObjectPrediction* prediction = nullptr;
  const msg::TrackedObject* track = nullptr;
};

// The predictions that have a mode and a track; `malformed` counts the others.
std::vector<PredictedAgent> predicted_agents(const msg::PredictionSet& predictions,
                                             std::span<const msg::TrackedObject> tracks,
                                             std::size_t* malformed) {
  std::unordered_map<std::uint32_t, const msg::TrackedObject*> by_id;
  for (const msg::TrackedObject& t : tracks) by_id.emplace(t.track_id, &t);
  std::vector<PredictedAgent> agents;
  agents.reserve(predictions.objects.size());
  for (const msg::ObjectPrediction& p : predictions.objects) {
    const auto it = by_id.find(p.track_id);
    if (p.modes.empty() || it == by_id.end()) {
      if (malformed != nullptr) ++*malformed;
      continue;
    }
    agents.push_back({&p, it->second});
  }
  return agents;
}

void check(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("prediction metrics config: " + what);
}

}  // namespace

std::vector<std::size_t> top_modes(const msg::ObjectPrediction& prediction, std::size_t k) {
  std::vector<std::size_t> order(prediction.modes.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  const auto weight = [&](std::size_t j) {
    const double w = prediction.modes[j].weight;
    return std::isfinite(w) ? w : -std::numeric_limits<double>::infinity();
  };
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return weight(a) > weight(b); });
  order.resize(std::min(k, order.size()));
  return order;
}

std::optional<DisplacementErrors> displacement_errors(const msg::ObjectPrediction& prediction,
                                                      const GroundTruthFuture& truth,
                                                      std::size_t k_modes) {
  const std::vector<std::size_t> modes = top_modes(prediction, std::max<std::size_t>(k_modes, 1));
  if (modes.empty()) return std::nullopt;
  DisplacementErrors out;
  for (std::size_t rank = 0; rank < modes.size(); ++rank) {
    const msg::PredictedMode& mode = prediction.modes[modes[rank]];
    if (!covers(mode, truth)) return std::nullopt;
    const ModeErrors e = mode_errors(mode, truth);
    if (rank == 0) {
      out.ade_top1_m = e.ade;
      out.fde_top1_m = e.fde;
    }
    keep_min(out.min_ade_m, e.ade);
    keep_min(out.min_fde_m, e.fde);
  }
  return out;
}

double overlap_probability(const msg::ObjectPrediction& a, const msg::Box3& box_a,
                           const msg::ObjectPrediction& b, const msg::Box3& box_b,
                           bool joint_modes) {
  if (a.modes.empty() || b.modes.empty()) return 0.0;
  if (joint_modes) {
    const std::size_t modes = std::min(a.modes.size(), b.modes.size());
    const std::vector<double> w = normalised_weights(a, modes);
    double p = 0.0;
    for (std::size_t j = 0; j < modes; ++j) {
      if (modes_overlap(a.modes[j], box_a, b.modes[j], box_b)) p += w[j];
    }
    return p;
  }
  const std::vector<double> wa = normalised_weights(a, a.modes.size());
  const std::vector<double> wb = normalised_weights(b, b.modes.size());
  double p = 0.0;
  for (std::size_t j = 0; j < a.modes.size(); ++j) {
    for (std::size_t jj = 0; jj < b.modes.size(); ++jj) {
      if (modes_overlap(a.modes[j], box_a, b.modes[jj], box_b)) p += wa[j] * wb[jj];
    }
  }
  return p;
}

OverlapSum trajectory_overlap(const msg::PredictionSet& predictions,
                              std::span<const msg::TrackedObject> tracks) {
  const std::vector<PredictedAgent> agents = predicted_agents(predictions, tracks, nullptr);
  std::vector<Bounds> bounds;
  bounds.reserve(agents.size());
  for (const PredictedAgent& a : agents)
    bounds.push_back(trajectory_bounds(*a.prediction, a.track->box));
  OverlapSum sum;
  for (std::size_t i = 0; i < agents.size(); ++i) {
    for (std::size_t k = i + 1; k < agents.size(); ++k) {
      ++sum.pairs;
      if (!bounds[i].intersects(bounds[k])) continue;
      sum.probability_sum +=
          overlap_probability(*agents[i].prediction, agents[i].track->box, *agents[k].prediction,
                              agents[k].track->box, predictions.joint_modes);
    }
  }
  return sum;
}

void EpaCounts::add(const EpaCounts& other) {
  hits += other.hits;
  predicted += other.predicted;
  matched += other.matched;
  ground_truth += other.ground_truth;
}

std::optional<double> EpaCounts::value(double alpha) const {
  if (ground_truth == 0) return std::nullopt;
  const auto false_positives = static_cast<double>(predicted - matched);
  const double score =
      (static_cast<double>(hits) - alpha * false_positives) / static_cast<double>(ground_truth);
  return std::max(0.0, score);
}

PredictionMetricsAccumulator::PredictionMetricsAccumulator(const PredictionMetricsConfig& config)
    : config_(config) {
  check(config.k_modes >= 1, "k_modes = " + std::to_string(config.k_modes) + ", expected >= 1");
  check(config.match_distance_m > 0.0 && std::isfinite(config.match_distance_m),
        "match_distance_m = " + std::to_string(config.match_distance_m) + ", expected > 0");
  check(config.miss_threshold_m > 0.0 && std::isfinite(config.miss_threshold_m),
        "miss_threshold_m = " + std::to_string(config.miss_threshold_m) + ", expected > 0");
  check(config.epa_false_positive_weight >= 0.0 && std::isfinite(config.epa_false_positive_weight),
        "epa_false_positive_weight = " + std::to_string(config.epa_false_positive_weight) +
            ", expected >= 0");
}

void PredictionMetricsAccumulator::add(const msg::PredictionSet& predictions,
                                       std::span<const msg::TrackedObject> tracks,
                                       std::span<const GroundTruthFuture> truth) {
  const std::vector<PredictedAgent> agents =
      predicted_agents(predictions, tracks, &counts_.malformed_predictions);
  ++counts_.frames;
  counts_.predicted_agents += agents.size();
  counts_.ground_truth_agents += truth.size();

  std::vector<double> costs(agents.size() * truth.size());
  for (std::size_t r = 0; r < agents.size(); ++r) {
    for (std::size_t c = 0; c < truth.size(); ++c) {
      costs[r * truth.size() + c] = std::hypot(agents[r].track->box.x_m - truth[c].box.x_m,
                                               agents[r].track->box.y_m - truth[c].box.y_m);
    }
  }
  const assignment::Assignment match =
      assignment::solve(costs, agents.size(), truth.size(), config_.match_distance_m);

  EpaCounts epa;
  epa.predicted = agents.size();
  epa.matched = match.pairs;
  for (const GroundTruthFuture& g : truth) {
    if (!g.steps.empty() && g.steps.back().valid) ++epa.ground_truth;
  }
  for (std::size_t r = 0; r < agents.size(); ++r) {
    const int c = match.row_to_col[r];
    if (c < 0) continue;
    const auto e = displacement_errors(*agents[r].prediction, truth[static_cast<std::size_t>(c)],
                                       config_.k_modes);
    if (!e) {
      ++counts_.malformed_predictions;
      continue;
    }
    if (e->min_ade_m) {
      sums_.ade += *e->min_ade_m;
      sums_.ade_k1 += *e->ade_top1_m;
      ++sums_.ade_n;
    }
    if (e->min_fde_m) {
      sums_.fde += *e->min_fde_m;
      sums_.fde_k1 += *e->fde_top1_m;
      ++sums_.fde_n;
      const bool miss = *e->min_fde_m > config_.miss_threshold_m;
      sums_.misses += miss ? 1 : 0;
      epa.hits += miss ? 0 : 1;
    }
  }
  counts_.matched_agents += match.pairs;
  counts_.epa_counts.add(epa);

  const OverlapSum overlap = trajectory_overlap(predictions, tracks);
  overlap_sum_ += overlap.probability_sum;
  counts_.overlap_pairs += overlap.pairs;
}

void PredictionMetricsAccumulator::merge(const PredictionMetricsAccumulator& other) {
  counts_.frames += other.counts_.frames;
  counts_.predicted_agents += other.counts_.predicted_agents;
  counts_.ground_truth_agents += other.counts_.ground_truth_agents;
  counts_.matched_agents += other.counts_.matched_agents;
  counts_.malformed_predictions += other.counts_.malformed_predictions;
  counts_.epa_counts.add(other.counts_.epa_counts);
  counts_.overlap_pairs += other.counts_.overlap_pairs;
  sums_.ade += other.sums_.ade;
  sums_.fde += other.sums_.fde;
  sums_.ade_k1 += other.sums_.ade_k1;
  sums_.fde_k1 += other.sums_.fde_k1;
  sums_.ade_n += other.sums_.ade_n;
  sums_.fde_n += other.sums_.fde_n;
  sums_.misses += other.sums_.misses;
  overlap_sum_ += other.overlap_sum_;
}

PredictionMetrics PredictionMetricsAccumulator::result() const {
  PredictionMetrics m = counts_;
  const auto mean = [](double sum, std::size_t n) {
    return n == 0 ? std::nullopt : std::optional<double>(sum / static_cast<double>(n));
  };
  m.min_ade_m = mean(sums_.ade, sums_.ade_n);
  m.min_ade_k1_m = mean(sums_.ade_k1, sums_.ade_n);
  m.min_fde_m = mean(sums_.fde, sums_.fde_n);
  m.min_fde_k1_m = mean(sums_.fde_k1, sums_.fde_n);
  m.miss_rate = mean(static_cast<double>(sums_.misses), sums_.fde_n);
  m.epa = m.epa_counts.value(config_.epa_false_positive_weight);
  m.tor = mean(overlap_sum_, m.overlap_pairs);
  return m;
}

}  // namespace cooperrisk::eval
