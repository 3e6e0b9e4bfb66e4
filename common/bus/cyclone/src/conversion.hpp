#pragma once
// Plain C++ messages (common/msg) <-> the idlc-generated C structs (v2x_*), generated
// from the field table: every struct's conversion is the list of its fields, each
// converted by the overload for its type. A field missing on either side, or whose
// types differ (say int32 vs int64), fails to compile instead of converting lossily.
//
// To C (for a write) avoids copies: strings point at std::string::c_str(), sequences
// of numbers at the std::vector's data (_release = false, so nothing is freed);
// only sequences of structs need converted elements, which go to the ScratchArena.
// The C struct is therefore valid only while `in` and the arena are untouched, i.e.
// until dds_write() returns (it serializes the sample before returning).
//
// From C (after a loaned take) copies into owning C++ types.

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "cooperrisk.h"  // idlc output (C, with extern "C" guards)
#include "cooperrisk/msg/field_table.hpp"
#include "cooperrisk/msg/messages.hpp"
#include "scratch_arena.hpp"

namespace cooperrisk::bus::cyclone {

/// The C struct of a plain struct, and its topic descriptor.
template <class Plain>
struct CTypeOf;

#define COOPERRISK_CYCLONE_CTYPE(Type, FIELDS)                                         \
  template <>                                                                        \
  struct CTypeOf<msg::Type> {                                                        \
    using type = v2x_##Type;                                                         \
    static const dds_topic_descriptor_t* descriptor() { return &v2x_##Type##_desc; } \
  };
COOPERRISK_FOR_EACH_STRUCT(COOPERRISK_CYCLONE_CTYPE)
#undef COOPERRISK_CYCLONE_CTYPE

template <class Plain>
using CType = typename CTypeOf<Plain>::type;

/// An idlc sequence struct: {_maximum, _length, _buffer, _release}.
template <class S>
concept CSequence = requires(S s) {
  s._maximum;
  s._length;
  s._buffer;
  s._release;
};

// Struct conversions first (declared), so the element-wise templates below find them.
#define COOPERRISK_CYCLONE_DECLARE(Type, FIELDS)                               \
  inline void to_c(const msg::Type& in, v2x_##Type& out, ScratchArena& arena); \
  inline void from_c(const v2x_##Type& in, msg::Type& out);
COOPERRISK_FOR_EACH_STRUCT(COOPERRISK_CYCLONE_DECLARE)
#undef COOPERRISK_CYCLONE_DECLARE

// --- to C -------------------------------------------------------------------------

/// Numbers and bool: same type on both sides (deduction fails on any mismatch).
template <class T>
  requires std::is_arithmetic_v<T>
void to_c(const T& in, T& out, ScratchArena& /*arena*/) {
  out = in;
}

/// Scoped C++ enum -> C enum (same enumerator order, checked by the round-trip tests).
template <class E, class C>
  requires(std::is_enum_v<E> && std::is_enum_v<C>)
void to_c(const E& in, C& out, ScratchArena& /*arena*/) {
  out = static_cast<C>(in);
}

// The enum conversions are static_casts: the C and C++ enums must agree value for
// value. The last enumerators pin the counts; idl/cooperrisk.idl and the plain headers
// list them in the same order.
static_assert(v2x_AGENT_RSU == static_cast<int>(msg::AgentKind::kRsu));
static_assert(v2x_CLASS_MOTORCYCLE == static_cast<int>(msg::ObjectClass::kMotorcycle));
static_assert(v2x_CELLS_UINT16 == static_cast<int>(msg::CellEncoding::kUint16));
static_assert(v2x_PLAN_FAILED == static_cast<int>(msg::PlanStatus::kFailed));
static_assert(v2x_HEALTH_FAILED == static_cast<int>(msg::Health::kFailed));

/// Points at the string's own characters; idlc's char* is non-const but dds_write
/// only reads it.
inline void to_c(const std::string& in, char*& out, ScratchArena& /*arena*/) {
  out = const_cast<char*>(in.c_str());
}

template <class T, std::size_t N, class C>
void to_c(const std::array<T, N>& in, C (&out)[N], ScratchArena& arena) {
  for (std::size_t i = 0; i < N; ++i) to_c(in[i], out[i], arena);
}

template <class T, CSequence Seq>
void to_c(const std::vector<T>& in, Seq& out, ScratchArena& arena) {
  using CElement = std::remove_pointer_t<decltype(out._buffer)>;
  if (in.size() > std::numeric_limits<std::uint32_t>::max()) {
    throw std::length_error("sequence of " + std::to_string(in.size()) +
                            " elements exceeds the DDS limit of 2^32-1");
  }
  const auto n = static_cast<std::uint32_t>(in.size());
  out._maximum = n;
  out._length = n;
  out._release = false;  // the buffer belongs to `in` or to the arena
  if constexpr (std::is_arithmetic_v<T> && std::is_same_v<T, CElement>) {
    out._buffer = const_cast<CElement*>(in.data());  // zero copy: dds_write only reads it
  } else {
    out._buffer = arena.allocate<CElement>(n);
    for (std::uint32_t i = 0; i < n; ++i) to_c(in[i], out._buffer[i], arena);
  }
}

// --- from C -----------------------------------------------------------------------

template <class T>
  requires std::is_arithmetic_v<T>
void from_c(const T& in, T& out) {
  out = in;
}

template <class C, class E>
  requires(std::is_enum_v<C> && std::is_enum_v<E>)
void from_c(const C& in, E& out) {
  out = static_cast<E>(in);
}

inline void from_c(const char* in, std::string& out) {
  if (in == nullptr) {
    out.clear();
  } else {
    out.assign(in);
  }
}

template <class C, std::size_t N, class T>
void from_c(const C (&in)[N], std::array<T, N>& out) {
  for (std::size_t i = 0; i < N; ++i) from_c(in[i], out[i]);
}

template <CSequence Seq, class T>
void from_c(const Seq& in, std::vector<T>& out) {
  using CElement = std::remove_pointer_t<decltype(in._buffer)>;
  if (in._buffer == nullptr || in._length == 0) {
    out.clear();
    return;
  }
  if constexpr (std::is_arithmetic_v<T> && std::is_same_v<T, CElement>) {
    out.assign(in._buffer, in._buffer + in._length);
  } else {
    out.resize(in._length);
    for (std::uint32_t i = 0; i < in._length; ++i) from_c(in._buffer[i], out[i]);
  }
}

// --- structs, from the field table --------------------------------------------------

#define COOPERRISK_CYCLONE_TO_C_FIELD(name) to_c(in.name, out.name, arena);
#define COOPERRISK_CYCLONE_FROM_C_FIELD(name) from_c(in.name, out.name);
#define COOPERRISK_CYCLONE_DEFINE(Type, FIELDS)                                 \
  inline void to_c(const msg::Type& in, v2x_##Type& out, ScratchArena& arena) { \
    FIELDS(COOPERRISK_CYCLONE_TO_C_FIELD)                                       \
  }                                                                             \
  inline void from_c(const v2x_##Type& in, msg::Type& out) {                    \
    FIELDS(COOPERRISK_CYCLONE_FROM_C_FIELD)                                     \
  }
COOPERRISK_FOR_EACH_STRUCT(COOPERRISK_CYCLONE_DEFINE)
#undef COOPERRISK_CYCLONE_DEFINE
#undef COOPERRISK_CYCLONE_FROM_C_FIELD
#undef COOPERRISK_CYCLONE_TO_C_FIELD

}  // namespace cooperrisk::bus::cyclone
