#pragma once
// Input validation shared by every predictor: an object whose state cannot be predicted
// (a non-finite box, velocity or history value, a negative size) is skipped and reported
// in PredictionResult::error; the other objects are still predicted.

#include <optional>
#include <string>
#include <vector>

#include "cooperrisk/msg/fused_objects.hpp"

namespace cooperrisk::prediction {

/// The first bad field of `object`, e.g. "object 12: history[3].x_m = nan, expected a
/// finite number", or nullopt when every field a predictor reads is usable. Checks the
/// box (centre, yaw, sizes >= 0), velocity, acceleration, yaw rate, the covariance and
/// every history state (x, y, yaw, vx, vy).
[[nodiscard]] std::optional<std::string> check_object(const msg::TrackedObject& object);

/// Appends `problem` to `errors` ("; " between entries): PredictionResult::error holds
/// every skipped object.
void append_error(std::string& errors, const std::string& problem);

}  // namespace cooperrisk::prediction
