#pragma once
// The perception-to-risk stage of `cooperrisk demo`: the embedded default scenario with
// its four agents (detector error model, 100 ms / 0.2 m / 0.2 deg link), two fusion
// servers side by side (v2x and single) and the risk service (map predictor) on the
// in-process bus in lock-step; AP@0.5 of both views, predictions and risk maps per ego,
// and a picture of cav1's fused tracks over the scene.
#include <nlohmann/json.hpp>
#include <string>

namespace cooperrisk::tools {

/// Runs `sim_seconds`; writes perception.svg and returns the summary (throws
/// std::runtime_error if the scenario cannot be built or lock-step breaks).
[[nodiscard]] nlohmann::json run_demo_perception(const std::string& output_dir, double sim_seconds);

}  // namespace cooperrisk::tools
