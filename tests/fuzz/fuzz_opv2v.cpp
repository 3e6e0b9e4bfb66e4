// libFuzzer: an OPV2V / V2XPnP frame (its YAML) and a LiDAR point cloud, .bin or .pcd
// (common/io: our header check, then PCL). The first byte picks the reader; the rest is
// the file.
#include <cstddef>
#include <cstdint>

#include "cooperrisk/io/opv2v.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace cooperrisk;
  if (size == 0) return 0;
  if (data[0] % 3 == 0) {
    io::Opv2vFrameFiles files;
    files.stem = "000068";
    files.yaml_path = fuzz::write_input(data + 1, size - 1, "000068.yaml");
    io::Opv2vAgent agent;
    agent.id = 641;
    agent.frames = {files};
    io::Opv2vScenario scenario;
    scenario.name = "fuzz";
    scenario.agents = {agent};
    io::Opv2vLoadOptions options;
    options.load_point_cloud = false;
    auto frame = io::load_opv2v_frame(scenario, agent, files, options);
    if (frame.ok()) (void)io::objects_in_lidar_frame(*frame.value);
  } else {
    const char* name = data[0] % 3 == 1 ? "000068.bin" : "000068.pcd";
    (void)io::read_opv2v_point_cloud(fuzz::write_input(data + 1, size - 1, name), name);
  }
  return 0;
}
