#pragma once
// The dense benchmark scene shared by the risk and planner benchmarks: 60 participants
// (cars, trucks, cyclists, pedestrians; fixed seed) anywhere on the default 282 x 160
// risk grid (x in [-68, 68], y in [-38, 38] m of the ego frame), 6 modes each fanning out
// over 3 s (6 steps at 0.5 s, headings 0.12 rad apart, growing position sigmas).
// The set's ego_pose is left at the origin; a benchmark sets it where it needs one.

#include <cmath>
#include <cstdint>
#include <random>

#include "cooperrisk/msg/prediction_set.hpp"

namespace cooperrisk::bench {

inline constexpr int kDenseParticipants = 60;
inline constexpr int kDenseModes = 6;

/// The scene's predictions, in the ego frame (ego_id "cav1", stamp 0).
inline msg::PredictionSet dense_scene() {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> x(-68.0, 68.0);
  std::uniform_real_distribution<double> y(-38.0, 38.0);
  std::uniform_real_distribution<double> heading(-3.14, 3.14);
  std::uniform_real_distribution<double> speed(0.0, 14.0);
  const msg::ObjectClass classes[] = {msg::ObjectClass::kCar, msg::ObjectClass::kCar,
                                      msg::ObjectClass::kTruck, msg::ObjectClass::kCyclist,
                                      msg::ObjectClass::kPedestrian};
  msg::PredictionSet set;
  set.ego_id = "cav1";
  for (int i = 0; i < kDenseParticipants; ++i) {
    msg::ObjectPrediction object;
    object.track_id = static_cast<std::uint32_t>(i);
    object.object_class = classes[i % 5];
    const double x0 = x(rng);
    const double y0 = y(rng);
    const double h0 = heading(rng);
    const double v = speed(rng);
    for (int j = 0; j < kDenseModes; ++j) {
      msg::PredictedMode mode;
      mode.weight = 1.0 / kDenseModes;
      const double h = h0 + 0.12 * (j - 2.5);
      for (int k = 1; k <= 6; ++k) {
        const double t = 0.5 * k;
        mode.steps.push_back({t, x0 + v * t * std::cos(h), y0 + v * t * std::sin(h), 0.3 + 0.35 * t,
                              0.25 + 0.2 * t, 0.2, h, v});
      }
      object.modes.push_back(mode);
    }
    set.objects.push_back(object);
  }
  return set;
}

}  // namespace cooperrisk::bench
