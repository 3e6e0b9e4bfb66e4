#include "entity.hpp"

#include <stdexcept>
#include <utility>

namespace cooperrisk::bus::cyclone {

Entity& Entity::operator=(Entity&& other) noexcept {
  if (this != &other) {
    reset();
    handle_ = other.release();
  }
  return *this;
}

dds_entity_t Entity::release() noexcept { return std::exchange(handle_, 0); }

void Entity::reset() noexcept {
  if (handle_ > 0) {
    // ALREADY_DELETED/BAD_PARAMETER here only means a parent went first (deleting a
    // participant deletes its children): nothing left to release.
    (void)dds_delete(handle_);
  }
  handle_ = 0;
}

std::string describe(dds_return_t rc) {
  std::string text = dds_strretcode(rc);
  text += " (";
  text += std::to_string(rc);
  text += ")";
  return text;
}

dds_entity_t check_entity(dds_entity_t handle, std::string_view what) {
  if (handle <= 0) {
    // 0 is never a valid handle; Cyclone returns negative codes for errors.
    throw std::runtime_error("Cyclone DDS: " + std::string(what) +
                             " failed: " + describe(handle < 0 ? handle : DDS_RETCODE_ERROR));
  }
  return handle;
}

void check(dds_return_t rc, std::string_view what) {
  if (rc < 0) {
    throw std::runtime_error("Cyclone DDS: " + std::string(what) + " failed: " + describe(rc));
  }
}

}  // namespace cooperrisk::bus::cyclone
