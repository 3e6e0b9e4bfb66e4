#pragma once
// The pairing of each plain message struct (common/msg) with its fastddsgen type
// and TopicDataType, generated from the field table so no struct is named twice.

#include "cooperrisk.h"
#include "cooperrisk/msg/field_table.hpp"
#include "cooperrisk/msg/messages.hpp"
#include "cooperriskPubSubTypes.h"

namespace cooperrisk::bus::fastdds {

/// `Wire` is the generated class of `Plain` (msg::RiskMap -> v2x::RiskMap), `PubSub`
/// its generated TopicDataType.
template <class Plain>
struct WireTraits;

#define COOPERRISK_FASTDDS_WIRE_TRAITS(Type, FIELDS) \
  template <>                                        \
  struct WireTraits<msg::Type> {                     \
    using Wire = v2x::Type;                          \
    using PubSub = v2x::Type##PubSubType;            \
  };
COOPERRISK_FOR_EACH_STRUCT(COOPERRISK_FASTDDS_WIRE_TRAITS)
#undef COOPERRISK_FASTDDS_WIRE_TRAITS

template <class Plain>
using WireOf = typename WireTraits<Plain>::Wire;

}  // namespace cooperrisk::bus::fastdds
