#pragma once
// Applying a parsed YAML node to a config struct. The templates only walk the
// struct; every check and every error message is in src/config_*.cpp, behind the
// opaque Node, so yaml-cpp is not included here.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cooperrisk/core/config_node.hpp"
#include "cooperrisk/core/detail/config_traits.hpp"

namespace cooperrisk::config::detail {

// Structure checks; all throw ConfigError with source, key path and position.
void expect_mapping(const Node& node);  // null counts as an empty mapping
[[nodiscard]] std::size_t sequence_size(const Node& node);
[[nodiscard]] Node element(const Node& sequence, std::size_t index);
/// A null node standing for `key`, absent from `mapping`.
[[nodiscard]] Node absent(const Node& mapping, std::string_view key);
void check_keys(const Node& mapping, std::span<const std::string_view> known_keys);
[[noreturn]] void fail_missing(const Node& mapping, std::string_view key, std::string_view type,
                               std::string_view help);

// Scalar conversions; `type` is the label used in messages ("uint32").
[[nodiscard]] bool read_bool(const Node& node);
[[nodiscard]] std::int64_t read_signed(const Node& node, std::int64_t lo, std::int64_t hi,
                                       std::string_view type);
[[nodiscard]] std::uint64_t read_unsigned(const Node& node, std::uint64_t hi,
                                          std::string_view type);
[[nodiscard]] double read_double(const Node& node);
[[nodiscard]] float read_float(const Node& node);
[[nodiscard]] std::string read_string(const Node& node);
/// Index of the node's text in `names`.
[[nodiscard]] std::size_t read_enum(const Node& node, std::span<const std::string_view> names);

/// Collects the keys a struct visits (first pass, so an unknown key is reported
/// before the missing required key it was probably meant to be).
class KeyCollector {
 public:
  template <class F>
  void operator()(std::string_view key, F& /*field*/, std::string_view /*help*/) {
    add(key);
  }
  template <class F>
  void required(std::string_view key, F& /*field*/, std::string_view /*help*/) {
    add(key);
  }
  [[nodiscard]] std::span<const std::string_view> keys() const { return keys_; }

 private:
  void add(std::string_view key);  // std::logic_error on a key visited twice
  std::vector<std::string_view> keys_;
};

template <class F>
void read_value(const Node& node, F& out, bool check_required);

/// Reads the keys present in one mapping into the fields; absent keys keep their value.
class Reader {
 public:
  Reader(const Node& mapping, bool check_required)
      : mapping_(mapping), check_required_(check_required) {}
  template <class F>
  void operator()(std::string_view key, F& field, std::string_view /*help*/) {
    if (auto value = mapping_.child(key)) {
      read_value(*value, field, check_required_);
    } else if constexpr (ConfigStruct<F>) {
      // An absent section still has to satisfy the required keys inside it.
      if (check_required_) {
        read_value(absent(mapping_, key), field, true);
      }
    }
  }
  template <class F>
  void required(std::string_view key, F& field, std::string_view help) {
    if (auto value = mapping_.child(key)) {
      read_value(*value, field, check_required_);
    } else if (check_required_) {
      fail_missing(mapping_, key, type_label<F>(), help);
    }
  }

 private:
  const Node& mapping_;
  bool check_required_;
};

template <ConfigStruct S>
void read_struct(const Node& node, S& out, bool check_required) {
  expect_mapping(node);
  KeyCollector collector;
  out.visit_config(collector);
  check_keys(node, collector.keys());
  Reader reader(node, check_required);
  out.visit_config(reader);
}

template <class F>
void read_value(const Node& node, F& out, bool check_required) {
  if constexpr (std::is_same_v<F, bool>) {
    out = read_bool(node);
  } else if constexpr (Integer<F> && std::is_signed_v<F>) {
    out = static_cast<F>(read_signed(node, std::numeric_limits<F>::min(),
                                     std::numeric_limits<F>::max(), type_label<F>()));
  } else if constexpr (Integer<F>) {
    out = static_cast<F>(read_unsigned(node, std::numeric_limits<F>::max(), type_label<F>()));
  } else if constexpr (std::is_same_v<F, double>) {
    out = read_double(node);
  } else if constexpr (std::is_same_v<F, float>) {
    out = read_float(node);
  } else if constexpr (std::is_same_v<F, std::string>) {
    out = read_string(node);
  } else if constexpr (NamedEnum<F>) {
    const auto names = enum_name_list<F>();
    out = enum_names(F{})[read_enum(node, names)].first;
  } else if constexpr (kIsOptional<F>) {
    if (node.is_null()) {
      out.reset();
    } else if (out.has_value()) {
      read_value(node, *out, check_required);  // a mapping overlays the present value
    } else {
      typename F::value_type value{};
      read_value(node, value, true);
      out = std::move(value);
    }
  } else if constexpr (kIsVector<F>) {
    // A list replaces the whole vector; its elements are new, so their required
    // keys are always checked.
    const std::size_t size = sequence_size(node);
    F values;
    values.reserve(size);
    for (std::size_t i = 0; i < size; ++i) {
      typename F::value_type value{};
      read_value(element(node, i), value, true);
      values.push_back(std::move(value));
    }
    out = std::move(values);
  } else if constexpr (ConfigStruct<F>) {
    read_struct(node, out, check_required);
  } else {
    (void)type_label<F>();  // static_assert with the reason
  }
}

}  // namespace cooperrisk::config::detail
