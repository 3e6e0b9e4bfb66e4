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
  [[nodiscard]] bool at(std::size_t a, std::size_t b) const {
    return conflict[a * modes_k + b] != 0;
  }
};

double radius(const SceneObject& o) { return 0.5 * std::hypot(o.length_m, o.width_m); }

// One predicted footprint: centre and heading direction.
struct StepPose {
  double x = 0.0;
  double y = 0.0;
  double c = 1.0;
  double s = 0.0;
};

StepPose pose_of(const msg::PredictedStep& p) {
  return {p.x_m, p.y_m, std::cos(p.heading_rad), std::sin(p.heading_rad)};
}

// Separating-axis test of two footprints: true when some box axis separates them (then
// their intersection area is 0). Exact, and much cheaper than the polygon clip, which
// only runs when this finds no separating axis.
bool separated(const StepPose& p, double la, double wa, const StepPose& q, double lb, double wb) {
  const double dx = q.x - p.x;
  const double dy = q.y - p.y;
  const double axes[4][2] = {{p.c, p.s}, {-p.s, p.c}, {q.c, q.s}, {-q.s, q.c}};
  for (const auto& ax : axes) {
    const double ra = 0.5 * la * std::abs(ax[0] * p.c + ax[1] * p.s) +
                      0.5 * wa * std::abs(-ax[0] * p.s + ax[1] * p.c);
    const double rb = 0.5 * lb * std::abs(ax[0] * q.c + ax[1] * q.s) +
                      0.5 * wb * std::abs(-ax[0] * q.s + ax[1] * q.c);
    if (std::abs(ax[0] * dx + ax[1] * dy) >= ra + rb) return true;
  }
  return false;
}

msg::Box3 box_of(const StepPose& p, double length_m, double width_m) {
  msg::Box3 b;
  b.x_m = p.x;
  b.y_m = p.y;
  b.length_m = length_m;
  b.width_m = width_m;
  b.yaw_rad = std::atan2(p.s, p.c);
  return b;
}

// The TOR overlap rule at one step (intersection area > 0), with cheap rejections first.
bool step_overlap(const StepPose& p, double la, double wa, const StepPose& q, double lb, double wb,
                  double reach) {
  const double dx = p.x - q.x;
  const double dy = p.y - q.y;
  if (dx * dx + dy * dy > reach * reach || separated(p, la, wa, q, lb, wb)) return false;
  return geometry::bev_intersection_area(box_of(p, la, wa), box_of(q, lb, wb)) > 0.0;
}

// Axis-aligned box around predicted footprints.
struct Envelope {
  double min_x = std::numeric_limits<double>::infinity();
  double min_y = std::numeric_limits<double>::infinity();
  double max_x = -std::numeric_limits<double>::infinity();
  double max_y = -std::numeric_limits<double>::infinity();
  void add(double x, double y, double r) {
    min_x = std::min(min_x, x - r);
    max_x = std::max(max_x, x + r);
    min_y = std::min(min_y, y - r);
    max_y = std::max(max_y, y + r);
  }
  void add(const Envelope& e) {
    add(e.min_x, e.min_y, 0.0);
    add(e.max_x, e.max_y, 0.0);
  }
};

bool intersects(const Envelope& a, const Envelope& b) {
  return a.min_x <= b.max_x && b.min_x <= a.max_x && a.min_y <= b.max_y && b.min_y <= a.max_y;
}

// An object's modes prepared for many overlap tests.
struct Footprints {
  double length = 0.0;
  double width = 0.0;
  double radius = 0.0;
  std::vector<std::vector<StepPose>> poses;  // [mode][step]
  std::vector<Envelope> mode_envelopes;
  Envelope envelope;
};

Footprints footprints_of(const SceneObject& o) {
  Footprints f{o.length_m, o.width_m, radius(o), {}, {}, {}};
  for (const msg::PredictedMode& m : o.prediction.modes) {
    std::vector<StepPose> poses;
    Envelope e;
    for (const msg::PredictedStep& s : m.steps) {
      poses.push_back(pose_of(s));
      e.add(s.x_m, s.y_m, f.radius);
    }
    f.poses.push_back(std::move(poses));
    f.mode_envelopes.push_back(e);
    f.envelope.add(e);
  }
  return f;
}

bool modes_overlap(const Footprints& a, std::size_t ma, const Footprints& b, std::size_t mb) {
  if (!intersects(a.mode_envelopes[ma], b.mode_envelopes[mb])) return false;
  const auto& pa = a.poses[ma];
  const auto& pb = b.poses[mb];
  const double reach = a.radius + b.radius;
  for (std::size_t s = 0; s < std::min(pa.size(), pb.size()); ++s) {
    if (step_overlap(pa[s], a.length, a.width, pb[s], b.length, b.width, reach)) return true;
  }
  return false;
}

std::vector<PairConflicts> find_conflicts(std::span<const SceneObject> objects) {
  std::vector<Footprints> fp;
  fp.reserve(objects.size());
  for (const SceneObject& o : objects) fp.push_back(footprints_of(o));
  std::vector<PairConflicts> pairs;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    for (std::size_t k = i + 1; k < objects.size(); ++k) {
      if (!intersects(fp[i].envelope, fp[k].envelope)) continue;
      const std::size_t ni = fp[i].poses.size();
      const std::size_t nk = fp[k].poses.size();
      PairConflicts p{i, k, nk, std::vector<char>(ni * nk, 0)};
      bool any = false;
      for (std::size_t a = 0; a < ni; ++a) {
        for (std::size_t b = 0; b < nk; ++b) {
          const bool c = modes_overlap(fp[i], a, fp[k], b);
          p.conflict[a * nk + b] = c ? 1 : 0;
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
    if (step_overlap(pose_of(a.steps[s]), la, wa, pose_of(b.steps[s]), lb, wb, reach)) return true;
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
