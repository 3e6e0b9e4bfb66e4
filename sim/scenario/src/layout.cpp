#include "cooperrisk/sim/layout.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>

#include "cooperrisk/sim/detail/text.hpp"
#include "geometry.hpp"

namespace cooperrisk::sim {
namespace {

using map::LaneId;
using map::Point2;
using std::numbers::pi;

constexpr double kInf = std::numeric_limits<double>::infinity();
// The widest and longest vehicles the traffic model uses (a bus): conflict zones are
// sized so that even their rigid boxes cannot touch on curves.
constexpr double kVehicleWidthM = 2.55;
constexpr double kVehicleLengthM = 12.0;
// Roundabout: angle between an arm's axis and where its entry (exit) meets the ring.
constexpr double kRingJoinAngleRad = 28.0 * pi / 180.0;
// Bezier handle length as a fraction of the chord: 0.39 reproduces a quarter circle.
constexpr double kHandleFraction = 0.39;
constexpr int kCurveSamples = 24;
constexpr double kParkedCarLengthM = 4.6;
constexpr double kParkedCarWidthM = 1.9;
constexpr double kParkedCarHeightM = 1.5;

using detail::concat;

std::vector<Point2> to_points(const std::vector<Vec2>& v) {
  std::vector<Point2> out;
  out.reserve(v.size());
  for (const Vec2& p : v) out.push_back({p.x, p.y});
  return out;
}

// A cubic Bezier from p0 leaving along unit d0 to p3 arriving along unit d3.
std::vector<Vec2> bezier(Vec2 p0, Vec2 d0, Vec2 p3, Vec2 d3) {
  const double handle = kHandleFraction * norm(p3 - p0);
  const Vec2 p1 = p0 + d0 * handle;
  const Vec2 p2 = p3 - d3 * handle;
  std::vector<Vec2> out;
  out.reserve(kCurveSamples + 1);
  for (int i = 0; i <= kCurveSamples; ++i) {
    const double t = static_cast<double>(i) / kCurveSamples;
    const double u = 1.0 - t;
    out.push_back(p0 * (u * u * u) + p1 * (3 * u * u * t) + p2 * (3 * u * t * t) +
                  p3 * (t * t * t));
  }
  return out;
}

// Counter-clockwise arc of radius r from angle a0 to a1 (a1 > a0), about 2 m per segment.
std::vector<Vec2> arc(double r, double a0, double a1) {
  const int n = std::max(2, static_cast<int>(std::ceil(r * (a1 - a0) / 2.0)));
  std::vector<Vec2> out;
  for (int i = 0; i <= n; ++i) {
    const double a = a0 + (a1 - a0) * i / n;
    out.push_back({r * std::cos(a), r * std::sin(a)});
  }
  return out;
}

// Smallest circumradius of consecutive vertex triples (+inf for a straight line).
double min_radius(const std::vector<Point2>& pts) {
  double best = kInf;
  for (std::size_t i = 1; i + 1 < pts.size(); ++i) {
    const Vec2 a{pts[i - 1].x_m, pts[i - 1].y_m}, b{pts[i].x_m, pts[i].y_m},
        c{pts[i + 1].x_m, pts[i + 1].y_m};
    const double area2 = std::abs(cross(b - a, c - a));
    if (area2 < 1e-9) continue;
    best = std::min(best, norm(b - a) * norm(c - b) * norm(c - a) / (2.0 * area2));
  }
  return best;
}

// How far the ends of a rigid box of kVehicleLengthM, centred on an arc of radius r,
// stand off the arc (the sagitta of the chord) [m].
double box_overhang(double r) {
  const double half = kVehicleLengthM / 2.0;
  if (!std::isfinite(r)) return 0.0;
  return r > half ? r - std::sqrt(r * r - half * half) : r;
}

struct SegmentHit {
  double s_a, s_b, angle_rad;
};

// Every proper crossing of two polylines, with arc lengths along both.
std::vector<SegmentHit> crossings(const map::Polyline& a, const map::Polyline& b) {
  std::vector<SegmentHit> hits;
  const auto& pa = a.points();
  const auto& pb = b.points();
  for (std::size_t i = 0; i + 1 < pa.size(); ++i) {
    const Vec2 a0{pa[i].x_m, pa[i].y_m}, a1{pa[i + 1].x_m, pa[i + 1].y_m};
    for (std::size_t j = 0; j + 1 < pb.size(); ++j) {
      const Vec2 b0{pb[j].x_m, pb[j].y_m}, b1{pb[j + 1].x_m, pb[j + 1].y_m};
      const Vec2 ra = a1 - a0, rb = b1 - b0;
      const double denom = cross(ra, rb);
      if (std::abs(denom) < 1e-12) continue;
      const double t = cross(b0 - a0, rb) / denom;
      const double u = cross(b0 - a0, ra) / denom;
      if (t < 0.0 || t >= 1.0 || u < 0.0 || u >= 1.0) continue;
      const double angle =
          std::abs(std::asin(std::clamp(denom / (norm(ra) * norm(rb)), -1.0, 1.0)));
      hits.push_back({a.vertex_s_m(i) + t * norm(ra), b.vertex_s_m(j) + u * norm(rb), angle});
    }
  }
  return hits;
}

// Where two polylines come closer than `gap_m`: the middle of that stretch along `a` and
// its half length (sampled every 0.5 m); nullopt if they never do.
struct Stretch {
  double mid_s, half_m;
};
std::optional<Stretch> close_stretch(const map::Polyline& a, const map::Polyline& b, double gap_m) {
  double lo = kInf, hi = -kInf;
  for (double s = 0.0; s <= a.length_m(); s += 0.5) {
    if (b.project(a.point_at(s)).distance_m < gap_m) {
      lo = std::min(lo, s);
      hi = std::max(hi, s);
    }
  }
  if (lo > hi) return std::nullopt;
  return Stretch{(lo + hi) / 2.0, (hi - lo) / 2.0 + 0.5};
}

// Distance along `a` (from its start) over which it stays within `gap_m` of `b`.
double shared_start_length(const map::Polyline& a, const map::Polyline& b, double gap_m) {
  double s = 0.0;
  for (; s <= a.length_m(); s += 0.25) {
    if (b.project(a.point_at(s)).distance_m > gap_m) return s;
  }
  return a.length_m();
}

class Builder {
 public:
  Builder(const LayoutConfig& config, std::uint64_t seed) : cfg_(config), rng_(seed) {}

