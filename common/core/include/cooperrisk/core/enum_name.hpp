#pragma once
// The name of an enum value from its enum_names() table (the config protocol's
// customization point, config.hpp): the same spelling configs and command lines use.
#include <string_view>

namespace cooperrisk {

/// The name of `value`, or "?" for a value outside the table.
template <class E>
[[nodiscard]] constexpr std::string_view enum_name(E value) {
  for (const auto& [v, name] : enum_names(value)) {
    if (v == value) return name;
  }
  return "?";
}

}  // namespace cooperrisk
