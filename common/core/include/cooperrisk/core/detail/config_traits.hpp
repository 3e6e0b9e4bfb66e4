#pragma once
// Compile-time classification of config field types, shared by the reader, the
// writer and describe(). Not part of the public API except the two concepts.

#include <array>
#include <concepts>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

namespace cooperrisk::config {

namespace detail {
/// A visitor that does nothing; only used to detect visit_config().
struct VisitorProbe {
  template <class F>
  void operator()(std::string_view /*key*/, F& /*field*/, std::string_view /*help*/) {}
  template <class F>
  void required(std::string_view /*key*/, F& /*field*/, std::string_view /*help*/) {}
};
}  // namespace detail

/// A struct with a `template <class V> void visit_config(V& v)` member (see config.hpp).
template <class T>
concept ConfigStruct = std::is_class_v<T> && requires(T& t, detail::VisitorProbe& probe) {
  t.visit_config(probe);
};

/// An enum with an `enum_names(E)` function found by argument-dependent lookup.
template <class E>
concept NamedEnum = std::is_enum_v<E> && requires(E e) {
  { enum_names(e)[0].first } -> std::convertible_to<E>;
  { enum_names(e)[0].second } -> std::convertible_to<std::string_view>;
};

namespace detail {

template <class>
inline constexpr bool kDependentFalse = false;

template <class T>
inline constexpr bool kIsVector = false;
template <class T, class A>
inline constexpr bool kIsVector<std::vector<T, A>> = true;

template <class T>
inline constexpr bool kIsOptional = false;
template <class T>
inline constexpr bool kIsOptional<std::optional<T>> = true;

/// std::vector / std::optional of config structs (written as block YAML). Concepts,
/// so that value_type is only looked at when F is a vector or an optional.
template <class F>
concept VectorOfStructs = kIsVector<F> && ConfigStruct<typename F::value_type>;
template <class F>
concept OptionalStruct = kIsOptional<F> && ConfigStruct<typename F::value_type>;

/// Integer fields; plain `char` (a character or a number?) and bool are excluded.
template <class T>
concept Integer = std::integral<T> && !std::same_as<T, bool> && !std::same_as<T, char> &&
                  !std::same_as<T, wchar_t> && !std::same_as<T, char8_t> &&
                  !std::same_as<T, char16_t> && !std::same_as<T, char32_t>;

/// The names of a NamedEnum, in the order of its enum_names() table.
template <NamedEnum E>
auto enum_name_list() {
  const auto table = enum_names(E{});
  std::array<std::string_view, std::tuple_size_v<std::remove_cvref_t<decltype(table)>>> names{};
  for (std::size_t i = 0; i < names.size(); ++i) {
    names[i] = table[i].second;
  }
  return names;
}

/// Human-readable type of a field, for messages and describe(): "uint32", "double",
/// "list of string", "enum (fast, slow)", "mapping".
template <class F>
std::string type_label() {
  if constexpr (std::is_same_v<F, bool>) {
    return "bool";
  } else if constexpr (Integer<F>) {
    return (std::is_signed_v<F> ? "int" : "uint") + std::to_string(8 * sizeof(F));
  } else if constexpr (std::is_same_v<F, float> || std::is_same_v<F, double>) {
    return std::is_same_v<F, float> ? "float" : "double";
  } else if constexpr (std::is_same_v<F, std::string>) {
    return "string";
  } else if constexpr (NamedEnum<F>) {
    std::string label = "enum (";
    for (const auto name : enum_name_list<F>()) {
      if (label.back() != '(') {
        label += ", ";
      }
      label += name;
    }
    return label + ")";
  } else if constexpr (kIsOptional<F>) {
    return type_label<typename F::value_type>() + " or null";
  } else if constexpr (kIsVector<F>) {
    if constexpr (ConfigStruct<typename F::value_type>) {
      return "list of mappings";
    }
    return "list of " + type_label<typename F::value_type>();
  } else if constexpr (ConfigStruct<F>) {
    return "mapping";
  } else if constexpr (std::is_enum_v<F>) {
    static_assert(kDependentFalse<F>,
                  "enum config field without enum_names(): see cooperrisk/core/config.hpp");
  } else {
    static_assert(kDependentFalse<F>,
                  "unsupported config field type: see cooperrisk/core/config.hpp");
  }
}

}  // namespace detail
}  // namespace cooperrisk::config