  std::string validate() const {
    auto bad = [](const char* key, double v, double lo, double hi) {
      return detail::check_range("layout", key, v, lo, hi);
    };
    for (const std::string& e :
         {bad("approach_length_m", cfg_.approach_length_m, 40.0, 1000.0),
          bad("lane_width_m", cfg_.lane_width_m, 2.5, 5.0),
          bad("junction_half_size_m", cfg_.junction_half_size_m, cfg_.lane_width_m * 2.0, 40.0),
          bad("roundabout_radius_m", cfg_.roundabout_radius_m, 8.0, 60.0),
          bad("roundabout_arm_start_m", cfg_.roundabout_arm_start_m,
              cfg_.roundabout_radius_m + 2.0 * cfg_.lane_width_m + 2.0, 200.0),
          bad("island_height_m", cfg_.island_height_m, 0.0, 20.0),
          bad("building_setback_m", cfg_.building_setback_m, 1.0, 100.0),
          bad("building_size_m", cfg_.building_size_m, 2.0, 500.0),
          bad("building_min_height_m", cfg_.building_min_height_m, 0.5, 300.0),
          bad("building_max_height_m", cfg_.building_max_height_m, cfg_.building_min_height_m,
              300.0),
          bad("parked_cars", cfg_.parked_cars, 0, 40),
          bad("crosswalk_width_m", cfg_.crosswalk_width_m, 1.5, 8.0),
          bad("signal.green_s", cfg_.signal.green_s, 3.0, 300.0),
          bad("signal.yellow_s", cfg_.signal.yellow_s, 1.0, 10.0),
          bad("signal.all_red_s", cfg_.signal.all_red_s, 0.0, 20.0),
          bad("signal.offset_s", cfg_.signal.offset_s, 0.0, 1e6)}) {
      if (!e.empty()) return e;
    }
    return {};
  }

