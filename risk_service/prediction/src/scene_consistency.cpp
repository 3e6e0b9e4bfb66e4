#include "cooperrisk/prediction/scene_consistency.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cooperrisk/geometry/bev_iou.hpp"

namespace cooperrisk::prediction {
namespace {

using Assignment = std::vector<std::size_t>;  // mode index per object

// Which mode pairs of two objects conflict: conflict[a * modes_k + b].
struct PairConflicts {
  std::size_t i = 0;
  std::size_t k = 0;
  std::size_t modes_k = 0;
  std::vector<char> conflict;
  [[nodiscard]] bool at(std::size_t a, std::size_t b) const { return conflict[a * modes_k + b] != 0; }
};

msg::Box3 step_box(const msg::PredictedStep& s, double length_m, double width_m) {
  msg::Box3 b;
  b.x_m = s.x_m;
  b.y_m = s.y_m;
  b.length_m = length_m;
  b.width_m = width_m;
  b.yaw_rad = s.heading_rad;
  return b;
}

double radius(const SceneObject& o) { return 0.5 * std::hypot(o.length_m, o.width_m); }

// Axis-aligned box around every predicted box of an object.
struct Envelope {
  double min_x = std::numeric_limits<double>::infinity();
  double min_y = std::numeric_limits<double>::infinity();
  double max_x = -std::numeric_limits<double>::infinity();
  double max_y = -std::numeric_limits<double>::infinity();
};

Envelope envelope(const SceneObject& o) {
  Envelope e;
  const double r = radius(o);
  for (const msg::PredictedMode& m : o.prediction.modes) {
    for (const msg::PredictedStep& s : m.steps) {
      e.min_x = std::min(e.min_x, s.x_m - r);
      e.max_x = std::max(e.max_x, s.x_m + r);
      e.min_y = std::min(e.min_y, s.y_m - r);
      e.max_y = std::max(e.max_y, s.y_m + r);
    }
  }
  return e;
}

bool intersects(const Envelope& a, const Envelope& b) {
  return a.min_x <= b.max_x && b.min_x <= a.max_x && a.min_y <= b.max_y && b.min_y <= a.max_y;
}

std::vector<PairConflicts> find_conflicts(std::span<const SceneObject> objects) {
  std::vector<Envelope> env;
  env.reserve(objects.size());
  for (const SceneObject& o : objects) env.push_back(envelope(o));
  std::vector<PairConflicts> pairs;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    for (std::size_t k = i + 1; k < objects.size(); ++k) {
      if (!intersects(env[i], env[k])) continue;
      const auto& mi = objects[i].prediction.modes;
      const auto& mk = objects[k].prediction.modes;
      PairConflicts p{i, k, mk.size(), std::vector<char>(mi.size() * mk.size(), 0)};
      bool any = false;
      for (std::size_t a = 0; a < mi.size(); ++a) {
        for (std::size_t b = 0; b < mk.size(); ++b) {
          const bool c = modes_overlap(mi[a], objects[i].length_m, objects[i].width_m, mk[b],
                                       objects[k].length_m, objects[k].width_m);
          p.conflict[a * mk.size() + b] = c ? 1 : 0;
          any = any || c;
        }
      }
      if (any) pairs.push_back(std::move(p));
    }
  }
  return pairs;
}

int count_conflicts(const std::vector<PairConflicts>& pairs, const Assignment& a) {
  int n = 0;
  for (const PairConflicts& p : pairs) n += p.at(a[p.i], a[p.k]) ? 1 : 0;
  return n;
}

// Cost of object `i` taking mode `mode` against the others' current modes.
double local_cost(std::span<const SceneObject> objects, const std::vector<PairConflicts>& pairs,
                  const std::vector<std::vector<std::size_t>>& pairs_of, const Assignment& a,
                  std::size_t i, std::size_t mode, double penalty) {
  const double w = objects[i].prediction.modes[mode].weight;
  double cost = -std::log(std::max(w, 1e-12));
  for (const std::size_t pi : pairs_of[i]) {
    const PairConflicts& p = pairs[pi];
    const bool c = p.i == i ? p.at(mode, a[p.k]) : p.at(a[p.i], mode);
    if (c) cost += penalty;
  }
  return cost;
}

void repair(std::span<const SceneObject> objects, const std::vector<PairConflicts>& pairs,
            const std::vector<std::vector<std::size_t>>& pairs_of, Assignment& a,
            const SceneConfig& config) {
  for (int sweep = 0; sweep < config.max_sweeps; ++sweep) {
    bool changed = false;
    for (std::size_t i = 0; i < objects.size(); ++i) {
      if (pairs_of[i].empty()) continue;
      const double current =
          local_cost(objects, pairs, pairs_of, a, i, a[i], config.overlap_penalty);
      std::size_t best = a[i];
      double best_cost = current;
      for (std::size_t m = 0; m < objects[i].prediction.modes.size(); ++m) {
        const double c = local_cost(objects, pairs, pairs_of, a, i, m, config.overlap_penalty);
        if (c < best_cost - 1e-12) {
          best = m;
          best_cost = c;
        }
      }
      if (best != a[i]) {
        a[i] = best;
        changed = true;
      }
    }
    if (!changed) return;
  }
}

double hypothesis_weight(std::span<const SceneObject> objects, const Assignment& a) {
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    if (objects[i].prediction.modes.size() < 2) continue;
    sum += objects[i].prediction.modes[a[i]].weight;
    ++n;
  }
  return n > 0 ? sum / n : 1.0;
}

}  // namespace

