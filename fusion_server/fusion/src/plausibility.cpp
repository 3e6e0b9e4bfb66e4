#include "cooperrisk/fusion/plausibility.hpp"

#include <algorithm>
#include <cmath>

#include "config_checks.hpp"
#include "cooperrisk/geometry/transform.hpp"

namespace cooperrisk::fusion {
namespace {

using geometry::Vec2;

double distance(const Vec2& a, const Vec2& b) { return std::hypot(a.x - b.x, a.y - b.y); }

double point_segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab{b.x - a.x, b.y - a.y};
  const double length2 = ab.x * ab.x + ab.y * ab.y;
  if (length2 == 0.0) return distance(p, a);
  const double t = std::clamp(((p.x - a.x) * ab.x + (p.y - a.y) * ab.y) / length2, 0.0, 1.0);
  return distance(p, {a.x + t * ab.x, a.y + t * ab.y});
}

bool segments_cross(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const auto side = [](const Vec2& p, const Vec2& q, const Vec2& r) {
    return geometry::cross({q.x - p.x, q.y - p.y}, {r.x - p.x, r.y - p.y});
  };
  const double d1 = side(c, d, a), d2 = side(c, d, b), d3 = side(a, b, c), d4 = side(a, b, d);
  return ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0)) &&
         ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0));
}

/// A polygon with a circle around it (centre: the vertices' mean; radius: the farthest
/// vertex), so that most sight lines are cleared by one point-segment distance.
struct Shape {
  geometry::Polygon polygon;
  Vec2 centre;
  double radius = 0.0;
};

Shape shape_of(geometry::Polygon polygon) {
  Shape shape;
  for (const Vec2& v : polygon) {
    shape.centre.x += v.x / static_cast<double>(polygon.size());
    shape.centre.y += v.y / static_cast<double>(polygon.size());
  }
  for (const Vec2& v : polygon) shape.radius = std::max(shape.radius, distance(v, shape.centre));
  shape.polygon = std::move(polygon);
  return shape;
}

/// True when the shape comes within `margin` of the segment a-b (or holds an end).
bool blocks(const Shape& shape, const Vec2& a, const Vec2& b, double margin) {
  const geometry::Polygon& polygon = shape.polygon;
  if (polygon.empty()) return false;
  // The polygon lies inside its circle: a segment farther than radius + margin from
  // the centre is farther than margin from the polygon (and holds no end inside it).
  if (point_segment_distance(shape.centre, a, b) > shape.radius + margin) return false;
  if (geometry::contains(polygon, a) || geometry::contains(polygon, b)) return true;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Vec2& p = polygon[i];
    const Vec2& q = polygon[(i + 1) % polygon.size()];
    if (segment_distance(a, b, p, q) <= margin) return true;
  }
  return false;
}

/// One source's detections in the world (BEV), and its sensor's position.
struct WorldView {
  Vec2 sensor;
  double range_m = 0.0;
  std::int64_t stamp_ns = 0;
  std::vector<Vec2> centres;
  std::vector<Shape> footprints;
};

WorldView world_view(const PlausibilitySource& source) {
  WorldView v;
  const SourceFrame& f = *source.frame;
  v.sensor = {f.sensor_pose.x_m, f.sensor_pose.y_m};
  v.range_m = source.sensor_range_m;
  v.stamp_ns = f.capture_stamp_ns;
  const geometry::Transform3 world_from_sensor = geometry::to_transform(f.sensor_pose);
  for (const msg::Detection& d : f.detections) {
    const msg::Box3 box = geometry::box_to_parent(d.box, world_from_sensor);
    v.centres.push_back({box.x_m, box.y_m});
    v.footprints.push_back(shape_of(geometry::box_polygon(box)));
  }
  return v;
}

std::string problem(const char* key, double value, const char* expected) {
  return detail::config_problem("plausibility", key, value, expected);
}

}  // namespace