  LayoutResult build() {
    if (std::string e = validate(); !e.empty()) return {std::nullopt, e};
    switch (cfg_.kind) {
      case LayoutKind::kCrossroad:
        make_arms({{"east", 0.0}, {"north", pi / 2}, {"west", pi}, {"south", -pi / 2}}, "");
        make_turn_connectors();
        break;
      case LayoutKind::kTJunction:
        make_arms({{"east", 0.0}, {"west", pi}, {"south", -pi / 2}}, "south");
        make_turn_connectors();
        break;
      case LayoutKind::kRoundabout:
        make_arms({{"east", 0.0}, {"north", pi / 2}, {"west", pi}, {"south", -pi / 2}}, "");
        make_ring();
        break;
    }
    make_crosswalks();
    make_buildings_and_corners();
    make_parked_cars();

    auto graph = map::LaneGraph::create(lanes_, crosswalks_, occluders_);
    if (!graph.ok()) return {std::nullopt, "layout: internal error: " + graph.error};
    Layout layout{cfg_, std::move(*graph.graph), arms_, info_, {}, corners_, 0.0};
    compute_geometry_facts(layout);
    compute_conflicts(layout);
    return {std::move(layout), {}};
  }

 private:
  double arm_start() const {
    return cfg_.kind == LayoutKind::kRoundabout ? cfg_.roundabout_arm_start_m
                                                : cfg_.junction_half_size_m;
  }
  double road_half_width() const { return cfg_.lane_width_m; }

  LaneId add_lane(std::vector<Vec2> centre, LaneInfo info,
                  map::TurnType turn = map::TurnType::kStraight,
                  std::optional<double> stop_line = std::nullopt) {
    const LaneId id = static_cast<LaneId>(lanes_.size()) + 1;
    lanes_.push_back({id, to_points(centre), cfg_.lane_width_m, turn, {}, stop_line});
    info_.push_back(std::move(info));
    return id;
  }
  map::LaneSpec& spec(LaneId id) { return lanes_.at(static_cast<std::size_t>(id - 1)); }

  void make_arms(std::vector<std::pair<std::string, double>> arms, const std::string& minor) {
    info_.push_back({});  // id 0 unused
    const double d0 = arm_start();
    const double d1 = d0 + cfg_.approach_length_m;
    const double half = cfg_.lane_width_m / 2.0;
    // The stop line sits behind the crosswalk (which starts 0.5 m outside the junction).
    const double stop_back = cfg_.crosswalk_width_m + 1.5;
    for (auto& [name, dir] : arms) {
      const Vec2 u = unit(dir), n = left_normal(u);
      Arm arm;
      arm.name = name;
      arm.direction_rad = dir;
      arm.minor = name == minor;
      arm.phase = (name == "north" || name == "south") ? 0 : 1;
      const int index = static_cast<int>(arms_.size());
      LaneInfo approach{LaneRole::kApproach, index, kInf, false, {}};
      arm.approach_lane = add_lane({u * d1 + n * half, u * d0 + n * half}, approach,
                                   map::TurnType::kStraight, cfg_.approach_length_m - stop_back);
      LaneInfo exit{LaneRole::kExit, index, kInf, false, {}};
      arm.exit_lane = add_lane({u * d0 - n * half, u * d1 - n * half}, exit);
      arms_.push_back(arm);
    }
  }

