#pragma once
// The one exception type of the configuration layer.

#include <stdexcept>
#include <string>

namespace cooperrisk::config {

/// Bad configuration found at start-up: an unreadable file, a YAML syntax error, an
/// unknown or missing key, a value of the wrong type or out of range. what() is one
/// line naming the source (file name), the dotted key path, the line:column when
/// known and what was expected, e.g.
///   key 'link.latency_mean_s': expected a number (double), got 'abc' (node.yaml:3:19)
/// Thrown only while loading; main() catches it, prints what() and exits non-zero.
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace cooperrisk::config