std::optional<std::string> validate(const PlausibilityConfig& c) {
  using detail::non_negative_finite;
  using detail::positive_finite;
  if (!(c.clear_range_fraction > 0.0 && c.clear_range_fraction <= 1.0)) {
    return problem("clear_range_fraction", c.clear_range_fraction, "in (0, 1]");
  }
  if (!non_negative_finite(c.min_witness_distance_m)) {
    return problem("min_witness_distance_m", c.min_witness_distance_m, "finite and >= 0");
  }
  if (!positive_finite(c.match_radius_m)) {
    return problem("match_radius_m", c.match_radius_m, "finite and > 0");
  }
  if (!non_negative_finite(c.sight_margin_m)) {
    return problem("sight_margin_m", c.sight_margin_m, "finite and >= 0");
  }
  if (!non_negative_finite(c.max_stamp_gap_s)) {
    return problem("max_stamp_gap_s", c.max_stamp_gap_s, "finite and >= 0");
  }
  if (c.min_contradictions < 1) {
    return problem("min_contradictions", c.min_contradictions, ">= 1");
  }
  if (!detail::in_range(c.flagged_score_factor, 0.0, 1.0)) {
    return problem("flagged_score_factor", c.flagged_score_factor, "in [0, 1]");
  }
  return std::nullopt;
}

double segment_distance(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  if (segments_cross(a, b, c, d)) return 0.0;
  return std::min({point_segment_distance(a, c, d), point_segment_distance(b, c, d),
                   point_segment_distance(c, a, b), point_segment_distance(d, a, b)});
}

PlausibilityVerdict check_plausibility(const PlausibilityConfig& config,
                                       std::span<const PlausibilitySource> sources,
                                       std::span<const geometry::Polygon> blockers) {
  PlausibilityVerdict verdict;
  std::vector<WorldView> views;
  views.reserve(sources.size());
  for (const PlausibilitySource& s : sources) {
    views.push_back(world_view(s));
    verdict.flagged.emplace_back(s.frame->detections.size(), false);
  }
  if (!config.enabled) return verdict;
  std::vector<Shape> static_blockers;
  for (const geometry::Polygon& b : blockers) static_blockers.push_back(shape_of(b));
  const auto max_gap_ns = static_cast<std::int64_t>(std::llround(config.max_stamp_gap_s * 1e9));

  // True when a box other than the claimed object (anything within match_radius_m of
  // it) or a static blocker comes within the margin of the sight line.
  const auto view_blocked = [&](const Vec2& from, const Vec2& to) {
    for (const Shape& b : static_blockers) {
      if (blocks(b, from, to, config.sight_margin_m)) return true;
    }
    for (const WorldView& v : views) {
      for (std::size_t k = 0; k < v.centres.size(); ++k) {
        if (distance(v.centres[k], to) <= config.match_radius_m) continue;
        if (blocks(v.footprints[k], from, to, config.sight_margin_m)) return true;
      }
    }
    return false;
  };

  for (std::size_t a = 0; a < views.size(); ++a) {
    for (std::size_t i = 0; i < views[a].centres.size(); ++i) {
      const Vec2& claim = views[a].centres[i];
      std::uint32_t contradictions = 0;
      bool confirmed = false;
      bool judged = false;
      for (std::size_t w = 0; w < views.size() && !confirmed; ++w) {
        const WorldView& witness = views[w];
        if (w == a || sources[w].frame->agent_id == sources[a].frame->agent_id) continue;
        if (std::llabs(witness.stamp_ns - views[a].stamp_ns) > max_gap_ns) continue;
        const double r = distance(witness.sensor, claim);
        // NaN ranges or positions fail here: such a witness judges nothing.
        if (!(r >= config.min_witness_distance_m &&
              r <= config.clear_range_fraction * witness.range_m)) {
          continue;
        }
        if (view_blocked(witness.sensor, claim)) continue;
        judged = true;
        const bool sees_it = std::any_of(witness.centres.begin(), witness.centres.end(),
                                         [&](const Vec2& c) {
                                           return distance(c, claim) <= config.match_radius_m;
                                         });
        if (sees_it) {
          confirmed = true;
        } else {
          ++contradictions;
        }
      }
      if (judged) ++verdict.witnessed;
      if (!confirmed && contradictions >= config.min_contradictions) {
        verdict.flagged[a][i] = true;
        ++verdict.flagged_count;
      }
    }
  }
  return verdict;
}

}  // namespace cooperrisk::fusion