bool modes_overlap(const msg::PredictedMode& a, double la, double wa, const msg::PredictedMode& b,
                   double lb, double wb) {
  const double reach = 0.5 * (std::hypot(la, wa) + std::hypot(lb, wb));
  const std::size_t steps = std::min(a.steps.size(), b.steps.size());
  for (std::size_t s = 0; s < steps; ++s) {
    const msg::PredictedStep& p = a.steps[s];
    const msg::PredictedStep& q = b.steps[s];
    if (std::hypot(p.x_m - q.x_m, p.y_m - q.y_m) > reach) continue;
    if (geometry::bev_intersection_area(step_box(p, la, wa), step_box(q, lb, wb)) > 0.0) return true;
  }
  return false;
}

SceneStats select_joint_modes(std::span<SceneObject> objects, int max_modes,
                              const SceneConfig& config) {
  SceneStats stats;
  const std::vector<PairConflicts> pairs = find_conflicts(objects);
  std::vector<std::vector<std::size_t>> pairs_of(objects.size());
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    pairs_of[pairs[p].i].push_back(p);
    pairs_of[pairs[p].k].push_back(p);
  }
  std::vector<Assignment> hypotheses;
  for (int j = 0; j < max_modes; ++j) {
    Assignment a(objects.size());
    for (std::size_t i = 0; i < objects.size(); ++i) {
      const std::size_t n = objects[i].prediction.modes.size();
      a[i] = static_cast<std::size_t>(j) < n ? static_cast<std::size_t>(j) : 0;
    }
    const int before = count_conflicts(pairs, a);
    repair(objects, pairs, pairs_of, a, config);
    if (std::find(hypotheses.begin(), hypotheses.end(), a) != hypotheses.end()) continue;
    stats.conflicts_before += before;
    stats.conflicts_after += count_conflicts(pairs, a);
    hypotheses.push_back(std::move(a));
  }
  std::vector<double> weights;
  double total = 0.0;
  for (const Assignment& a : hypotheses) {
    weights.push_back(hypothesis_weight(objects, a));
    total += weights.back();
  }
  for (std::size_t i = 0; i < objects.size(); ++i) {
    std::vector<msg::PredictedMode> joint;
    for (std::size_t h = 0; h < hypotheses.size(); ++h) {
      msg::PredictedMode m = objects[i].prediction.modes[hypotheses[h][i]];
      m.weight = total > 0.0 ? weights[h] / total : 1.0 / static_cast<double>(hypotheses.size());
      joint.push_back(std::move(m));
    }
    objects[i].prediction.modes = std::move(joint);
  }
  stats.hypotheses = static_cast<int>(hypotheses.size());
  return stats;
}

}  // namespace cooperrisk::prediction
