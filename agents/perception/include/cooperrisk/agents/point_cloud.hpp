#pragma once
// The detector's input: a plain point cloud, so that neither the simulator's nor the
// dataset reader's types (nor PCL's) appear in the detector's interface.
// point_cloud_adapters.hpp converts sim::LidarScan and io::Opv2vPointCloud into it.

#include <vector>

namespace cooperrisk::agents {

/// One LiDAR return. Position in the frame its holder names (the detector takes the
/// SENSOR frame: x forward, y left, z up at the optical centre) [m]; intensity as the
/// source gives it (unused by the detector, carried along). Non-finite values are
/// allowed in input clouds: the detector skips and counts such points.
struct PointXYZI {
  float x = 0.0F;
  float y = 0.0F;
  float z = 0.0F;
  float intensity = 0.0F;
  bool operator==(const PointXYZI&) const = default;
};

using PointCloud = std::vector<PointXYZI>;

}  // namespace cooperrisk::agents