  void make_turn_connectors() {
    const double d0 = arm_start();
    const double half = cfg_.lane_width_m / 2.0;
    for (std::size_t a = 0; a < arms_.size(); ++a) {
      for (std::size_t b = 0; b < arms_.size(); ++b) {
        if (a == b) continue;
        const Vec2 ua = unit(arms_[a].direction_rad), ub = unit(arms_[b].direction_rad);
        const Vec2 p0 = ua * d0 + left_normal(ua) * half;
        const Vec2 p3 = ub * d0 - left_normal(ub) * half;
        const double turn =
            std::remainder(arms_[b].direction_rad - (arms_[a].direction_rad + pi), 2 * pi);
        map::TurnType type = map::TurnType::kStraight;
        std::vector<Vec2> centre;
        if (std::abs(turn) < 0.2) {
          centre = {p0, p3};
        } else {
          type = turn > 0 ? map::TurnType::kLeft : map::TurnType::kRight;
          centre = bezier(p0, ua * -1.0, p3, ub);
        }
        LaneInfo info{LaneRole::kInternal, static_cast<int>(a), 0.0, false, {}};
        const LaneId id = add_lane(std::move(centre), info, type);
        spec(arms_[a].approach_lane).successors.push_back(id);
        spec(id).successors.push_back(arms_[b].exit_lane);
      }
    }
  }

  void make_ring() {
    const double r = cfg_.roundabout_radius_m;
    const double d0 = arm_start();
    const double half = cfg_.lane_width_m / 2.0;
    const std::size_t n = arms_.size();
    // Arms sorted counter-clockwise by direction; ring nodes out_k < in_k < out_{k+1}.
    std::vector<std::size_t> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = i;
    auto ccw_angle = [&](std::size_t i) {
      double a = arms_[i].direction_rad;
      while (a < 0) a += 2 * pi;
      return a;
    };
    std::sort(order.begin(), order.end(),
              [&](auto x, auto y) { return ccw_angle(x) < ccw_angle(y); });
    std::vector<LaneId> passing(n), onward(n), entries(n), exits(n);
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t arm = order[k], next = order[(k + 1) % n];
      const double theta = ccw_angle(arm);
      double theta_next = ccw_angle(next);
      if (theta_next <= theta) theta_next += 2 * pi;
      const int a = static_cast<int>(arm);
      // Past arm k's axis: from its exit point to its entry point.
      passing[k] = add_lane(arc(r, theta - kRingJoinAngleRad, theta + kRingJoinAngleRad),
                            {LaneRole::kInternal, a, 0.0, false, {}}, map::TurnType::kLeft);
      // From arm k's entry point to the next arm's exit point.
      onward[k] = add_lane(arc(r, theta + kRingJoinAngleRad, theta_next - kRingJoinAngleRad),
                           {LaneRole::kInternal, a, 0.0, false, {}}, map::TurnType::kLeft);
      const Vec2 u = unit(theta), nn = left_normal(u);
      const double in = theta + kRingJoinAngleRad, out = theta - kRingJoinAngleRad;
      entries[k] =
          add_lane(bezier(u * d0 + nn * half, u * -1.0, unit(in) * r, left_normal(unit(in))),
                   {LaneRole::kInternal, a, 0.0, true, {}}, map::TurnType::kRight);
      exits[k] = add_lane(bezier(unit(out) * r, left_normal(unit(out)), u * d0 - nn * half, u),
                          {LaneRole::kInternal, a, 0.0, false, {}}, map::TurnType::kRight);
    }
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t kn = (k + 1) % n;
      spec(arms_[order[k]].approach_lane).successors.push_back(entries[k]);
      spec(entries[k]).successors.push_back(onward[k]);
      spec(passing[k]).successors.push_back(onward[k]);
      spec(onward[k]).successors = {exits[kn], passing[kn]};
      spec(exits[k]).successors.push_back(arms_[order[k]].exit_lane);
    }
    if (cfg_.island_height_m > 0.0) {
      const double island = r - half - 1.0;
      std::vector<Point2> poly;
      for (int i = 0; i < 24; ++i) {
        const double a = 2 * pi * i / 24;
        poly.push_back({island * std::cos(a), island * std::sin(a)});
      }
      occluders_.push_back({next_occluder_id(), poly, cfg_.island_height_m});
    }
  }

