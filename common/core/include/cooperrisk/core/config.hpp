#pragma once
// Configuration structs loaded from YAML, and the reference YAML written from them.
//
// The protocol. Each component has one config struct; its member initializers are
// the only defaults, and a visit_config() member lists its keys:
//
//   struct LinkConfig {
//     double latency_mean_s = 0.05;
//     std::string agent_id;                  // required: no sensible default
//     std::vector<std::string> peers;
//     std::optional<double> drop_after_s;    // null/absent = never
//     Mode mode = Mode::kFast;               // enum, a string in YAML
//     RadioConfig radio;                     // nested struct with its own visit_config
//     std::vector<ProcessConfig> processes;  // list of mappings
//     template <class V> void visit_config(V& v) {
//       v("latency_mean_s", latency_mean_s, "mean one-way latency");
//       v.required("agent_id", agent_id, "id of this agent");
//       ...
//     }
//   };
//
// v(key, field, help) is an optional key (absent = keep the field's value);
// v.required(key, field, help) must be present in the YAML. Keys are string
// literals; help is one line (or several, separated by '\n') shown as a comment by
// to_yaml() and in describe(). Visitors only read the field through `field` or
// assign to it, so visit_config must do nothing else.
//
// Field types: bool; every integer type but plain char (range-checked: -1 or 1e12
// into uint32 is an error naming [0, 4294967295]; integers in float syntax such as
// 4e6 are accepted when exact); float and double (.nan and .inf are rejected);
// std::string; enums with enum_names() (below); std::optional<T> (YAML null =
// empty); std::vector<T> of any of these or of config structs (a YAML list; it
// replaces the whole vector); nested config structs (a mapping; null or absent =
// keep the defaults).
//
// Enum customization point: next to the enum, in its namespace (or as a friend in
// the enclosing class), a function found by argument-dependent lookup:
//
//   enum class Mode { kFast, kExact };
//   constexpr auto enum_names(Mode) {
//     return std::array{std::pair{Mode::kFast, std::string_view("fast")},
//                       std::pair{Mode::kExact, std::string_view("exact")}};
//   }
//
// The YAML value must be one of the names, exactly; the error lists them all.
//
// YAML strictness: an unknown key in any mapping, a duplicate key, a quoted "5"
// or "true" where a number or bool is expected, and a file with several YAML
// documents are all errors. Bools are true/false (also yes/no, on/off).
//
// Errors: every function here throws ConfigError (config_error.hpp) at the first
// problem, naming the source, the dotted key path ("processes[2].role"), the
// line:column and what was expected; unknown keys come with the closest known key.
// Only the app layer (main, tools) should include this header.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "cooperrisk/core/config_error.hpp"
#include "cooperrisk/core/config_node.hpp"
#include "cooperrisk/core/detail/config_reader.hpp"
#include "cooperrisk/core/detail/config_traits.hpp"
#include "cooperrisk/core/detail/config_writer.hpp"

namespace cooperrisk::config {

struct LoadOptions {
  /// Fail when a key marked required is absent. Turn off when the struct already
  /// holds those values (set from the command line, or by an earlier file) and the
  /// caller checks them itself. Items of a YAML list are new structs, so their
  /// required keys are checked regardless.
  bool check_required = true;
};

/// Applies a YAML mapping over `out`: keys present in `root` overwrite fields, keys
/// absent keep the current value (so: defaults, then a base file, then an override
/// file, then the command line). A null root (empty file) changes nothing.
template <ConfigStruct T>
void load_into(T& out, const Node& root, const LoadOptions& options = {}) {
  detail::read_struct(root, out, options.check_required);
}

/// load_into() from a file.
template <ConfigStruct T>
void load_file_into(T& out, const std::filesystem::path& file, const LoadOptions& options = {}) {
  load_into(out, parse_file(file), options);
}

/// load_into() from YAML text; `source_name` stands for the file name in messages.
template <ConfigStruct T>
void load_string_into(T& out, std::string_view yaml, std::string_view source_name,
                      const LoadOptions& options = {}) {
  load_into(out, parse_string(yaml, source_name), options);
}

/// The struct's defaults overlaid with the file; what main() calls.
template <ConfigStruct T>
[[nodiscard]] T load_file(const std::filesystem::path& file) {
  T out{};
  load_file_into(out, file);
  return out;
}

/// The struct's defaults overlaid with YAML text.
template <ConfigStruct T>
[[nodiscard]] T load_string(std::string_view yaml, std::string_view source_name) {
  T out{};
  load_string_into(out, yaml, source_name);
  return out;
}

struct WriteOptions {
  /// Each key preceded by its help text as a `#` comment ("[required] ..." for
  /// required keys). Off for a compact dump, e.g. the effective config in a log.
  bool comments = true;
};

/// Every key of `value` as block YAML, nested structs indented, scalar lists in
/// flow style ([a, b]). load_string<T>(to_yaml(x), ...) == x for every x without
/// NaN/infinity. to_yaml(T{}) is the reference config (`--print-default-config`);
/// required keys appear with their default-constructed value.
template <ConfigStruct T>
[[nodiscard]] std::string to_yaml(const T& value, const WriteOptions& options = {}) {
  std::string out = detail::write_block(value, 0, options.comments);
  return out.empty() ? std::string("{}\n") : out;
}

/// A markdown table of every key of T (nested as `link.latency_s`, list items as
/// `processes[].role`) with its type, default (from T{}) and help text; for READMEs.
template <ConfigStruct T>
[[nodiscard]] std::string describe() {
  std::vector<detail::DescribeRow> rows;
  T defaults{};
  detail::Describer describer(rows, "");
  defaults.visit_config(describer);
  return detail::render_markdown(rows);
}

}  // namespace cooperrisk::config
