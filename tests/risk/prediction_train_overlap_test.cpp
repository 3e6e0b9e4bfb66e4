// The joint model's footprint-overlap training term (footprint_overlap.hpp) against a
// scalar brute force, hand-computed cases and the oriented-box geometry it stands for.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "cooperrisk/geometry/bev_iou.hpp"
#include "footprint_overlap.hpp"
#include "training_data.hpp"

namespace cooperrisk::train {
namespace {

struct Scene {
  std::int64_t b, n, m, t;
  std::vector<float> centre, heading, length, width;  // row-major as the tensors
  std::vector<std::uint8_t> valid;
};

torch::Tensor as_tensor(const std::vector<float>& v, std::vector<std::int64_t> shape) {
  return torch::tensor(v, torch::kFloat32).reshape(shape);
}

torch::Tensor overlap_of(const Scene& s) {
  const auto valid = torch::tensor(std::vector<std::int64_t>(s.valid.begin(), s.valid.end()))
                         .reshape({s.b, s.n})
                         .to(torch::kBool);
  return footprint_overlap(as_tensor(s.centre, {s.b, s.n, s.m, s.t, 2}),
                           as_tensor(s.heading, {s.b, s.n, s.m, s.t, 2}),
                           as_tensor(s.length, {s.b, s.n}), as_tensor(s.width, {s.b, s.n}), valid);
}

// The definition, one disc pair at a time, in double precision.
std::vector<double> brute_force(const Scene& s) {
  std::vector<double> out(static_cast<std::size_t>(s.b), 0.0);
  const auto at = [&](const std::vector<float>& v, std::int64_t i, std::int64_t o, std::int64_t j,
                      std::int64_t k, int c) {
    return static_cast<double>(v[static_cast<std::size_t>((((i * s.n + o) * s.m + j) * s.t + k) * 2 + c)]);
  };
  for (std::int64_t i = 0; i < s.b; ++i) {
    for (std::int64_t o1 = 0; o1 < s.n; ++o1) {
      for (std::int64_t o2 = o1 + 1; o2 < s.n; ++o2) {
        if (!s.valid[static_cast<std::size_t>(i * s.n + o1)] ||
            !s.valid[static_cast<std::size_t>(i * s.n + o2)]) {
          continue;
        }
        const auto size = [&](const std::vector<float>& v, std::int64_t o) {
          return static_cast<double>(v[static_cast<std::size_t>(i * s.n + o)]);
        };
        const double r1 = std::min(size(s.length, o1), size(s.width, o1)) / 2;
        const double r2 = std::min(size(s.length, o2), size(s.width, o2)) / 2;
        const double h1 = size(s.length, o1) / 2 - r1;
        const double h2 = size(s.length, o2) / 2 - r2;
        for (std::int64_t j = 0; j < s.m; ++j) {
          for (std::int64_t k = 0; k < s.t; ++k) {
            for (int a = -1; a <= 1; ++a) {
              for (int c = -1; c <= 1; ++c) {
                const double ax = at(s.centre, i, o1, j, k, 0) + a * h1 * at(s.heading, i, o1, j, k, 0);
                const double ay = at(s.centre, i, o1, j, k, 1) + a * h1 * at(s.heading, i, o1, j, k, 1);
                const double bx = at(s.centre, i, o2, j, k, 0) + c * h2 * at(s.heading, i, o2, j, k, 0);
                const double by = at(s.centre, i, o2, j, k, 1) + c * h2 * at(s.heading, i, o2, j, k, 1);
                const double depth = r1 + r2 - std::hypot(ax - bx, ay - by);
                if (depth > 0) out[static_cast<std::size_t>(i)] += depth * depth;
              }
            }
          }
        }
      }
    }
  }
  return out;
}

Scene random_scene(std::mt19937_64& rng, std::int64_t b, std::int64_t n, std::int64_t m,
                   std::int64_t t, double spread_m) {
  std::uniform_real_distribution<double> pos(-spread_m, spread_m);
  std::uniform_real_distribution<double> yaw(-std::numbers::pi, std::numbers::pi);
  std::uniform_real_distribution<double> length(0.5, 11.0);
  std::uniform_real_distribution<double> width(0.5, 2.6);
  Scene s{b, n, m, t, {}, {}, {}, {}, {}};
  for (std::int64_t e = 0; e < b * n * m * t; ++e) {
    const double h = yaw(rng);
    s.centre.insert(s.centre.end(), {static_cast<float>(pos(rng)), static_cast<float>(pos(rng))});
    s.heading.insert(s.heading.end(), {static_cast<float>(std::cos(h)), static_cast<float>(std::sin(h))});
  }
  for (std::int64_t e = 0; e < b * n; ++e) {
    s.length.push_back(static_cast<float>(length(rng)));
    s.width.push_back(static_cast<float>(width(rng)));
    s.valid.push_back(rng() % 5 != 0 ? 1 : 0);
  }
  return s;
}

TEST(FootprintOverlap, MatchesTheBruteForceOnRandomScenes) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const Scene s = random_scene(rng, 3, 5, 2, 3, 6.0);
    const auto got = overlap_of(s);
    const auto want = brute_force(s);
    for (std::int64_t i = 0; i < s.b; ++i) {
      EXPECT_NEAR(got[i].item<double>(), want[static_cast<std::size_t>(i)],
                  1e-4 * (1.0 + want[static_cast<std::size_t>(i)]))
          << "trial " << trial << " scene " << i;
    }
  }
}

