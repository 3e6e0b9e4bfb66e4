// libFuzzer: the strict YAML config loader (common/core config.hpp) on the configs a
// user writes: scenarios, run configs, every role's config, DDS profiles, recorder
// configs. The first byte picks the type; the rest is the YAML. A bad file must throw
// config::ConfigError (naming the source, key and line), nothing else.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "cooperrisk/agents/agent_node.hpp"
#include "cooperrisk/bus/dds_config.hpp"
#include "cooperrisk/core/config.hpp"
#include "cooperrisk/eval/record_session.hpp"
#include "cooperrisk/eval/run_config.hpp"
#include "cooperrisk/fusion/fusion_node.hpp"
#include "cooperrisk/planner/planner_node.hpp"
#include "cooperrisk/risk/risk_node.hpp"
#include "cooperrisk/sim/scenario.hpp"
#include "cooperrisk/sim/world_process_config.hpp"

namespace {

template <class T>
void load(std::string_view yaml) {
  try {
    (void)cooperrisk::config::load_string<T>(yaml, "fuzz.yaml");
  } catch (const cooperrisk::config::ConfigError&) {
    // the documented outcome for a bad file; any other exception is a finding
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace cooperrisk;
  if (size == 0) return 0;
  const std::string_view yaml(reinterpret_cast<const char*>(data + 1), size - 1);
  switch (data[0] % 9) {
    case 0: load<sim::ScenarioConfig>(yaml); break;
    case 1: load<eval::RunConfig>(yaml); break;
    case 2: load<agents::AgentNodeConfig>(yaml); break;
    case 3: load<fusion::FusionNodeConfig>(yaml); break;
    case 4: load<risk::RiskNodeConfig>(yaml); break;
    case 5: load<planner::PlannerNodeConfig>(yaml); break;
    case 6: load<sim::WorldProcessConfig>(yaml); break;
    case 7: load<bus::DdsConfig>(yaml); break;
    default: load<eval::RecordConfig>(yaml); break;
  }
  return 0;
}
