#pragma once
// Conversions into the detector's PointCloud from the two sources the project has: the
// LiDAR simulator (sim::LidarScan) and the OPV2V/V2XPnP reader (io::Opv2vPointCloud).
// Both are already in the sensor frame, so these copy x, y, z and intensity (ring,
// column and hit labels of simulated points are dropped). Target
// cooperrisk_perception_adapters, apart from the detector so that it depends on neither.
// Threading: pure functions.

#include "cooperrisk/agents/point_cloud.hpp"

namespace cooperrisk::sim {
struct LidarScan;
}  // namespace cooperrisk::sim

namespace cooperrisk::io {
struct Opv2vPointCloud;
}  // namespace cooperrisk::io

namespace cooperrisk::agents {

/// The simulated scan's points, in firing order.
[[nodiscard]] PointCloud to_point_cloud(const sim::LidarScan& scan);

/// The dataset cloud's points, in file order (its NaN rows were already dropped and
/// counted by the reader). Load it with the right-handed convention (the reader's
/// default) so that y is left.
[[nodiscard]] PointCloud to_point_cloud(const io::Opv2vPointCloud& cloud);

}  // namespace cooperrisk::agents
