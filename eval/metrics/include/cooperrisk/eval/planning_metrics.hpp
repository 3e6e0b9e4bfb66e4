#pragma once
// Planning metrics (REFERENCE.md section 4): the open-loop collision rate CR of planned
// trajectories against the recorded ground truth, and the closed-loop collisions,
// progress and comfort of the trajectory the ego really drove. Definitions:
//
//  * Truth at time t (GroundTruthTimeline). Only t in [first stamp, last stamp] of the
//    frames has a truth. kInterpolate (default): with bracketing frames t0 <= t < t1
//    (t == t0: frame t0 as is) and a = (t - t0) / (t1 - t0), an object in both frames
//    (same object_id) has its box and velocity interpolated linearly, yaw along the
//    shorter arc, the other fields from the nearer frame; an object in only one of the
//    two is taken unchanged when that frame is the nearer one (a <= 0.5: t0), else it is
//    absent. kNearest: the frame with the nearest stamp (ties: the earlier), as is.
//  * Open loop, one planning instance. Plan state k is at plan.stamp_ns + t_s (rounded to
//    ns); its ego box has centre (x_m, y_m), yaw yaw_rad and the ego's length and width,
//    each grown by 2 * safety_margin_m. States outside the truth's span are skipped. The
//    plan COLLIDES when at any remaining state the ego box and the truth box of any
//    object other than the ego (object_id != ego's) intersect with area > 0
//    (geometry::bev_intersection_area; touching is not colliding). An instance with no
//    state in the span is not evaluated. CR = collided / evaluated instances.
//  * Closed loop, a sequence of truth frames (ascending stamps; a frame not after the
//    previous accepted one is skipped). Evaluated frames = those holding the ego object
//    with a finite box. Collision: the ego's truth box (grown by the margin) and another
//    object's box intersect with area > 0. Overlaps with the same object in consecutive
//    evaluated frames are ONE event; an evaluated frame where the object is absent or
//    clear ends the event; one where its box is non-finite leaves it as it was.
//    Progress: path_length_m = sum of the distances between consecutive evaluated ego
//    centres, duration_s = last - first evaluated stamp, mean_speed_mps = their ratio;
//    with a route, route_progress_m = s(last centre) - s(first centre) by
//    map::Polyline::project (signed: < 0 going backwards), per second likewise.
//    Comfort: speed v_i = |(vx, vy)| of the ego at evaluated frames with a finite
//    velocity; a_i = (v_i - v_{i-1}) / (t_i - t_{i-1}), placed at the interval's middle
//    m_i; jerk_i = (a_i - a_{i-1}) / (m_i - m_{i-1}); reported: max |a|, max |jerk|.
//  * Non-finite values are never read as 0: plan states (t_s, x_m, y_m, yaw_rad), truth
//    objects (box centre, size, yaw; or a negative size), ego boxes and velocities with a
//    non-finite value are skipped and counted. A bad config or ego size throws
//    std::invalid_argument naming the field (a configuration error).
//
// Frames: world (the plan's x/y/yaw and the truth's boxes); metres, seconds, radians.
// Threading: pure functions; the timeline and the accumulators are plain values.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "cooperrisk/map/polyline.hpp"
#include "cooperrisk/msg/plan.hpp"
#include "cooperrisk/msg/simulation.hpp"

namespace cooperrisk::eval {

enum class TruthLookup { kInterpolate, kNearest };
constexpr auto enum_names(TruthLookup) {
  return std::array{std::pair{TruthLookup::kInterpolate, std::string_view("interpolate")},
                    std::pair{TruthLookup::kNearest, std::string_view("nearest")}};
}

/// Recorded ground-truth frames sorted by stamp, with the lookup at any time (above).
class GroundTruthTimeline {
 public:
  GroundTruthTimeline() = default;
  /// Frames in any order; a frame with an already held stamp is dropped and counted.
  explicit GroundTruthTimeline(std::vector<msg::GroundTruth> frames);
  /// Adds a frame (any order; appending in order is O(1)); false when its stamp is held.
  bool add(msg::GroundTruth frame);

  [[nodiscard]] const std::vector<msg::GroundTruth>& frames() const { return frames_; }
  [[nodiscard]] bool empty() const { return frames_.empty(); }
  [[nodiscard]] std::size_t duplicate_frames() const { return duplicates_; }
  /// True when stamp_ns lies within [first stamp, last stamp].
  [[nodiscard]] bool covers(std::int64_t stamp_ns) const;
  /// The objects at stamp_ns [ns]; nullopt outside the span. Object ids are assumed
  /// unique in a frame (a later duplicate is ignored when interpolating).
  [[nodiscard]] std::optional<std::vector<msg::GroundTruthObject>> objects_at(
      std::int64_t stamp_ns, TruthLookup lookup = TruthLookup::kInterpolate) const;

 private:
  std::vector<msg::GroundTruth> frames_;
  std::size_t duplicates_ = 0;
};

/// The ego whose plans are evaluated: its truth object id (never an obstacle) and size.
struct EgoVehicle {
  std::uint32_t object_id = 0;
  double length_m = 0.0;
  double width_m = 0.0;
};

/// The ego of a truth frame by its agent id (msg::Plan::ego_id); nullopt when it is not
/// there or its size is not finite.
[[nodiscard]] std::optional<EgoVehicle> find_ego(const msg::GroundTruth& frame,
                                                 std::string_view agent_id);

struct PlanCollisionConfig {
  /// Added on every side of the ego box [m] (>= 0): length and width grow by twice this.
  double safety_margin_m = 0.0;
  /// How the truth is read at a plan state's time.
  TruthLookup lookup = TruthLookup::kInterpolate;

