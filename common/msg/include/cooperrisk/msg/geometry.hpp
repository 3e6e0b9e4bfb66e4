#pragma once
// Geometry value types shared by every message.

#include <cstdint>

namespace cooperrisk::msg {

/// Object class of a detected, tracked or simulated participant.
/// The numeric order is the wire order of `v2x::ObjectClass` (idl/cooperrisk.idl).
enum class ObjectClass : std::uint32_t {
  kUnknown,
  kCar,
  kTruck,
  kBus,
  kPedestrian,
  kCyclist,
  kMotorcycle,
};
inline constexpr int kObjectClassCount = 7;

/// A 6-DoF pose. Frame: world (ENU, right-handed, yaw about +z from +x) unless the
/// field that holds it says otherwise.
struct Pose3 {
  double x_m = 0.0;
  double y_m = 0.0;
  double z_m = 0.0;
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  double yaw_rad = 0.0;
  bool operator==(const Pose3&) const = default;
};

/// An upright 3D box: centre, full (not half) sizes, yaw about +z.
struct Box3 {
  double x_m = 0.0;
  double y_m = 0.0;
  double z_m = 0.0;
  double length_m = 0.0;
  double width_m = 0.0;
  double height_m = 0.0;
  double yaw_rad = 0.0;
  bool operator==(const Box3&) const = default;
};

}  // namespace cooperrisk::msg
