#pragma once
// What a CooperRisk recording holds, independent of how it is written or read: one
// received message with its transport facts, the run's metadata, and the error type of
// the recorder's library boundary. The SQLite layout is in eval/recorder/README.md and
// comes from recording_schema_sql().

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "cooperrisk/msg/messages.hpp"

namespace cooperrisk::eval {

/// Version of the database layout. A reader refuses recordings with a newer version.
/// New fields of the wire contract add columns without a new version (the reader
/// fills columns a recording lacks with the field's default); the version changes
/// when the rules of the layout change (table naming, encodings).
inline constexpr int kRecordingSchemaVersion = 1;

/// Any top-level message; the alternative index is the value of its msg::MessageType.
using AnyMessage =
    std::variant<msg::AgentInfo, msg::DetectionFrame, msg::FusedObjects, msg::PredictionSet,
                 msg::RiskMap, msg::Plan, msg::Status, msg::Clock, msg::GroundTruth>;
static_assert(std::variant_size_v<AnyMessage> == msg::kMessageTypeCount,
              "a message type was added to the catalog: add it to AnyMessage");

/// One message as received by the recorder.
struct RecordedMessage {
  std::int64_t id = 0;               ///< row id in `messages`: order of recording
  std::string topic;                 ///< topic it was received on
  std::int64_t receive_time_ns = 0;  ///< bus receive stamp, wall time (Unix epoch) on every bus
  std::int64_t source_time_ns = 0;   ///< publisher's write stamp, wall time
  AnyMessage message;

  [[nodiscard]] msg::MessageType type() const {
    return static_cast<msg::MessageType>(message.index());
  }
  bool operator==(const RecordedMessage&) const = default;
};

/// A topic a recorder subscribes to and the type it carries.
struct RecordedTopic {
  std::string topic;
  msg::MessageType type = msg::MessageType::kAgentInfo;
  bool operator==(const RecordedTopic&) const = default;
};

/// Facts of a run stored in the `run_metadata` table. The writer adds
/// schema_version, start_wall_time_ns, start_wall_time_utc and, on close,
/// end_wall_time_ns, message_count and closed_cleanly.
struct RunMetadata {
  std::string tool_version;                  ///< e.g. "cooperrisk 0.1.0"
  std::string bus_kind;                      ///< inproc, fastdds or cyclone
  std::string scenario;                      ///< scenario name or file, "" when unknown
  std::string command_line;                  ///< the recorder's argv, space separated
  std::map<std::string, std::string> extra;  ///< further key-value pairs
};

/// Error at the recorder's library boundary: one message naming the file.
struct RecordingError {
  std::string message;
};

/// A value or a RecordingError (std::expected is C++23).
template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}               // NOLINT(google-explicit-constructor)
  Result(RecordingError error) : v_(std::move(error)) {}  // NOLINT(google-explicit-constructor)
  [[nodiscard]] bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }
  T& value() { return std::get<0>(v_); }
  T& operator*() { return value(); }
  T* operator->() { return &value(); }
  [[nodiscard]] const std::string& error() const { return std::get<1>(v_).message; }

 private:
  std::variant<T, RecordingError> v_;
};

/// The topics `cooperrisk record` subscribes to by default: the catalog's default
/// topic of every message type plus the extra DetectionFrame topics of the agents
/// (v2x/ego_detections) and the fusion server (v2x/fused_detections).
[[nodiscard]] std::vector<RecordedTopic> default_recorded_topics();

/// Parses "v2x::RiskMap" or "RiskMap" into its type; nullopt-like false when unknown.
[[nodiscard]] bool parse_message_type(std::string_view name, msg::MessageType& type);

/// The CREATE TABLE / CREATE INDEX statements of the layout, generated from the field
/// table (the documented schema: `cooperrisk record --print-schema`).
[[nodiscard]] std::string recording_schema_sql();

}  // namespace cooperrisk::eval
