#pragma once
// The checks and the message format shared by the fusion library's validate()
// functions. Every check is written so that NaN fails it.

#include <cmath>
#include <sstream>
#include <string>
#include <string_view>

namespace cooperrisk::fusion::detail {

inline bool in_range(double x, double lo, double hi) { return x >= lo && x <= hi; }
inline bool positive_finite(double x) { return x > 0.0 && std::isfinite(x); }
inline bool non_negative_finite(double x) { return x >= 0.0 && std::isfinite(x); }

/// "<section>.<key> = <value>, expected <expected>".
inline std::string config_problem(std::string_view section, std::string_view key, double value,
                                  std::string_view expected) {
  std::ostringstream s;
  s << section << "." << key << " = " << value << ", expected " << expected;
  return s.str();
}

}  // namespace cooperrisk::fusion::detail
