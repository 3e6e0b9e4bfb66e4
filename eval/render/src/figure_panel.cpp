// The map panel of one step: heatmap cells, then the overlays (risk_figure.hpp).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "cooperrisk/eval/risk_figure.hpp"
#include "cooperrisk/risk/risk_map_builder.hpp"

namespace cooperrisk::eval {
namespace {

constexpr Rgb kWhite{255, 255, 255};
constexpr Rgb kOccluder{125, 135, 145};
constexpr Rgb kLaneLine{200, 205, 215};
constexpr Rgb kMode{90, 220, 255};
constexpr Rgb kGroundTruthBox{120, 255, 140};
constexpr Rgb kFusedBox{255, 205, 60};
constexpr Rgb kEgoOutline{20, 20, 20};

// World frame -> ego frame -> panel pixels.
class PanelTransform {
 public:
  PanelTransform(const msg::RiskMap& map, const msg::Pose3& ego_pose, int pixels_per_cell)
      : map_(map),
        pose_(ego_pose),
        ppc_(pixels_per_cell),
        cos_(std::cos(ego_pose.yaw_rad)),
        sin_(std::sin(ego_pose.yaw_rad)) {}
  [[nodiscard]] PixelPoint ego(double x_m, double y_m) const {
    return panel_pixel(map_, ppc_, x_m, y_m);
  }
  [[nodiscard]] PixelPoint world(double x_m, double y_m) const {
    const double dx = x_m - pose_.x_m;
    const double dy = y_m - pose_.y_m;
    return ego(cos_ * dx + sin_ * dy, -sin_ * dx + cos_ * dy);
  }
  [[nodiscard]] std::vector<PixelPoint> world(const std::vector<map::Point2>& points) const {
    std::vector<PixelPoint> out;
    out.reserve(points.size());
    for (const map::Point2& p : points) out.push_back(world(p.x_m, p.y_m));
    return out;
  }
  /// Pixels per metre.
  [[nodiscard]] double scale() const { return ppc_ / map_.cell_size_m; }
  [[nodiscard]] double ego_yaw() const { return pose_.yaw_rad; }

