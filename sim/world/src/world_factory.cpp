// make_world: the world source a scenario names.
#include "cooperrisk/sim/scenario.hpp"

namespace cooperrisk::sim {

std::unique_ptr<WorldSource> make_world(const ScenarioConfig& config,
                                        const std::string& scenario_path, std::string* error) {
  (void)scenario_path;
  switch (config.world) {
    case WorldKind::kGenerated:
      return make_generated_world(config, error);
    default:
      if (error != nullptr) *error = "world: this build reads only world: generated";
      return nullptr;
  }
}

}  // namespace cooperrisk::sim
