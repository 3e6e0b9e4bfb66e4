#pragma once
// Shared by the config_*.cpp files only: the yaml-cpp side of config::Node and the
// message helpers, so every error reads the same way:
//   <subject>: <what> (<source>:<line>:<column>)[; <hint>]

#include <yaml-cpp/yaml.h>

#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "cooperrisk/core/config_node.hpp"

namespace cooperrisk::config::detail {

struct NodeData {
  YAML::Node yaml;
  std::shared_ptr<const std::string> source;
  std::string path;
  /// Position of the value; the key's for null values (yaml-cpp places an empty
  /// value at the start of the next line).
  YAML::Mark mark = YAML::Mark::null_mark();
  /// Position of this value's key; null for the root and for list items.
  YAML::Mark key_mark = YAML::Mark::null_mark();
};

struct NodeAccess {
  static const NodeData& impl(const Node& node) { return *node.impl_; }
  static Node make(NodeData data) {
    return Node(std::make_shared<const NodeData>(std::move(data)));
  }
};

/// "source:line:column" (1-based), or "source" for a null mark.
std::string location(const std::string& source, const YAML::Mark& mark);
/// "top level" or "key 'link.latency_s'".
std::string subject(const NodeData& node);
/// How a value is shown after "got": 'abc', the quoted string "5", null, a list, a mapping.
std::string describe_value(const YAML::Node& value);
/// Throws ConfigError("<subject>: <what> (<location>)[; <hint>]").
[[noreturn]] void fail_at(const NodeData& node, std::string_view what, std::string_view hint = {});
/// The candidate closest to `word` by edit distance (ignoring case), or "" when
/// none is close enough to be a likely typo.
std::string closest(std::string_view word, std::span<const std::string_view> candidates);
/// "a, b, c".
std::string join(std::span<const std::string_view> words);

}  // namespace cooperrisk::config::detail
