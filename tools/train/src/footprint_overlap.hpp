#pragma once
// The scene-consistency term of the joint model's training loss (cooperrisk-train
// --overlap-loss-weight; docs/models.md): how much the predicted footprints of different
// objects overlap within one joint mode at the same future step.
//
// Each object's footprint at a step is covered by up to three discs that lie inside its
// box: radius r = min(length, width)/2, centres on the box's length axis (its heading)
// at -h, 0, +h with h = length/2 - r. For two distinct valid objects of a scene, a mode and a
// step, every pair of their discs (a, b) adds relu(r_a + r_b - |c_a - c_b|)^2 [m^2].
// Because the discs are inside the boxes, a positive term means the boxes overlap, and
// futures without overlaps (the ground truth) cost exactly 0.
//
// Threading: pure functions.
#include <torch/torch.h>

namespace cooperrisk::train {

/// centre, heading: B x N x M x T x 2 (ego frame [m]; heading as a unit vector);
/// length, width: B x N [m]; valid: B x N (bool). Returns B: the sum over each scene's
/// unordered object pairs, modes, steps and disc pairs. Differentiable in `centre`.
[[nodiscard]] torch::Tensor footprint_overlap(const torch::Tensor& centre,
                                              const torch::Tensor& heading,
                                              const torch::Tensor& length,
                                              const torch::Tensor& width,
                                              const torch::Tensor& valid);

/// The heading of predicted motion, B x N x M x T x 2 unit vectors from means `mu`
/// (B x N x M x T x 2, agent frame, relative to the object's current position): the
/// direction from the previous step's mean (the current position before step 0) where the
/// object moved more than `min_step_m`, else the previous step's heading (the agent
/// frame's x axis before step 0). The same rule as learned::to_ego_mode. Not
/// differentiable (detached).
[[nodiscard]] torch::Tensor motion_heading(const torch::Tensor& mu, double min_step_m);

/// footprint_overlap of predicted means `mu` (B x N x M x T x 2, each object's agent frame,
/// learned_features.hpp) of a batch of scenes: the means and their motion headings
/// (motion_heading, kMinTravelForHeadingM) turned into the ego frame by the scene features
/// (B x N x kSceneFeatures), the sizes taken from the current history step (B x N x
/// kHistorySteps x kStepFeatures). `valid`: B x N (bool).
[[nodiscard]] torch::Tensor mean_footprint_overlap(const torch::Tensor& history,
                                                   const torch::Tensor& scene,
                                                   const torch::Tensor& mu,
                                                   const torch::Tensor& valid);

}  // namespace cooperrisk::train