  void make_crosswalks() {
    const double dc = arm_start() + 0.5 + cfg_.crosswalk_width_m / 2.0;
    const double reach = road_half_width() + 2.5;
    for (const Arm& arm : arms_) {
      const Vec2 u = unit(arm.direction_rad), n = left_normal(u);
      const auto id = static_cast<map::CrosswalkId>(crosswalks_.size()) + 1;
      crosswalks_.push_back(
          {id, to_points({u * dc + n * reach, u * dc - n * reach}), cfg_.crosswalk_width_m});
    }
  }

  map::OccluderId next_occluder_id() { return static_cast<map::OccluderId>(occluders_.size()) + 1; }

  double draw_height() {
    std::uniform_real_distribution<double> h(cfg_.building_min_height_m,
                                             cfg_.building_max_height_m);
    return h(rng_);
  }

  // A square building in the quadrant spanned by unit directions u1, u2 (perpendicular),
  // whose inner corner is `inner1` along u1 and `inner2` along u2 from the centre.
  void add_building(Vec2 u1, Vec2 u2, double inner1, double inner2) {
    const double s = cfg_.building_size_m;
    const Vec2 c = u1 * inner1 + u2 * inner2;
    occluders_.push_back({next_occluder_id(),
                          to_points({c, c + u1 * s, c + u1 * s + u2 * s, c + u2 * s}),
                          draw_height()});
  }

  void make_buildings_and_corners() {
    const double edge = road_half_width();
    const double inner_straight = edge + cfg_.building_setback_m;
    const double kerb = edge + 1.5;
    auto corner = [&](std::string name, Vec2 p) {
      corners_.push_back({std::move(name), p.x, p.y, std::atan2(-p.y, -p.x)});
    };
    const Vec2 e{1, 0}, n{0, 1}, w{-1, 0}, s{0, -1};
    if (cfg_.kind == LayoutKind::kRoundabout) {
      const double ring_edge = cfg_.roundabout_radius_m + cfg_.lane_width_m / 2.0;
      const double inner =
          std::max(inner_straight, (ring_edge + cfg_.building_setback_m) / std::sqrt(2.0));
      const double post = (ring_edge + 2.0) / std::sqrt(2.0);
      for (auto [u1, u2, name] :
           {std::tuple{e, n, "ne"}, {n, w, "nw"}, {w, s, "sw"}, {s, e, "se"}}) {
        add_building(u1, u2, inner, inner);
        corner(name, (u1 + u2) * post);
      }
      return;
    }
    if (cfg_.kind == LayoutKind::kCrossroad) {
      for (auto [u1, u2, name] :
           {std::tuple{e, n, "ne"}, {n, w, "nw"}, {w, s, "sw"}, {s, e, "se"}}) {
        add_building(u1, u2, inner_straight, inner_straight);
        corner(name, (u1 + u2) * kerb);
      }
      return;
    }
    // T-junction: corner buildings either side of the minor road (south) and a row of two
    // buildings along the north side of the major road, with a 4 m alley between them.
    add_building(w, s, inner_straight, inner_straight);
    add_building(s, e, inner_straight, inner_straight);
    add_building(e, n, 2.0, inner_straight);
    add_building(n, w, inner_straight, 2.0);
    corner("sw", (w + s) * kerb);
    corner("se", (s + e) * kerb);
    corner("n", n * kerb);
  }

  void make_parked_cars() {
    if (cfg_.parked_cars == 0) return;
    const double lateral = road_half_width() + 1.0;
    // Kerb slots from 35 m behind the junction to 10 m before the map edge.
    const double near = arm_start() + 35.0;
    const double far = arm_start() + cfg_.approach_length_m - 10.0;
    std::uniform_real_distribution<double> along(near, far);
    for (int i = 0; i < cfg_.parked_cars; ++i) {
      const Arm& arm = arms_[static_cast<std::size_t>(i) % arms_.size()];
      const Vec2 u = unit(arm.direction_rad), n = left_normal(u);
      const Vec2 c = u * along(rng_) + n * lateral;
      const Vec2 hl = u * (kParkedCarLengthM / 2), hw = n * (kParkedCarWidthM / 2);
      occluders_.push_back({next_occluder_id(),
                            to_points({c - hl - hw, c + hl - hw, c + hl + hw, c - hl + hw}),
                            kParkedCarHeightM});
    }
  }

