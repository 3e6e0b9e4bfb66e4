#pragma once
// The message catalog: every top-level message type, its wire type name and its
// default topic. Adapters and tests iterate over this catalog, so adding a message
// means adding it here, in idl/cooperrisk.idl and in field_table.hpp.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "cooperrisk/msg/agent_info.hpp"
#include "cooperrisk/msg/fused_objects.hpp"
#include "cooperrisk/msg/plan.hpp"
#include "cooperrisk/msg/prediction_set.hpp"
#include "cooperrisk/msg/risk_map.hpp"
#include "cooperrisk/msg/simulation.hpp"
#include "cooperrisk/msg/status.hpp"

namespace cooperrisk::msg {

/// Runtime tag of a top-level message type (what a topic carries).
enum class MessageType : std::uint32_t {
  kAgentInfo,
  kDetectionFrame,
  kFusedObjects,
  kPredictionSet,
  kRiskMap,
  kPlan,
  kStatus,
  kClock,
  kGroundTruth,
};
inline constexpr std::size_t kMessageTypeCount = 9;

/// Compile-time facts of a message type: its tag, its scoped wire type name (the
/// same for Fast DDS and Cyclone DDS) and the topic it travels on by default.
template <class T>
struct MessageTraits;

#define COOPERRISK_MESSAGE_TRAITS(Type, topic)                      \
  template <>                                                       \
  struct MessageTraits<Type> {                                      \
    static constexpr MessageType type = MessageType::k##Type;       \
    static constexpr std::string_view wire_name = "v2x::" #Type;    \
    static constexpr std::string_view default_topic = topic;        \
  };
COOPERRISK_MESSAGE_TRAITS(AgentInfo, "v2x/agent_info")
COOPERRISK_MESSAGE_TRAITS(DetectionFrame, "v2x/detections")
COOPERRISK_MESSAGE_TRAITS(FusedObjects, "v2x/fused_objects")
COOPERRISK_MESSAGE_TRAITS(PredictionSet, "v2x/predictions")
COOPERRISK_MESSAGE_TRAITS(RiskMap, "v2x/risk_map")
COOPERRISK_MESSAGE_TRAITS(Plan, "v2x/plan")
COOPERRISK_MESSAGE_TRAITS(Status, "v2x/status")
COOPERRISK_MESSAGE_TRAITS(Clock, "v2x/clock")
COOPERRISK_MESSAGE_TRAITS(GroundTruth, "v2x/ground_truth")
#undef COOPERRISK_MESSAGE_TRAITS

/// True for the C++ types that are top-level messages.
template <class T>
concept Message = requires { MessageTraits<T>::type; };

/// Calls `f(T{})`-style visitor `f.template operator()<T>()` for every message type,
/// in catalog order.
template <class F>
constexpr void for_each_message_type(F&& f) {
  f.template operator()<AgentInfo>();
  f.template operator()<DetectionFrame>();
  f.template operator()<FusedObjects>();
  f.template operator()<PredictionSet>();
  f.template operator()<RiskMap>();
  f.template operator()<Plan>();
  f.template operator()<Status>();
  f.template operator()<Clock>();
  f.template operator()<GroundTruth>();
}

/// Wire type name of a runtime tag (e.g. "v2x::RiskMap").
[[nodiscard]] std::string_view wire_name(MessageType type);

}  // namespace cooperrisk::msg

namespace cooperrisk::msg {

/// The instance key of a keyed message (its id), or "" for the keyless types
/// (Clock, GroundTruth), which have a single instance.
inline const std::string& key_of(const AgentInfo& m) { return m.agent_id; }
inline const std::string& key_of(const DetectionFrame& m) { return m.agent_id; }
inline const std::string& key_of(const FusedObjects& m) { return m.ego_id; }
inline const std::string& key_of(const PredictionSet& m) { return m.ego_id; }
inline const std::string& key_of(const RiskMap& m) { return m.ego_id; }
inline const std::string& key_of(const Plan& m) { return m.ego_id; }
inline const std::string& key_of(const Status& m) { return m.node_name; }
inline const std::string& key_of(const Clock&) { static const std::string none; return none; }
inline const std::string& key_of(const GroundTruth&) { static const std::string none; return none; }

}  // namespace cooperrisk::msg
