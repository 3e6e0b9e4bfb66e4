#pragma once
// A parsed YAML document behind an opaque handle, so that yaml-cpp stays out of the
// headers of every component that has a config struct.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "cooperrisk/core/config_error.hpp"

namespace cooperrisk::config {

namespace detail {
struct NodeData;  // yaml-cpp side, in src/config_internal.hpp
struct NodeAccess;
}  // namespace detail

/// One value of a parsed YAML document (a mapping, list, scalar or null), together
/// with what error messages need: the source name, the dotted key path from the root
/// and the position in the text. Cheap to copy (shares the document); immutable;
/// safe to read from several threads.
class Node {
 public:
  /// The name given to parse_string(), or the path given to parse_file().
  [[nodiscard]] const std::string& source_name() const;
  /// Dotted path from the document root: "" for the root, "link.latency_mean_s",
  /// "processes[2].role".
  [[nodiscard]] const std::string& key_path() const;
  /// "source:line:column" (1-based) of this value, or just "source" when the text
  /// has no position for it (an empty document).
  [[nodiscard]] std::string location() const;
  [[nodiscard]] bool is_null() const;
  [[nodiscard]] bool is_mapping() const;
  /// The value stored under `key` in this mapping; nullopt when the key is absent or
  /// this node is null (an empty document, `section:` with nothing under it).
  /// Throws ConfigError when this node is a list or a scalar. Lets the app layer
  /// pick one section of a larger file and load it with config::load_into().
  [[nodiscard]] std::optional<Node> child(std::string_view key) const;

 private:
  friend struct detail::NodeAccess;
  explicit Node(std::shared_ptr<const detail::NodeData> impl) : impl_(std::move(impl)) {}
  std::shared_ptr<const detail::NodeData> impl_;
};

/// Reads and parses a YAML file. Throws ConfigError naming the file and the system
/// error ("No such file or directory") when it cannot be read, or the line:column
/// of a YAML syntax error. An empty file gives a null root (= all defaults).
[[nodiscard]] Node parse_file(const std::filesystem::path& file);

/// Parses YAML text; `source_name` is used in error messages in place of a file
/// name (e.g. "<command line>", "deployment.yaml#fusion"). Throws ConfigError on a
/// syntax error or on more than one YAML document in the text.
[[nodiscard]] Node parse_string(std::string_view yaml, std::string_view source_name);

}  // namespace cooperrisk::config