  void compute_geometry_facts(Layout& layout) const {
    double extent = 0.0;
    for (const map::Lane& lane : layout.graph.lanes()) {
      LaneInfo& info = layout.lane_info[static_cast<std::size_t>(lane.id)];
      info.min_radius_m = min_radius(lane.centre.points());
      for (const Point2& p : lane.centre.points())
        extent = std::max(extent, std::hypot(p.x_m, p.y_m));
      for (const map::Crosswalk& cw : layout.graph.crosswalks()) {
        for (const SegmentHit& hit : crossings(lane.centre, cw.centre)) {
          layout.crosswalk_crossings.push_back({lane.id, cw.id, hit.s_a, hit.s_b});
        }
      }
    }
    layout.extent_m = extent;
  }

  bool yields(const Layout& layout, const LaneInfo& a, const map::Lane& la, const LaneInfo& b,
              const map::Lane& lb) const {
    switch (cfg_.kind) {
      case LayoutKind::kRoundabout:
        return a.roundabout_entry && !b.roundabout_entry;
      case LayoutKind::kTJunction: {
        const bool a_minor = layout.arms[static_cast<std::size_t>(a.arm)].minor;
        const bool b_minor = layout.arms[static_cast<std::size_t>(b.arm)].minor;
        if (a_minor != b_minor) return a_minor;
        return la.turn == map::TurnType::kLeft && lb.turn != map::TurnType::kLeft;
      }
      case LayoutKind::kCrossroad:
        if (cfg_.control == JunctionControl::kAllWayStop) return false;
        if (layout.arms[static_cast<std::size_t>(a.arm)].phase !=
            layout.arms[static_cast<std::size_t>(b.arm)].phase) {
          return false;  // separated by the signal
        }
        return la.turn == map::TurnType::kLeft && lb.turn != map::TurnType::kLeft;
    }
    return false;
  }

  void compute_conflicts(Layout& layout) const {
    const auto& lanes = layout.graph.lanes();
    auto shares = [](const std::vector<LaneId>& x, const std::vector<LaneId>& y) {
      return std::any_of(x.begin(), x.end(),
                         [&](LaneId id) { return std::find(y.begin(), y.end(), id) != y.end(); });
    };
    const double zone_half_width = cfg_.lane_width_m / 2.0 + kVehicleWidthM / 2.0;
    for (const map::Lane& la : lanes) {
      LaneInfo& a = layout.lane_info[static_cast<std::size_t>(la.id)];
      if (a.role != LaneRole::kInternal) continue;
      for (const map::Lane& lb : lanes) {
        const LaneInfo& b = layout.lane_info[static_cast<std::size_t>(lb.id)];
        if (lb.id == la.id || b.role != LaneRole::kInternal) continue;
        const bool merge = shares(la.successors, lb.successors);
        const bool diverge = shares(la.predecessors, lb.predecessors);
        const bool yield = yields(layout, a, la, b, lb);
        // Closer than this, boxes on the two lanes can touch (widths plus overhangs).
        const double clearance =
            kVehicleWidthM + box_overhang(a.min_radius_m) + box_overhang(b.min_radius_m);
        if (merge) {
          a.conflicts.push_back({lb.id, ConflictKind::kMerge, la.centre.length_m(),
                                 lb.centre.length_m(), cfg_.lane_width_m, yield});
        }
        if (diverge) {
          a.conflicts.push_back({lb.id, ConflictKind::kDiverge, 0.0, 0.0,
                                 shared_start_length(la.centre, lb.centre, clearance), false});
        }
        if (merge || diverge) continue;
        // Consecutive lanes touch where one continues into the other: not a conflict.
        if (shares(la.successors, {lb.id}) || shares(lb.successors, {la.id})) continue;
        // A proper crossing, or paths that come closer than a vehicle width.
        const auto hits = crossings(la.centre, lb.centre);
        if (!hits.empty()) {
          const SegmentHit& h = hits.front();
          const double half = std::min(3.0 * zone_half_width,
                                       zone_half_width / std::max(std::sin(h.angle_rad), 0.3));
          a.conflicts.push_back({lb.id, ConflictKind::kCrossing, h.s_a, h.s_b, half, yield});
          continue;
        }
        const auto near_a = close_stretch(la.centre, lb.centre, clearance);
        const auto near_b = close_stretch(lb.centre, la.centre, clearance);
        if (near_a && near_b) {
          a.conflicts.push_back({lb.id, ConflictKind::kCrossing, near_a->mid_s, near_b->mid_s,
                                 std::max(near_a->half_m, near_b->half_m), yield});
        }
      }
    }
  }

