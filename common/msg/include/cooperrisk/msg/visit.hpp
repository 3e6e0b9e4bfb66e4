#pragma once
// Compile-time reflection over the message structs, generated from field_table.hpp:
// visit_fields(s, v) calls v("field_name", s.field_name) for every field, in order.

#include <concepts>
#include <type_traits>

#include "cooperrisk/msg/field_table.hpp"
#include "cooperrisk/msg/messages.hpp"

namespace cooperrisk::msg {

#define COOPERRISK_VISIT_ONE_FIELD(name) v(#name, s.name);
#define COOPERRISK_DEFINE_VISIT(Type, FIELDS)                        \
  template <class S, class V>                                        \
    requires std::same_as<std::remove_const_t<S>, Type>              \
  constexpr void visit_fields(S& s, V&& v) {                         \
    FIELDS(COOPERRISK_VISIT_ONE_FIELD)                               \
  }
COOPERRISK_FOR_EACH_STRUCT(COOPERRISK_DEFINE_VISIT)
#undef COOPERRISK_DEFINE_VISIT
#undef COOPERRISK_VISIT_ONE_FIELD

/// True for structs listed in the field table.
template <class T>
concept Reflected = requires(T& t) { visit_fields(t, [](const char*, auto&) {}); };

}  // namespace cooperrisk::msg
