#include "conversion.hpp"

#include <array>
#include <cstddef>
#include <string>
#include <type_traits>
#include <vector>

namespace cooperrisk::bus::fastdds {

// Every overload is declared before any is defined: the sequence and array
// templates call convert() on their elements, and unqualified lookup in a template
// only sees what is declared before it (ADL would search std, msg and v2x, never
// this namespace). The struct overloads are declared in conversion.hpp.

template <class T>
concept Scalar = std::is_arithmetic_v<T> || std::is_enum_v<T>;

template <Scalar A, Scalar B>
void convert(const A& in, B& out);
void convert(const std::string& in, std::string& out);
template <class A, class B>
void convert(const std::vector<A>& in, std::vector<B>& out);
template <class A, class B, std::size_t N>
void convert(const std::array<A, N>& in, std::array<B, N>& out);

template <Scalar A, Scalar B>
void convert(const A& in, B& out) {
  // The plain structs mirror the IDL; a width or kind mismatch means the two drifted.
  static_assert(sizeof(A) == sizeof(B), "plain and wire field widths differ");
  static_assert(std::is_floating_point_v<A> == std::is_floating_point_v<B>,
                "plain and wire fields differ in kind (floating vs integral)");
  out = static_cast<B>(in);
}

void convert(const std::string& in, std::string& out) { out = in; }

template <class A, class B>
void convert(const std::vector<A>& in, std::vector<B>& out) {
  if constexpr (std::is_same_v<A, B> && std::is_arithmetic_v<A>) {
    out = in;  // one memcpy for the large numeric arrays (risk-map cells)
  } else {
    out.resize(in.size());
    for (std::size_t i = 0; i < in.size(); ++i) convert(in[i], out[i]);
  }
}

template <class A, class B, std::size_t N>
void convert(const std::array<A, N>& in, std::array<B, N>& out) {
  for (std::size_t i = 0; i < N; ++i) convert(in[i], out[i]);
}

// Plain structs have public members, generated classes reference accessors.
#define COOPERRISK_FASTDDS_TO_WIRE(name) convert(in.name, out.name());
#define COOPERRISK_FASTDDS_FROM_WIRE(name) convert(in.name(), out.name);
#define COOPERRISK_FASTDDS_DEFINE_CONVERT(Type, FIELDS)                                    \
  void convert(const msg::Type& in, v2x::Type& out) { FIELDS(COOPERRISK_FASTDDS_TO_WIRE) } \
  void convert(const v2x::Type& in, msg::Type& out) { FIELDS(COOPERRISK_FASTDDS_FROM_WIRE) }
COOPERRISK_FOR_EACH_STRUCT(COOPERRISK_FASTDDS_DEFINE_CONVERT)
#undef COOPERRISK_FASTDDS_DEFINE_CONVERT
#undef COOPERRISK_FASTDDS_FROM_WIRE
#undef COOPERRISK_FASTDDS_TO_WIRE

}  // namespace cooperrisk::bus::fastdds