  const LayoutConfig& cfg_;
  std::mt19937_64 rng_;
  std::vector<map::LaneSpec> lanes_;
  std::vector<LaneInfo> info_;
  std::vector<Arm> arms_;
  std::vector<map::CrosswalkSpec> crosswalks_;
  std::vector<map::Occluder> occluders_;
  std::vector<CornerPose> corners_;
};

}  // namespace

int Layout::arm_index(std::string_view name) const {
  for (std::size_t i = 0; i < arms.size(); ++i) {
    if (arms[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

std::vector<LaneId> Layout::route(int from, int to) const {
  if (from < 0 || to < 0 || from == to || static_cast<std::size_t>(from) >= arms.size() ||
      static_cast<std::size_t>(to) >= arms.size()) {
    return {};
  }
  // Breadth-first over successors from the approach lane to the exit lane (shortest in
  // lane count, which on a roundabout is going round once).
  const LaneId start = arms[static_cast<std::size_t>(from)].approach_lane;
  const LaneId goal = arms[static_cast<std::size_t>(to)].exit_lane;
  std::vector<LaneId> parent(lane_info.size(), 0);
  std::deque<LaneId> queue{start};
  parent[static_cast<std::size_t>(start)] = start;
  while (!queue.empty()) {
    const LaneId id = queue.front();
    queue.pop_front();
    if (id == goal) break;
    for (LaneId next : graph.lane(id)->successors) {
      if (parent[static_cast<std::size_t>(next)] != 0) continue;
      if (info(next).role == LaneRole::kExit && next != goal) continue;
      parent[static_cast<std::size_t>(next)] = id;
      queue.push_back(next);
    }
  }
  if (parent[static_cast<std::size_t>(goal)] == 0) return {};
  std::vector<LaneId> path;
  for (LaneId id = goal; id != start; id = parent[static_cast<std::size_t>(id)]) path.push_back(id);
  std::reverse(path.begin(), path.end());
  return path;
}

std::vector<int> Layout::destinations(int from) const {
  std::vector<int> out;
  for (std::size_t to = 0; to < arms.size(); ++to) {
    if (static_cast<int>(to) != from && !route(from, static_cast<int>(to)).empty()) {
      out.push_back(static_cast<int>(to));
    }
  }
  return out;
}

LayoutResult build_layout(const LayoutConfig& config, std::uint64_t seed) {
  return Builder(config, seed).build();
}

SignalState signal_state(const SignalPlan& plan, int phase, double t_s) {
  const double half = plan.green_s + plan.yellow_s + plan.all_red_s;
  double p = std::fmod(t_s + plan.offset_s, plan.cycle_s());
  if (p < 0) p += plan.cycle_s();
  if (phase != 0) p = std::fmod(p + half, plan.cycle_s());
  if (p < plan.green_s) return SignalState::kGreen;
  if (p < plan.green_s + plan.yellow_s) return SignalState::kYellow;
  return SignalState::kRed;
}

}  // namespace cooperrisk::sim
