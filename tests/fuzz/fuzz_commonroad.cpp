// libFuzzer: CommonRoad XML (common/io) and its lane graph. Any input must give a
// scenario or an error message, never a crash, leak or hang.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "cooperrisk/io/commonroad.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view xml(reinterpret_cast<const char*>(data), size);
  auto scenario = cooperrisk::io::read_commonroad_string(xml, "fuzz.xml");
  if (scenario.ok()) (void)cooperrisk::io::to_lane_graph(*scenario.value);
  return 0;
}
