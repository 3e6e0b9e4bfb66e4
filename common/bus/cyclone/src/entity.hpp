#pragma once
// Ownership of Cyclone DDS handles and return-code checking.

#include <dds/dds.h>

#include <memory>
#include <string>
#include <string_view>

namespace cooperrisk::bus::cyclone {

/// Owns one dds_entity_t (domain, participant, topic, reader, writer) and deletes
/// it, with its children, on destruction. Move-only. An empty Entity holds 0.
class Entity {
 public:
  Entity() = default;
  /// Takes ownership of a valid (> 0) handle.
  explicit Entity(dds_entity_t handle) noexcept : handle_(handle) {}
  ~Entity() { reset(); }

  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  Entity(Entity&& other) noexcept : handle_(other.release()) {}
  Entity& operator=(Entity&& other) noexcept;

  [[nodiscard]] dds_entity_t get() const noexcept { return handle_; }
  [[nodiscard]] explicit operator bool() const noexcept { return handle_ > 0; }
  /// Gives up ownership without deleting.
  dds_entity_t release() noexcept;
  /// Deletes the owned entity now (dds_delete); a no-op when empty.
  void reset() noexcept;

 private:
  dds_entity_t handle_ = 0;
};

/// "PRECONDITION_NOT_MET"-style text of a Cyclone return code.
[[nodiscard]] std::string describe(dds_return_t rc);

/// Returns `handle` when it is a valid entity; throws std::runtime_error
/// "<what>: <reason>" when it is a (negative) error code.
dds_entity_t check_entity(dds_entity_t handle, std::string_view what);

/// Throws std::runtime_error "<what>: <reason>" when `rc` is an error code.
void check(dds_return_t rc, std::string_view what);

/// A dds_qos_t released with dds_delete_qos.
struct QosDeleter {
  void operator()(dds_qos_t* qos) const noexcept { dds_delete_qos(qos); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;

/// A dds_listener_t released with dds_delete_listener (entities keep a copy).
struct ListenerDeleter {
  void operator()(dds_listener_t* listener) const noexcept { dds_delete_listener(listener); }
};
using ListenerPtr = std::unique_ptr<dds_listener_t, ListenerDeleter>;

}  // namespace cooperrisk::bus::cyclone