 private:
  const msg::RiskMap& map_;
  msg::Pose3 pose_;
  int ppc_;
  double cos_, sin_;
};

void draw_cells(Raster& panel, const std::vector<double>& cells, std::size_t step,
                const msg::RiskMap& map, const ColourScale& scale, int ppc) {
  const std::size_t plane = static_cast<std::size_t>(map.rows) * map.cols;
  for (std::uint32_t row = 0; row < map.rows; ++row) {
    const int y0 = static_cast<int>(map.rows - 1 - row) * ppc;
    for (std::uint32_t col = 0; col < map.cols; ++col) {
      const double v = cells[step * plane + static_cast<std::size_t>(row) * map.cols + col];
      const int x0 = static_cast<int>(col) * ppc;
      panel.fill_block(x0, y0, x0 + ppc, y0 + ppc, scale.colour(v));
    }
  }
}

// Lane areas go through one mask so that overlapping lanes (junctions) get one veil.
void draw_lane_map(Raster& panel, const map::LaneGraph& lanes, const PanelTransform& to) {
  for (const map::Occluder& o : lanes.occluders()) {
    panel.fill_polygon(to.world(o.polygon), kOccluder, 0.6);
  }
  Raster mask(panel.width(), panel.height());
  for (const map::Lane& lane : lanes.lanes()) {
    mask.stroke_polyline(to.world(lane.centre.points()), lane.width_m * to.scale(), kWhite);
  }
  for (int y = 0; y < panel.height(); ++y) {
    for (int x = 0; x < panel.width(); ++x) {
      if (mask.at(x, y).r != 0) panel.blend(x, y, kWhite, 0.10);
    }
  }
  const double line = std::max(1.0, to.scale() * 0.15);
  for (const map::Lane& lane : lanes.lanes()) {
    panel.stroke_polyline(to.world(lane.centre.points()), line, kLaneLine, 0.45);
  }
  for (const map::Crosswalk& cw : lanes.crosswalks()) {
    panel.stroke_polyline(to.world(cw.centre.points()), cw.width_m * to.scale(), kWhite, 0.22);
  }
}

struct ModePoint {
  double x_m = 0.0, y_m = 0.0;
  double sigma_x_m = 0.0, sigma_y_m = 0.0, rho = 0.0;
};

// The mode at time t: linear between the current position (t = 0, no spread) and the
// predicted steps; held after the last step.
ModePoint mode_at(const msg::PredictedMode& mode, double x0, double y0, double t) {
  ModePoint before{x0, y0};
  double t_before = 0.0;
  for (const msg::PredictedStep& s : mode.steps) {
    const ModePoint here{s.x_m, s.y_m, s.sigma_x_m, s.sigma_y_m, s.rho};
    if (s.t_s >= t) {
      if (s.t_s - t_before <= 1e-9) return here;
      const double f = std::clamp((t - t_before) / (s.t_s - t_before), 0.0, 1.0);
      const auto lerp = [f](double a, double b) { return a + f * (b - a); };
      return {lerp(before.x_m, here.x_m), lerp(before.y_m, here.y_m),
              lerp(before.sigma_x_m, here.sigma_x_m), lerp(before.sigma_y_m, here.sigma_y_m),
              lerp(before.rho, here.rho)};
    }
    before = here;
    t_before = s.t_s;
  }
  return before;
}

// The 1-sigma ellipse: the unit circle through the Cholesky factor of the covariance.
std::vector<PixelPoint> sigma_ellipse(const ModePoint& p, const PanelTransform& to) {
  constexpr int kPoints = 40;
  const double rho = std::clamp(p.rho, -0.999, 0.999);
  std::vector<PixelPoint> out;
  for (int k = 0; k < kPoints; ++k) {
    const double a = 2.0 * std::numbers::pi * k / kPoints;
    const double u = std::cos(a);
    const double v = std::sin(a);
    out.push_back(to.ego(p.x_m + p.sigma_x_m * u,
                         p.y_m + p.sigma_y_m * (rho * u + std::sqrt(1.0 - rho * rho) * v)));
  }
  return out;
}

void draw_modes(Raster& panel, const RiskFigureScene& scene, double t, const PanelTransform& to,
                int ppc) {
  for (const msg::ObjectPrediction& object : scene.predictions.objects) {
    const auto input = std::find_if(scene.objects.begin(), scene.objects.end(),
                                    [&](const auto& o) { return o.track_id == object.track_id; });
    std::vector<const msg::PredictedMode*> modes;
    for (const msg::PredictedMode& m : object.modes) {
      if (!m.steps.empty()) modes.push_back(&m);
    }
    // Light modes first, so the likely ones stay on top.
    std::sort(modes.begin(), modes.end(),
              [](const auto* a, const auto* b) { return a->weight < b->weight; });
    for (const msg::PredictedMode* mode : modes) {
      const double w = std::clamp(mode->weight, 0.0, 1.0);
      const double x0 = input != scene.objects.end() ? input->box.x_m : mode->steps[0].x_m;
      const double y0 = input != scene.objects.end() ? input->box.y_m : mode->steps[0].y_m;
      std::vector<PixelPoint> path = {to.ego(x0, y0)};
      for (const msg::PredictedStep& s : mode->steps) path.push_back(to.ego(s.x_m, s.y_m));
      const double alpha = 0.3 + 0.65 * w;
      panel.stroke_polyline(path, std::max(1.0, ppc * (0.3 + 0.7 * w)), kMode, alpha);
      const ModePoint now = mode_at(*mode, x0, y0, t);
      if (now.sigma_x_m > 0.0 && now.sigma_y_m > 0.0) {
        panel.stroke_polyline(sigma_ellipse(now, to), 1.0, kMode, alpha, true);
      }
      panel.fill_circle(to.ego(now.x_m, now.y_m), std::max(1.5, ppc * 0.7), kMode, alpha);
    }
  }
}

// A box outline with a line from its centre to the middle of its front edge.
void draw_box(Raster& panel, const PanelTransform& to, double x_m, double y_m, double length_m,
              double width_m, double yaw_rad, double line, Rgb colour) {
  const PixelPoint c = to.ego(x_m, y_m);
  const double s = to.scale();
  panel.stroke_rotated_rect(c, length_m * s, width_m * s, yaw_rad, line, colour);
  const PixelPoint front{c.x + std::cos(yaw_rad) * length_m * s / 2.0,
                         c.y - std::sin(yaw_rad) * length_m * s / 2.0};
  const std::vector<PixelPoint> heading = {c, front};
  panel.stroke_polyline(heading, line, colour);
}

void draw_objects(Raster& panel, const RiskFigureScene& scene, const PanelTransform& to, int ppc) {
  const Rgb colour = scene.object_source == ObjectSource::kFused ? kFusedBox : kGroundTruthBox;
  const double line = std::max(1.0, ppc * 0.4);
  for (const msg::TrackedObject& o : scene.objects) {
    draw_box(panel, to, o.box.x_m, o.box.y_m, std::max(o.box.length_m, 0.3),
             std::max(o.box.width_m, 0.3), o.box.yaw_rad, line, colour);
  }
  if (scene.ego) {
    const PixelPoint c = to.ego(0.0, 0.0);
    const double s = to.scale();
    panel.fill_rotated_rect(c, scene.ego->length_m * s, scene.ego->width_m * s, 0.0, kWhite, 0.9);
    draw_box(panel, to, 0.0, 0.0, scene.ego->length_m, scene.ego->width_m, 0.0, line, kEgoOutline);
  }
}

}  // namespace

PixelPoint panel_pixel(const msg::RiskMap& map, int pixels_per_cell, double x_m, double y_m) {
  const double per_m = pixels_per_cell / map.cell_size_m;
  return {(x_m - map.origin_x_m) * per_m,
          (static_cast<double>(map.rows) * map.cell_size_m - (y_m - map.origin_y_m)) * per_m};
}

Raster render_map_panel(const RiskFigureScene& scene, std::size_t step, const FigureStyle& style) {
  const int ppc = std::max(style.pixels_per_cell, 1);
  const msg::RiskMap& map = scene.map;
  Raster panel(static_cast<int>(map.cols) * ppc, static_cast<int>(map.rows) * ppc);
  const std::vector<double> cells = risk::decode_cells(map);
  if (step >= map.step_times_s.size() || cells.size() != map.declared_cells()) return panel;
  draw_cells(panel, cells, step, map, figure_scale(scene, style), ppc);
  const PanelTransform to(map, scene.ego_pose, ppc);
  if (scene.lanes != nullptr) draw_lane_map(panel, *scene.lanes, to);
  draw_modes(panel, scene, map.step_times_s[step], to, ppc);
  draw_objects(panel, scene, to, ppc);
  return panel;
}

}  // namespace cooperrisk::eval
