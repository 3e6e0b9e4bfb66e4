#pragma once
// Which participants of a LidarScene are partly hidden from a sensor: the occlusion
// flag of the detector error model (agents/perception_model, VisibleObject::occluded).
//
// Definition. For each participant i (an upright box with half extents hl, hw, hh
// along its length, width and height, in its own frame centred on the box centre)
// nine sample points are taken:
//   * the centre (0, 0, 0);
//   * the four footprint points (+-0.8 hl, +-0.8 hw) at z = -hh/2 and at z = +hh/2
//     (a quarter of the height above the bottom and below the top).
// The points sit strictly inside the box, so a neighbour that merely touches it is
// not "in front". A sample is IN VIEW when its distance d from the sensor origin lies
// in [lidar.min_range_m, lidar.max_range_m] and its elevation in the sensor frame,
// asin(z_sensor / d), lies in [lower_elevation_deg, upper_elevation_deg] (the
// sensor's rings; the azimuth covers 360 deg). For each in-view sample one ray is
// cast from the sensor origin towards it with the scan's own kernels
// (lidar_ray_cast.hpp); the sample is BLOCKED when another participant or any
// occluder is hit at a distance in (0, d]. The ground never blocks (it is below every
// box), the participant itself never blocks its own samples, and like in
// LidarSimulator::scan a box or occluder containing the sensor is transparent and
// the participant with `ignore_id` (the carrier) is neither a blocker nor reported
// (its entry has no samples in view).
//
//   occluded = at least one in-view sample is blocked (partly or fully hidden).
//
// A participant with no sample in view (out of range, above or below the rings) is
// not occluded; its LiDAR point count already says it is not seen.
//
// Cost: blockers are culled per participant by their horizontal bounding circles
// (azimuth wedge and nearest distance), so only the boxes and occluders that can lie
// between the sensor and the participant are tested; about 0.06 ms for 100
// participants on one core (sim/lidar/README.md). participant_visibility_brute_force()
// tests every sample against every object: the same output, the reference of the
// tests.
//
// Frames: scene in the world frame, world_from_sensor as for LidarSimulator::scan
// (sensor_in_world(carrier, lidar.mount)). Threading: pure functions; `out` is the
// caller's.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "cooperrisk/sim/lidar_config.hpp"
#include "cooperrisk/sim/lidar_geometry.hpp"
#include "cooperrisk/sim/lidar_scene.hpp"

namespace cooperrisk::sim {

/// Number of sample points per participant (centre + 4 footprint points x 2 heights).
inline constexpr std::size_t kVisibilitySamples = 9;

/// Visibility of one participant from one sensor pose.
struct ParticipantVisibility {
  /// Samples inside the sensor's field of view and range, 0-9.
  std::uint8_t samples_in_view{0};
  /// Of those, the samples whose ray hits another participant or an occluder first.
  std::uint8_t samples_blocked{0};

  /// Partly or fully hidden: some in-view sample is blocked.
  [[nodiscard]] bool occluded() const { return samples_blocked > 0; }
  /// Every in-view sample is blocked (and at least one is in view).
  [[nodiscard]] bool hidden() const {
    return samples_in_view > 0 && samples_blocked == samples_in_view;
  }
  bool operator==(const ParticipantVisibility&) const = default;
};

/// The visibility of every participant of `scene`, index-aligned with
/// scene.participants (`out` is overwritten; its capacity is reused). Only the field of
/// view and range of `lidar` are used (elevations, min/max range); the pose is
/// `world_from_sensor`. Definition in the file comment.
void participant_visibility(const LidarScene& scene, const Rigid3& world_from_sensor,
                            const LidarConfig& lidar, std::vector<ParticipantVisibility>& out,
                            std::optional<ParticipantId> ignore_id = std::nullopt);

/// participant_visibility() into a fresh vector.
[[nodiscard]] std::vector<ParticipantVisibility> participant_visibility(
    const LidarScene& scene, const Rigid3& world_from_sensor, const LidarConfig& lidar,
    std::optional<ParticipantId> ignore_id = std::nullopt);

/// Same contract and output, without culling: every sample ray against every object.
void participant_visibility_brute_force(const LidarScene& scene, const Rigid3& world_from_sensor,
                                        const LidarConfig& lidar,
                                        std::vector<ParticipantVisibility>& out,
                                        std::optional<ParticipantId> ignore_id = std::nullopt);

/// The sample points of `box` in the world frame, in the order of the file comment
/// (centre, then the footprint points at the lower height, then at the upper height).
[[nodiscard]] std::array<Vec3, kVisibilitySamples> visibility_samples(const ParticipantBox& box);

}  // namespace cooperrisk::sim
