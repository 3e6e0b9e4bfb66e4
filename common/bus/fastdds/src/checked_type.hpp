#pragma once
// The TopicDataType registered for each message type: the fastddsgen type with
// its deserialization made total. A malformed payload (a sequence longer than the
// payload, a truncated sample...) makes fastcdr throw; here that becomes a failure
// recorded in the DeserializeScope of the reader that is taking the sample, so the
// reader counts it and reports it, and the sample is dropped.

#include <fastcdr/exceptions/Exception.h>

#include <cstddef>
#include <cstdint>
#include <exception>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <new>
#include <string>
#include <utility>
#include <vector>

#include "cooperrisk/msg/messages.hpp"

namespace cooperrisk::bus::fastdds {

/// Collects the deserialization outcomes on this thread while it lives. A reader
/// opens one around each take, on the spinning thread; Fast DDS deserializes the
/// taken sample synchronously inside the take call.
class DeserializeScope {
 public:
  DeserializeScope() : previous_(current_) { current_ = this; }
  ~DeserializeScope() { current_ = previous_; }
  DeserializeScope(const DeserializeScope&) = delete;
  DeserializeScope& operator=(const DeserializeScope&) = delete;

  /// The innermost scope open on this thread, or nullptr.
  [[nodiscard]] static DeserializeScope* current() { return current_; }

  void record(bool ok, std::string error) {
    last_ok_ = ok;
    if (!ok) errors_.push_back(std::move(error));
  }
  /// One message per payload that failed in this scope. Fast DDS 2.9 drops a
  /// sample that fails and goes on to the next inside the same take, so one take
  /// can see several.
  [[nodiscard]] std::vector<std::string>& errors() { return errors_; }
  /// Whether the latest payload (the one a take returns) deserialized.
  [[nodiscard]] bool last_ok() const { return last_ok_; }

 private:
  static inline thread_local DeserializeScope* current_ = nullptr;
  DeserializeScope* previous_;
  bool last_ok_ = true;
  std::vector<std::string> errors_;
};

/// `PubSub` (a generated v2x::XPubSubType) whose deserialize() and getKey() never
/// throw.
template <class PubSub>
class CheckedPubSubType final : public PubSub {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    bool ok = false;
    std::string error;
    try {
      ok = PubSub::deserialize(payload, data);
      if (!ok) error = "a length in it runs past its end (truncated or malformed)";
    } catch (const eprosima::fastcdr::exception::Exception& e) {
      error = e.what();
    } catch (const std::bad_alloc&) {
      error = "allocation failed";
    }
    if (DeserializeScope* scope = DeserializeScope::current()) {
      scope->record(ok, ok ? std::string() : describe(*payload, error));
      return ok;
    }
    // No scope: Fast DDS computes the instance key on a receive thread (a writer
    // that sent no key hash, e.g. Cyclone). Reporting success keeps the sample in
    // the cache under the key read so far; the take fails again inside the
    // reader's scope, which then counts and reports it against the right reader.
    return true;
  }

  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle,
              bool force_md5) override {
    try {
      return PubSub::getKey(data, handle, force_md5);
    } catch (const std::exception&) {
      // Key longer than fastddsgen's 255-character bound: the generated code would
      // throw (on a receive thread for received samples). Such keys share one
      // instance instead.
      for (std::size_t i = 0; i < 16; ++i) handle->value[i] = 0xFF;
      return true;
    }
  }

 private:
  static std::string describe(const eprosima::fastrtps::rtps::SerializedPayload_t& payload,
                              const std::string& error) {
    return "cannot deserialize a " + std::to_string(payload.length) + "-byte payload: " + error;
  }
};

/// A new TopicDataType of `type` (a CheckedPubSubType), not yet registered.
[[nodiscard]] eprosima::fastdds::dds::TypeSupport make_type_support(msg::MessageType type);

}  // namespace cooperrisk::bus::fastdds