// Two cars (4.8 x 1.85 m) side by side, centres 1 m apart, same heading: the three
// aligned disc pairs are 0.85 m deep, the four neighbouring ones 1.85 - sqrt(1.475^2 + 1).
TEST(FootprintOverlap, TwoCarsSideBySide) {
  Scene s{1, 2, 1, 1, {0, 0, 0, 1}, {1, 0, 1, 0}, {4.8F, 4.8F}, {1.85F, 1.85F}, {1, 1}};
  const double side = 1.85 - std::hypot(1.475, 1.0);
  EXPECT_NEAR(overlap_of(s).item<double>(), 3 * 0.85 * 0.85 + 4 * side * side, 1e-5);
  // Apart by more than a width: nothing; one of them invalid: nothing.
  s.centre = {0, 0, 0, 1.9F};
  EXPECT_EQ(overlap_of(s).item<double>(), 0.0);
  s.centre = {0, 0, 0, 1};
  s.valid = {1, 0};
  EXPECT_EQ(overlap_of(s).item<double>(), 0.0);
}

// The discs lie inside the boxes: wherever the term is positive for a single pair, the
// oriented boxes intersect (geometry::bev_intersection_area, the TOR's test).
TEST(FootprintOverlap, APositiveTermMeansTheBoxesIntersect) {
  std::mt19937_64 rng(11);
  int positive = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    Scene s = random_scene(rng, 1, 2, 1, 1, 4.0);
    s.valid = {1, 1};
    if (overlap_of(s).item<double>() <= 0.0) continue;
    ++positive;
    const auto box = [&](int o) {
      msg::Box3 b;
      b.x_m = s.centre[static_cast<std::size_t>(2 * o)];
      b.y_m = s.centre[static_cast<std::size_t>(2 * o + 1)];
      b.length_m = s.length[static_cast<std::size_t>(o)];
      b.width_m = s.width[static_cast<std::size_t>(o)];
      b.height_m = 1.5;
      b.yaw_rad = std::atan2(s.heading[static_cast<std::size_t>(2 * o + 1)],
                             s.heading[static_cast<std::size_t>(2 * o)]);
      return b;
    };
    EXPECT_GT(geometry::bev_intersection_area(box(0), box(1)), 0.0) << "trial " << trial;
  }
  EXPECT_GT(positive, 100);
}

TEST(FootprintOverlap, HasFiniteGradientsWhereDiscCentresCoincide) {
  Scene s{1, 2, 1, 1, {0, 0, 0, 0}, {1, 0, 1, 0}, {4.8F, 4.8F}, {1.85F, 1.85F}, {1, 1}};
  auto centre = as_tensor(s.centre, {1, 2, 1, 1, 2}).requires_grad_(true);
  const auto loss = footprint_overlap(centre, as_tensor(s.heading, {1, 2, 1, 1, 2}),
                                      as_tensor(s.length, {1, 2}), as_tensor(s.width, {1, 2}),
                                      torch::ones({1, 2}, torch::kBool))
                        .sum();
  loss.backward();
  EXPECT_GT(loss.item<double>(), 0.0);
  EXPECT_TRUE(torch::isfinite(centre.grad()).all().item<bool>());
  // Moving one car sideways lowers the overlap: the gradient pushes them apart.
  s.centre = {0, 0, 0, 0.5F};
  auto apart = as_tensor(s.centre, {1, 2, 1, 1, 2}).requires_grad_(true);
  footprint_overlap(apart, as_tensor(s.heading, {1, 2, 1, 1, 2}), as_tensor(s.length, {1, 2}),
                    as_tensor(s.width, {1, 2}), torch::ones({1, 2}, torch::kBool))
      .sum()
      .backward();
  EXPECT_GT(apart.grad()[0][0][0][0][1].item<double>(), 0.0);   // car 0 (below) moves down
  EXPECT_LT(apart.grad()[0][1][0][0][1].item<double>(), 0.0);   // car 1 moves up
}

