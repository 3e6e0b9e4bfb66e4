#include "footprint_overlap.hpp"

#include "cooperrisk/prediction/learned_features.hpp"

namespace cooperrisk::train {

torch::Tensor footprint_overlap(const torch::Tensor& centre, const torch::Tensor& heading,
                                const torch::Tensor& length, const torch::Tensor& width,
                                const torch::Tensor& valid) {
  const auto b = centre.size(0);
  const auto n = centre.size(1);
  const auto m = centre.size(2);
  const auto t = centre.size(3);
  constexpr int kDiscs = 3;
  const auto radius = (torch::minimum(length, width) * 0.5).clamp_min(0.0);  // B N
  const auto half_span = (length * 0.5 - radius).clamp_min(0.0);        // B N
  const auto offsets = torch::tensor({-1.0F, 0.0F, 1.0F}, centre.options());  // 3
  // Disc centres: B N M T 3 2.
  const auto span = half_span.view({b, n, 1, 1, 1, 1}) * offsets.view({1, 1, 1, 1, kDiscs, 1});
  const auto discs = centre.unsqueeze(4) + span * heading.unsqueeze(4);
  // One row of discs per (scene, mode, step): B M T (N*3) 2.
  const auto p = discs.permute({0, 2, 3, 1, 4, 5}).reshape({b, m, t, n * kDiscs, 2});
  const auto r = radius.unsqueeze(-1).expand({b, n, kDiscs}).reshape({b, 1, 1, n * kDiscs});
  const auto diff = p.unsqueeze(-2) - p.unsqueeze(-3);                  // B M T D D 2
  // The small constant keeps the gradient finite where two disc centres coincide.
  const auto dist = (diff.square().sum(-1) + 1e-9).sqrt();              // B M T D D
  const auto depth = (r.unsqueeze(-1) + r.unsqueeze(-2) - dist).clamp_min(0.0);
  // Pairs of discs of two different valid objects.
  const auto owner = torch::arange(n, centre.options().dtype(torch::kInt64))
                         .repeat_interleave(kDiscs);                     // D
  const auto other = owner.unsqueeze(0) != owner.unsqueeze(1);           // D D
  const auto v = valid.unsqueeze(-1).expand({b, n, kDiscs}).reshape({b, n * kDiscs});
  const auto both = v.unsqueeze(-1) & v.unsqueeze(-2);                   // B D D
  const auto mask = (both & other.unsqueeze(0)).to(centre.scalar_type()).view(
      {b, 1, 1, n * kDiscs, n * kDiscs});
  // Every unordered pair appears twice.
  return (depth.square() * mask).sum({1, 2, 3, 4}) * 0.5;
}

torch::Tensor motion_heading(const torch::Tensor& mu, double min_step_m) {
  torch::NoGradGuard no_grad;
  const auto steps = mu.size(-2);
  auto previous = torch::zeros_like(mu.select(-2, 0));
  auto heading = torch::zeros_like(previous);
  heading.select(-1, 0).fill_(1.0);
  std::vector<torch::Tensor> out;
  out.reserve(static_cast<std::size_t>(steps));
  for (std::int64_t k = 0; k < steps; ++k) {
    const auto here = mu.select(-2, k);
    const auto d = here - previous;
    const auto travel = d.norm(2, -1, true);
    heading = torch::where(travel > min_step_m, d / travel.clamp_min(1e-12), heading);
    out.push_back(heading);
    previous = here;
  }
  return torch::stack(out, -2);
}

torch::Tensor mean_footprint_overlap(const torch::Tensor& history, const torch::Tensor& scene,
                                     const torch::Tensor& mu, const torch::Tensor& valid) {
  using namespace prediction::learned;
  const auto b = mu.size(0);
  const auto n = mu.size(1);
  const auto at = [&](int k) { return scene.select(-1, k).view({b, n, 1, 1}); };
  const auto c = at(2);
  const auto s = at(3);
  const auto rotate = [&](const torch::Tensor& v) {
    const auto vx = v.select(-1, 0);
    const auto vy = v.select(-1, 1);
    return torch::stack({c * vx - s * vy, s * vx + c * vy}, -1);
  };
  const auto origin = torch::stack({at(0), at(1)}, -1) * kScenePositionScale;
  const auto centre = rotate(mu) + origin;
  const auto heading = rotate(motion_heading(mu, kMinTravelForHeadingM));
  const auto now = history.select(2, kHistorySteps - 1);  // B N kStepFeatures
  return footprint_overlap(centre, heading, now.select(-1, 8) * kSizeScale,
                           now.select(-1, 9) * kSizeScale, valid);
}

}  // namespace cooperrisk::train