  template <class V>
  void visit_config(V& v) {
    v("safety_margin_m", safety_margin_m, "added on every side of the ego box [m]");
    v("lookup", lookup, "truth at a plan time: interpolate (between frames) or nearest");
  }
};

/// The outcome of one planning instance.
struct PlanCollision {
  /// At least one finite plan state inside the truth's span.
  bool evaluated = false;
  bool collided = false;
  /// t_s of the first colliding state [s after plan.stamp_ns].
  std::optional<double> first_collision_t_s;
  /// The object hit at that state (the lowest id when several are).
  std::optional<std::uint32_t> object_id;
  /// Every object hit at any state, ascending.
  std::vector<std::uint32_t> objects_hit;
  std::size_t states_checked = 0;
  std::size_t states_outside_span = 0;
  std::size_t non_finite_states = 0;
  /// Truth object samples skipped (summed over the checked states).
  std::size_t non_finite_objects = 0;
};

/// Checks one plan against the truth (definitions above). Throws std::invalid_argument
/// on a bad config (safety_margin_m) or ego size (length_m, width_m: finite, > 0).
[[nodiscard]] PlanCollision check_plan_collision(const msg::Plan& plan, const EgoVehicle& ego,
                                                 const GroundTruthTimeline& truth,
                                                 const PlanCollisionConfig& config = {});

/// CR over a set of planning instances.
struct CollisionRate {
  std::size_t instances = 0;
  std::size_t evaluated = 0;
  std::size_t collided = 0;
  std::size_t non_finite_states = 0;
  std::size_t non_finite_objects = 0;
  /// collided / evaluated; nullopt when nothing was evaluated.
  std::optional<double> rate;
};

class CollisionRateAccumulator {
 public:
  /// Throws std::invalid_argument on a bad config.
  explicit CollisionRateAccumulator(const PlanCollisionConfig& config = {});
  /// Checks one instance, counts it and returns its outcome.
  PlanCollision add(const msg::Plan& plan, const EgoVehicle& ego, const GroundTruthTimeline& truth);
  /// Counts an outcome computed elsewhere.
  void add(const PlanCollision& outcome);
  void merge(const CollisionRateAccumulator& other);
  [[nodiscard]] CollisionRate result() const;

 private:
  PlanCollisionConfig config_;
  CollisionRate counts_;
};

struct ClosedLoopConfig {
  /// Added on every side of the ego's truth box [m] (>= 0).
  double safety_margin_m = 0.0;

  template <class V>
  void visit_config(V& v) {
    v("safety_margin_m", safety_margin_m, "added on every side of the ego box [m]");
  }
};

/// One closed-loop contact: consecutive evaluated frames overlapping one object.
struct CollisionEvent {
  std::uint32_t object_id = 0;
  std::int64_t first_stamp_ns = 0;
  std::int64_t last_stamp_ns = 0;
};

struct ClosedLoopMetrics {
  std::size_t frames = 0;
  std::size_t evaluated_frames = 0;
  std::size_t out_of_order_frames = 0;
  std::size_t frames_without_ego = 0;
  std::size_t non_finite_ego_states = 0;
  /// Evaluated frames whose ego velocity is not finite (no speed sample).
  std::size_t non_finite_ego_speeds = 0;
  std::size_t non_finite_objects = 0;
  std::vector<CollisionEvent> events;
  /// Distinct objects hit, ascending.
  std::vector<std::uint32_t> objects_hit;
  std::size_t collision_frames = 0;
  double path_length_m = 0.0;
  double duration_s = 0.0;
  std::optional<double> mean_speed_mps;
  std::optional<double> route_progress_m;
  std::optional<double> route_progress_mps;
  std::optional<double> max_abs_accel_mps2;
  std::optional<double> max_abs_jerk_mps3;
};

/// Fed the truth frames one by one (in stamp order); result() at any time.
class ClosedLoopAccumulator {
 public:
  /// `route`: the reference polyline for route_progress (optional). Throws
  /// std::invalid_argument on a bad config.
  explicit ClosedLoopAccumulator(std::uint32_t ego_object_id, const ClosedLoopConfig& config = {},
                                 std::optional<map::Polyline> route = std::nullopt);
  void add(const msg::GroundTruth& frame);
  [[nodiscard]] ClosedLoopMetrics result() const;

 private:
  struct Sample {
    double t_s = 0.0;
    double value = 0.0;
  };
  std::uint32_t ego_id_;
  ClosedLoopConfig config_;
  std::optional<map::Polyline> route_;
  ClosedLoopMetrics m_;
  std::optional<std::int64_t> last_stamp_ns_;
  std::optional<std::int64_t> first_ego_stamp_ns_;
  std::optional<map::Point2> first_pos_, last_pos_;
  std::optional<Sample> last_speed_, last_accel_;
  /// Object id -> index in m_.events of its ongoing contact.
  std::unordered_map<std::uint32_t, std::size_t> contacts_;
};

/// The closed-loop metrics of a whole sequence (ClosedLoopAccumulator over `frames`).
[[nodiscard]] ClosedLoopMetrics closed_loop_metrics(std::span<const msg::GroundTruth> frames,
                                                    std::uint32_t ego_object_id,
                                                    const ClosedLoopConfig& config = {},
                                                    std::optional<map::Polyline> route = {});

}  // namespace cooperrisk::eval
