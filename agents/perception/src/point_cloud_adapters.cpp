#include "cooperrisk/agents/point_cloud_adapters.hpp"

#include "cooperrisk/io/opv2v.hpp"
#include "cooperrisk/sim/lidar.hpp"

namespace cooperrisk::agents {

PointCloud to_point_cloud(const sim::LidarScan& scan) {
  PointCloud out;
  out.reserve(scan.points.size());
  for (const sim::LidarPoint& p : scan.points) out.push_back({p.x_m, p.y_m, p.z_m, p.intensity});
  return out;
}

PointCloud to_point_cloud(const io::Opv2vPointCloud& cloud) {
  PointCloud out;
  out.reserve(cloud.points.size());
  for (const io::LidarPoint& p : cloud.points) out.push_back({p.x, p.y, p.z, p.intensity});
  return out;
}

}  // namespace cooperrisk::agents
