#pragma once
// Message helpers of the simulator libraries' config checks (internal to sim/).
#include <cmath>
#include <sstream>
#include <string>

namespace cooperrisk::sim::detail {

/// Everything with an operator<< written into one string.
template <typename... Parts>
std::string concat(const Parts&... parts) {
  std::ostringstream os;
  (os << ... << parts);
  return os.str();
}

/// Empty if `value` is finite and in [lo, hi]; else "<section>.<key>: must be in
/// [lo, hi] (got value)".
inline std::string check_range(const char* section, const char* key, double value, double lo, double hi) {
  if (std::isfinite(value) && value >= lo && value <= hi) return {};
  return concat(section, ".", key, ": must be in [", lo, ", ", hi, "] (got ", value, ")");
}

}  // namespace cooperrisk::sim::detail
