#pragma once
// Conversion between the plain message structs and the fastddsgen classes, in
// both directions, for every struct of the field table. The definitions are
// generated from field_table.hpp (conversion.cpp); a field added there is
// converted without touching this adapter.

#include "wire_types.hpp"

namespace cooperrisk::bus::fastdds {

// convert(plain, wire) and convert(wire, plain): overwrite every field of `out`.
#define COOPERRISK_FASTDDS_DECLARE_CONVERT(Type, FIELDS) \
  void convert(const msg::Type& in, v2x::Type& out);     \
  void convert(const v2x::Type& in, msg::Type& out);
COOPERRISK_FOR_EACH_STRUCT(COOPERRISK_FASTDDS_DECLARE_CONVERT)
#undef COOPERRISK_FASTDDS_DECLARE_CONVERT

}  // namespace cooperrisk::bus::fastdds
