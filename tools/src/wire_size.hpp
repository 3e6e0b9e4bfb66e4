#pragma once
// Approximate serialized (XCDR1) size of a message, for reports: numbers at their
// size, strings and sequences with their 4-byte length; alignment padding ignored.

#include <array>
#include <cstddef>
#include <string>
#include <type_traits>
#include <vector>

#include "cooperrisk/msg/visit.hpp"

namespace cooperrisk::tools {

template <class T>
std::size_t wire_size(const T& value) {
  if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T>) {
    return std::is_enum_v<T> ? 4 : sizeof(T);
  } else if constexpr (std::is_same_v<T, std::string>) {
    return 4 + value.size() + 1;
  } else if constexpr (requires { value.size(); value.begin(); }) {
    std::size_t n = std::is_same_v<T, std::vector<typename T::value_type>> ? 4 : 0;
    for (const auto& e : value) n += wire_size(e);
    return n;
  } else {
    std::size_t n = 0;
    msg::visit_fields(value, [&n](const char*, const auto& field) { n += wire_size(field); });
    return n;
  }
}

}  // namespace cooperrisk::tools
