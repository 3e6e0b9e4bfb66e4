#include "cooperrisk/fusion/late_fusion.hpp"

#include <algorithm>
#include <cmath>

#include "cooperrisk/fusion/bev_nms.hpp"
#include "cooperrisk/geometry/transform.hpp"

namespace cooperrisk::fusion {
namespace {

constexpr double kNsPerS = 1e9;

// Below this |det| the sensor's xy plane is (nearly) vertical and the in-plane
// components no longer determine a horizontal velocity.
constexpr double kMinPlaneDeterminant = 1e-6;

Velocity2 velocity_in_world(double vx, double vy, const geometry::Transform3& world_from_sensor) {
  // A horizontal world velocity w appears in the sensor as R^T w; the detection carries
  // its x and y components. Solve those two equations for (w.x, w.y).
  const geometry::Vec3 ex = world_from_sensor.rotate_inverse({1.0, 0.0, 0.0});
  const geometry::Vec3 ey = world_from_sensor.rotate_inverse({0.0, 1.0, 0.0});
  const double det = ex.x * ey.y - ey.x * ex.y;
  if (std::abs(det) < kMinPlaneDeterminant) {
    const geometry::Vec3 w = world_from_sensor.rotate({vx, vy, 0.0});
    return {w.x, w.y};
  }
  return {(vx * ey.y - ey.x * vy) / det, (ex.x * vy - vx * ex.y) / det};
}

bool within_communication_range(const FusionConfig& config, const msg::Pose3& ego,
                                const SourceFrame& frame) {
  if (frame.ego_own) return true;
  const double d = std::hypot(frame.sensor_pose.x_m - ego.x_m, frame.sensor_pose.y_m - ego.y_m);
  return d <= config.communication_range_m;  // false for NaN
}

bool oversize(const OversizeLimits& limits, const msg::Box3& box) {
  return !(box.length_m <= limits.max_length_m && box.width_m <= limits.max_width_m &&
           box.height_m <= limits.max_height_m);
}

bool inside(const EvaluationRange& r, const msg::Box3& box_ego) {
  return box_ego.x_m >= r.min_x_m && box_ego.x_m <= r.max_x_m && box_ego.y_m >= r.min_y_m &&
         box_ego.y_m <= r.max_y_m;
}

// Age of the frame at the tick, capped, or 0 when it is not to be moved. The
// difference is taken in unsigned arithmetic: it fits there for any pair of stamps.
double propagation_s(const FusionConfig& config, std::int64_t capture_ns, std::int64_t tick_ns) {
  if (!config.propagate_stale || capture_ns >= tick_ns) return 0.0;
  const auto age_ns = static_cast<std::uint64_t>(tick_ns) - static_cast<std::uint64_t>(capture_ns);
  return std::min(static_cast<double>(age_ns) / kNsPerS, config.max_propagation_s);
}

// Everything a frame's detections share.
struct FrameContext {
  const SourceFrame& frame;
  std::size_t source_index;
  geometry::Transform3 world_from_sensor;
  double propagation_s;
};

// The velocity to move `d` with, and where it came from.
void attach_velocity(const FrameContext& ctx, const msg::Detection& d, const MotionLookup& motion,
                     FusedDetection& out) {
  if (d.has_velocity) {
    out.velocity_world = velocity_in_world(d.vx_mps, d.vy_mps, ctx.world_from_sensor);
    out.velocity_source = VelocitySource::kOwn;
  } else if (ctx.propagation_s > 0.0 && motion) {
    out.velocity_world = motion(out.box_world, ctx.frame.capture_stamp_ns);
    if (out.velocity_world) out.velocity_source = VelocitySource::kLookup;
  }
}

void propagate(const FrameContext& ctx, FusedDetection& out, FusionCounts& counts) {
  if (ctx.propagation_s <= 0.0) return;
  if (!out.velocity_world) {
    ++counts.stale_without_velocity;
    return;
  }
  out.box_world.x_m += out.velocity_world->vx_mps * ctx.propagation_s;
  out.box_world.y_m += out.velocity_world->vy_mps * ctx.propagation_s;
  out.propagated_s = ctx.propagation_s;
  ++counts.propagated;
}

bool is_ego(const EgoFootprint& ego, const msg::Box3& box_ego) {
  return std::abs(box_ego.x_m) <= 0.5 * ego.length_m + ego.margin_m &&
         std::abs(box_ego.y_m) <= 0.5 * ego.width_m + ego.margin_m;
}

// Steps 2-6 for one frame; survivors are appended to `candidates`.
void collect(const FusionConfig& config, const FrameContext& ctx,
             const geometry::Transform3& world_from_ego, const MotionLookup& motion,
             std::vector<FusedDetection>& candidates, FusionCounts& counts) {
  const auto& detections = ctx.frame.detections;
  for (std::size_t i = 0; i < detections.size(); ++i) {
    const msg::Detection& d = detections[i];
    ++counts.in;
    if (!(d.score >= config.score_threshold)) {
      ++counts.below_score;
      continue;
    }
    if (oversize(config.oversize, d.box)) {
      ++counts.oversize;
      continue;
    }
    FusedDetection c;
    c.object_class = d.object_class;
    c.score = d.score;
    c.box_world = geometry::box_to_parent(d.box, ctx.world_from_sensor);
    c.source_index = ctx.source_index;
    c.detection_index = i;
    c.capture_stamp_ns = ctx.frame.capture_stamp_ns;
    attach_velocity(ctx, d, motion, c);
    propagate(ctx, c, counts);
    c.box_ego = geometry::box_to_child(c.box_world, world_from_ego);
    if (!inside(config.evaluation_range, c.box_ego)) {
      ++counts.out_of_range;
      continue;
    }
    if (is_ego(config.ego_footprint, c.box_ego)) {
      ++counts.ego_self;
      continue;
    }
    candidates.push_back(c);
  }
}

std::vector<FusedDetection> suppress_duplicates(const FusionConfig& config,
                                                const std::vector<FusedDetection>& candidates,
                                                FusionCounts& counts) {
  std::vector<msg::Box3> boxes;
  std::vector<float> scores;
  boxes.reserve(candidates.size());
  scores.reserve(candidates.size());
  for (const FusedDetection& c : candidates) {
    boxes.push_back(c.box_ego);
    scores.push_back(c.score);
  }
  // Candidates are in source order, then detection order, which is NMS's tie-break.
  const std::vector<std::size_t> kept = bev_nms(boxes, scores, config.nms_iou_threshold);
  std::vector<FusedDetection> out;
  out.reserve(kept.size());
  for (const std::size_t k : kept) out.push_back(candidates[k]);
  counts.kept = out.size();
  counts.suppressed = candidates.size() - out.size();
  return out;
}

}  // namespace

Velocity2 velocity_to_world(double vx_mps, double vy_mps, const msg::Pose3& sensor_pose) {
  return velocity_in_world(vx_mps, vy_mps, geometry::to_transform(sensor_pose));
}

FusionResult fuse(const FusionConfig& config, const msg::Pose3& ego_pose,
                  std::span<const SourceFrame> frames, std::int64_t tick_ns,
                  const MotionLookup& motion) {
  msg::Pose3 level_ego = ego_pose;
  level_ego.roll_rad = 0.0;
  level_ego.pitch_rad = 0.0;
  const geometry::Transform3 world_from_ego = geometry::to_transform(level_ego);

  FusionResult result;
  std::size_t total = 0;
  for (const SourceFrame& f : frames) total += f.detections.size();
  std::vector<FusedDetection> candidates;
  candidates.reserve(total);

  for (std::size_t s = 0; s < frames.size(); ++s) {
    const SourceFrame& frame = frames[s];
    if (!within_communication_range(config, level_ego, frame)) {
      ++result.counts.agents_out_of_range;
      continue;
    }
    ++result.counts.agents_used;
    const FrameContext ctx{frame, s, geometry::to_transform(frame.sensor_pose),
                           propagation_s(config, frame.capture_stamp_ns, tick_ns)};
    collect(config, ctx, world_from_ego, motion, candidates, result.counts);
  }
  result.detections = suppress_duplicates(config, candidates, result.counts);
  return result;
}

}  // namespace cooperrisk::fusion