// The heading of predicted motion: the direction from the previous mean where the step
// is long enough, else held (the agent frame's x axis before the first step).
TEST(MotionHeading, FollowsTheMeansAndHoldsWhereTheyStand) {
  // One object, one mode, 4 steps: stand, go +y, stand, go -x.
  const auto mu = torch::tensor({0.1F, 0.0F, 0.1F, 2.0F, 0.2F, 2.1F, -3.0F, 2.1F}).reshape({1, 1, 1, 4, 2});
  const auto h = motion_heading(mu, 0.25).reshape({4, 2});
  const std::vector<std::array<float, 2>> want = {{1, 0}, {0, 1}, {0, 1}, {-1, 0}};
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(h[k][0].item<double>(), want[static_cast<std::size_t>(k)][0], 1e-6) << k;
    EXPECT_NEAR(h[k][1].item<double>(), want[static_cast<std::size_t>(k)][1], 1e-6) << k;
  }
}

// The ego-frame transform, hand-computed: car A stands at the ego's origin heading +x; car
// B starts at (0, -10) heading +y and drives 9 m forward in its own frame, to (0, -1),
// across A's middle. Rotated the wrong way B would end at (0, -19), touching nothing.
TEST(MeanFootprintOverlap, TurnsEachObjectsFutureIntoTheEgoFrame) {
  auto history = torch::zeros({1, 2, 5, 13});
  history.index_put_({0, torch::indexing::Slice(), 4, 8}, 4.8F / 5.0F);
  history.index_put_({0, torch::indexing::Slice(), 4, 9}, 1.85F / 5.0F);
  const auto scene = torch::tensor({0.0F, 0.0F, 1.0F, 0.0F, 0.0F, -10.0F / 50.0F, 0.0F, 1.0F})
                         .reshape({1, 2, 4});
  const auto mu = torch::tensor({0.0F, 0.0F, 9.0F, 0.0F}).reshape({1, 2, 1, 1, 2});
  const auto valid = torch::ones({1, 2}, torch::kBool);
  // A's discs at x = -1.475, 0, 1.475 (y = 0); B's at y = -2.475, -1, 0.475 (x = 0).
  const auto depth = [](double dx, double dy) { return std::max(0.0, 1.85 - std::hypot(dx, dy)); };
  double want = 0.0;
  for (const double ax : {-1.475, 0.0, 1.475}) {
    for (const double by : {-2.475, -1.0, 0.475}) want += std::pow(depth(ax, by), 2);
  }
  EXPECT_NEAR(mean_footprint_overlap(history, scene, mu, valid).item<double>(), want, 1e-4);
  EXPECT_GT(want, 2.5);
}

// The training term on real scenes, through the agent-frame -> ego-frame transform the
// trainer uses: the ground-truth futures of the smoke world never overlap (0), while the
// same futures with every object moved to the ego's origin do.
TEST(MeanFootprintOverlap, GroundTruthFuturesCostNothingAndPiledUpObjectsDo) {
  const auto worlds = suite_worlds(std::string(COOPERRISK_MODEL_SUITE_DIR) + "/smoke_train.yaml");
  const Dataset d = build_dataset(worlds, 8.0, {});
  int scenes_with_pairs = 0;
  for (std::int64_t s = 0; s < d.scenes(); ++s) {
    const auto begin = d.scene_begin[static_cast<std::size_t>(s)];
    const auto n = d.scene_begin[static_cast<std::size_t>(s) + 1] - begin;
    if (n < 2) continue;
    ++scenes_with_pairs;
    const auto rows = [&](const std::vector<float>& v, std::int64_t width) {
      return torch::tensor(std::vector<float>(v.begin() + begin * width, v.begin() + (begin + n) * width));
    };
    const auto history = rows(d.history, 5 * 13).reshape({1, n, 5, 13});
    auto scene = rows(d.scene, 4).reshape({1, n, 4});
    const auto mu = rows(d.future, 12).reshape({1, n, 1, 6, 2});
    const auto valid = torch::ones({1, n}, torch::kBool);
    EXPECT_LT(mean_footprint_overlap(history, scene, mu, valid).item<double>(), 1e-6) << "scene " << s;
    scene.select(-1, 0).zero_();
    scene.select(-1, 1).zero_();
    EXPECT_GT(mean_footprint_overlap(history, scene, mu, valid).item<double>(), 0.0) << "scene " << s;
  }
  EXPECT_GT(scenes_with_pairs, 3);
}

}  // namespace
}  // namespace cooperrisk::train
