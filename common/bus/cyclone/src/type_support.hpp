#pragma once
// What the (non-template) writer and reader need to know about one message type:
// its topic descriptor, how to write a plain message and how to turn a loaned C
// sample into a plain message. One table entry per MessageType, instantiated from
// the conversion templates in type_support.cpp.

#include <dds/dds.h>

#include <memory>
#include <string_view>

#include "cooperrisk/msg/messages.hpp"
#include "scratch_arena.hpp"

namespace cooperrisk::bus::cyclone {

/// An owned plain message of a type known only at run time.
using PlainMessage = std::unique_ptr<void, void (*)(void*)>;

struct TypeSupport {
  msg::MessageType type;
  std::string_view wire_name;  ///< "v2x::RiskMap", the DDS type name
  const dds_topic_descriptor_t* descriptor;
  /// Converts `*message` (the plain struct) and calls dds_write_ts. `arena` holds the
  /// converted nested sequences until the call returns; the caller rewinds it.
  /// Returns Cyclone's code; throws std::length_error for a sequence > 2^32-1.
  dds_return_t (*write)(dds_entity_t writer, const void* message, dds_time_t source_stamp,
                        ScratchArena& arena);
  /// Copies a (loaned) C sample into a new plain struct.
  PlainMessage (*from_c)(const void* c_sample);
};

/// The entry of `type`. The descriptors' type names are checked against
/// MessageTraits::wire_name once; a mismatch throws std::logic_error.
[[nodiscard]] const TypeSupport& type_support(msg::MessageType type);

}  // namespace cooperrisk::bus::cyclone
