#pragma once
// Nearest-rank percentiles, shared by `cooperrisk bench bus` and `cooperrisk launch`.
// Defined in deployment.cpp (library cooperrisk_deployment, linked by cooperrisk_tools).

#include <vector>

namespace cooperrisk::tools {

/// Nearest-rank percentile (q in [0, 1]) of `values`; 0 when empty.
[[nodiscard]] double percentile(std::vector<double> values, double q);

}  // namespace cooperrisk::tools
