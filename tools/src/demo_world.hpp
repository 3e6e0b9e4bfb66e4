#pragma once
// The world stage of `cooperrisk demo`: the embedded default scenario, run by the world
// node on the in-process bus; a top-view picture and a JSON summary.
#include <nlohmann/json.hpp>
#include <string>

namespace cooperrisk::tools {

/// Runs `sim_seconds` of the default scenario; writes world.svg and returns the summary
/// (throws std::runtime_error if the scenario cannot be built).
[[nodiscard]] nlohmann::json run_demo_world(const std::string& output_dir, double sim_seconds);

/// The embedded default scenario (deploy/scenarios/crossroad_signal.yaml at build time).
[[nodiscard]] const char* default_scenario_yaml();

}  // namespace cooperrisk::tools
