#include "cooperrisk/eval/fused_prediction_scores.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "cooperrisk/assignment/assignment.hpp"

namespace cooperrisk::eval {
namespace {

constexpr std::int64_t kStampToleranceNs = 1'000'000;

double wrap_angle(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

// World frame -> the frame of `pose` (level: roll and pitch ignored, as the fused views).
struct ToEgo {
  explicit ToEgo(const msg::Pose3& pose)
      : pose_(pose), cos_(std::cos(pose.yaw_rad)), sin_(std::sin(pose.yaw_rad)) {}
  [[nodiscard]] msg::Box3 box(const msg::Box3& world) const {
    msg::Box3 b = world;
    const double dx = world.x_m - pose_.x_m;
    const double dy = world.y_m - pose_.y_m;
    b.x_m = cos_ * dx + sin_ * dy;
    b.y_m = -sin_ * dx + cos_ * dy;
    b.z_m = world.z_m - pose_.z_m;
    b.yaw_rad = wrap_angle(world.yaw_rad - pose_.yaw_rad);
    return b;
  }

 private:
  msg::Pose3 pose_;
  double cos_, sin_;
};

// Index of the tick stamped `stamp_ns` (within the tolerance), or truth.size().
std::size_t tick_at(const std::vector<msg::GroundTruth>& truth, std::int64_t stamp_ns) {
  const auto it =
      std::lower_bound(truth.begin(), truth.end(), stamp_ns - kStampToleranceNs,
                       [](const msg::GroundTruth& g, std::int64_t s) { return g.stamp_ns < s; });
  if (it == truth.end() || std::llabs(it->stamp_ns - stamp_ns) > kStampToleranceNs)
    return truth.size();
  return static_cast<std::size_t>(it - truth.begin());
}

const msg::GroundTruthObject* find_object(const msg::GroundTruth& g, std::uint32_t id) {
  const auto it = std::find_if(g.objects.begin(), g.objects.end(),
                               [id](const msg::GroundTruthObject& o) { return o.object_id == id; });
  return it == g.objects.end() ? nullptr : &*it;
}

}  // namespace

std::vector<GroundTruthFuture> ground_truth_futures(const std::vector<msg::GroundTruth>& truth,
                                                    std::size_t tick, const std::string& ego_id,
                                                    const msg::Pose3& ego_pose,
                                                    const EvaluationRange& range,
                                                    const FutureSpec& spec) {
  std::vector<GroundTruthFuture> out;
  if (tick >= truth.size()) return out;
  const ToEgo to_ego(ego_pose);
  const auto period_ns = static_cast<std::int64_t>(std::llround(spec.future_period_s * 1e9));
  std::vector<std::size_t> future_ticks;
  for (std::size_t k = 1; k <= spec.future_steps; ++k) {
    future_ticks.push_back(
        tick_at(truth, truth[tick].stamp_ns + static_cast<std::int64_t>(k) * period_ns));
  }
  for (const msg::GroundTruthObject& o : truth[tick].objects) {
    if (!ego_id.empty() && o.agent_id == ego_id) continue;
    const msg::Box3 now = to_ego.box(o.box);
    if (now.x_m < range.min_x_m || now.x_m > range.max_x_m || now.y_m < range.min_y_m ||
        now.y_m > range.max_y_m)
      continue;
    GroundTruthFuture f;
    f.object_id = o.object_id;
    f.object_class = o.object_class;
    f.box = now;
    for (std::size_t k = 0; k < future_ticks.size(); ++k) {
      FuturePoint p;
      p.t_s = static_cast<double>(k + 1) * spec.future_period_s;
      const msg::GroundTruthObject* later = future_ticks[k] < truth.size()
                                                ? find_object(truth[future_ticks[k]], o.object_id)
                                                : nullptr;
      if (later == nullptr) {
        p.valid = false;
      } else {
        const msg::Box3 b = to_ego.box(later->box);
        p.x_m = b.x_m;
        p.y_m = b.y_m;
        p.heading_rad = b.yaw_rad;
      }
      f.steps.push_back(p);
    }
    out.push_back(std::move(f));
  }
  return out;
}

std::vector<PredictionSample> fused_samples(const std::vector<ViewRecord>& ticks,
                                            const SampleConfig& config, double match_distance_m) {
  std::vector<PredictionSample> out;
  const auto period_ns = std::llround(config.sample_period_s * 1e9);
  if (ticks.empty() || period_ns <= 0) return out;
  std::vector<msg::GroundTruth> truth;
  truth.reserve(ticks.size());
  for (const ViewRecord& r : ticks) truth.push_back(r.truth);
  const FutureSpec spec{config.future_steps, config.future_period_s};
  const EvaluationRange range{-config.range_x_m, config.range_x_m, -config.range_y_m,
                              config.range_y_m};
  const auto first_ns = truth.front().stamp_ns;
  const auto history_ns = std::llround(config.history_length_s * 1e9);
  for (std::size_t tick = 0; tick < ticks.size(); ++tick) {
    const std::int64_t since = truth[tick].stamp_ns - first_ns - history_ns;
    if (since < -kStampToleranceNs) continue;
    const std::int64_t off = (since + kStampToleranceNs) % period_ns;
    if (off > 2 * kStampToleranceNs) continue;
    for (const auto& [ego, view] : ticks[tick].objects) {
      const auto futures = ground_truth_futures(truth, tick, ego, view.ego_pose, range, spec);
      std::vector<double> costs(view.objects.size() * futures.size(), assignment::kForbidden);
      for (std::size_t r = 0; r < view.objects.size(); ++r) {
        for (std::size_t c = 0; c < futures.size(); ++c) {
          const auto& f = futures[c];
          if (!std::all_of(f.steps.begin(), f.steps.end(),
                           [](const FuturePoint& p) { return p.valid; }))
            continue;
          costs[r * futures.size() + c] = std::hypot(view.objects[r].box.x_m - f.box.x_m,
                                                     view.objects[r].box.y_m - f.box.y_m);
        }
      }
      const assignment::Assignment match =
          assignment::solve(costs, view.objects.size(), futures.size(), match_distance_m);
      PredictionSample sample;
      sample.t_s = static_cast<double>(truth[tick].stamp_ns) * 1e-9;
      sample.stamp_ns = view.stamp_ns;
      sample.ego_id = ego;
      sample.ego_pose = view.ego_pose;
      for (std::size_t r = 0; r < view.objects.size(); ++r) {
        const int c = match.row_to_col[r];
        if (c < 0) continue;
        sample.objects.push_back(view.objects[r]);
        sample.futures.push_back(futures[static_cast<std::size_t>(c)]);
      }
      if (!sample.objects.empty()) out.push_back(std::move(sample));
    }
  }
  return out;
}

PredictionMetrics score_fused_predictions(const PlanningResult& result,
                                          const EvaluationRange& range,
                                          const PredictionMetricsConfig& config,
                                          const FutureSpec& spec) {
  PredictionMetricsAccumulator acc(config);
  const auto views = result.pipeline.ticks.find("fusion");
  if (views == result.pipeline.ticks.end() || result.truth.empty()) return acc.result();
  // Per CAV and stamp: the fused view the predictor was given.
  std::map<std::pair<std::string, std::int64_t>, const msg::FusedObjects*> inputs;
  for (const ViewRecord& record : views->second) {
    for (const auto& [ego, view] : record.objects) inputs[{ego, view.stamp_ns}] = &view;
  }
  const auto horizon_ns = static_cast<std::int64_t>(
      std::llround(static_cast<double>(spec.future_steps) * spec.future_period_s * 1e9));
  const std::int64_t last_ns = result.truth.back().stamp_ns;
  for (const auto& [ego, sets] : result.predictions_by_ego) {
    for (const msg::PredictionSet& set : sets) {
      if (set.stamp_ns + horizon_ns > last_ns + kStampToleranceNs) continue;
      const auto input = inputs.find({ego, set.stamp_ns});
      const std::size_t tick = tick_at(result.truth, set.stamp_ns);
      if (input == inputs.end() || tick >= result.truth.size()) continue;
      const std::vector<GroundTruthFuture> truth =
          ground_truth_futures(result.truth, tick, ego, set.ego_pose, range, spec);
      acc.add(set, input->second->objects, truth);
    }
  }
  return acc.result();
}

}  // namespace cooperrisk::eval
