// The three-panel figure of the demo (figure3_panel.hpp): map panels from
// render_map_panel, overlays, captions, legends and a colour bar.
#include "cooperrisk/eval/figure3_panel.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cooperrisk/eval/bitmap_font.hpp"

namespace cooperrisk::eval {
namespace {

constexpr Rgb kBackground{24, 24, 28};
constexpr Rgb kText{235, 235, 235};
constexpr Rgb kDimText{170, 170, 180};
constexpr Rgb kTruthBox{190, 190, 195};
constexpr Rgb kFusedBox{255, 205, 60};  // as risk_figure's fused boxes
constexpr Rgb kMode{90, 220, 255};      // as risk_figure's modes
constexpr Rgb kEgo{255, 255, 255};
constexpr int kMargin = 10;
constexpr int kScale = 2;  // text
constexpr int kLineHeight = (kGlyphHeight + 4) * kScale;

constexpr std::array<Rgb, 6> kAgentColours = {Rgb{80, 200, 255},  Rgb{255, 110, 200},
                                              Rgb{140, 255, 120}, Rgb{255, 160, 60},
                                              Rgb{200, 160, 255}, Rgb{255, 255, 120}};
constexpr std::array<Rgb, 4> kPlanColours = {Rgb{0, 235, 255}, Rgb{255, 60, 220},
                                             Rgb{140, 255, 120}, Rgb{255, 255, 255}};

enum class Swatch { kBox, kLine, kFill };
struct LegendEntry {
  Rgb colour;
  Swatch swatch;
  std::string label;
};

std::string fixed1(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f", v);
  return buffer;
}

double step_time(const Figure3Scene& scene) {
  const auto& steps = scene.risk.map.step_times_s;
  return scene.step < steps.size() ? steps[scene.step] : 0.0;
}

std::vector<LegendEntry> legend_a(const Figure3Scene& scene) {
  std::vector<LegendEntry> e = {{kTruthBox, Swatch::kBox, "ground truth"}};
  for (std::size_t i = 0; i < scene.detections.size(); ++i) {
    e.push_back({agent_colour(i), Swatch::kBox,
                 "detections of " + scene.detections[i].agent_id + " (" +
                     std::to_string(scene.detections[i].boxes.size()) + ")"});
  }
  if (scene.risk.ego) e.push_back({kEgo, Swatch::kFill, "ego " + scene.risk.ego_id});
  return e;
}

std::vector<LegendEntry> legend_b(const Figure3Scene& scene, const FigureStyle& style) {
  const bool fused = scene.risk.object_source == ObjectSource::kFused;
  return {{kFusedBox, Swatch::kBox, fused ? "fused objects" : "ground-truth objects"},
          {kMode, Swatch::kLine, "predicted modes (width: weight)"},
          {ramp_colour(0.8), Swatch::kFill, figure_scale(scene.risk, style).description()}};
}

std::vector<LegendEntry> legend_c(const Figure3Scene& scene) {
  std::vector<LegendEntry> e;
  for (std::size_t i = 0; i < scene.plans.size(); ++i) {
    e.push_back({plan_colour(i), Swatch::kLine, scene.plans[i].label + " plan"});
  }
  e.push_back({kFusedBox, Swatch::kBox, "fused objects"});
  return e;
}

void draw_legend(Raster& r, int x, int y, const std::vector<LegendEntry>& entries) {
  const int w = 10 * kScale;
  const int h = kGlyphHeight * kScale;
  for (const LegendEntry& e : entries) {
    switch (e.swatch) {
      case Swatch::kBox:
        r.stroke_rotated_rect({x + w / 2.0, y + h / 2.0}, w - 2.0, h - 2.0, 0.0, 2.0, e.colour);
        break;
      case Swatch::kLine:
        r.fill_block(x, y + h / 2 - kScale, x + w, y + h / 2 + kScale, e.colour);
        break;
      case Swatch::kFill:
        r.fill_block(x, y, x + w, y + h, e.colour);
        break;
    }
    draw_text(r, x + w + 3 * kScale, y, e.label, kText, kScale);
    y += kLineHeight;
  }
}

void draw_colour_bar(Raster& r, int x, int y, int height, const ColourScale& scale) {
  const int bar = 12 * kScale;
  for (int row = 0; row < height; ++row) {
    r.fill_block(x, y + row, x + bar, y + row + 1, ramp_colour(1.0 - (row + 0.5) / height));
  }
  for (const ScaleTick& tick : scale.ticks()) {
    const int ty = y + static_cast<int>(std::lround((1.0 - tick.position) * (height - 1)));
    r.fill_block(x + bar, ty, x + bar + 3, ty + 1, kText);
    const int label_y =
        std::clamp(ty - kGlyphHeight * kScale / 2, y, y + height - kGlyphHeight * kScale);
    draw_text(r, x + bar + 4, label_y, tick.label, kText, kScale);
  }
}

// Box outlines in the ego frame onto a map panel.
void draw_boxes(Raster& panel, const msg::RiskMap& map, int ppc,
                const std::vector<msg::Box3>& boxes, double line, Rgb colour) {
  const double per_m = ppc / map.cell_size_m;
  for (const msg::Box3& b : boxes) {
    panel.stroke_rotated_rect(panel_pixel(map, ppc, b.x_m, b.y_m),
                              std::max(b.length_m, 0.3) * per_m, std::max(b.width_m, 0.3) * per_m,
                              b.yaw_rad, line, colour);
  }
}

Raster perception_panel(const Figure3Scene& scene, int ppc) {
  RiskFigureScene blank = scene.risk;  // the lanes and the ego on the darkest colour
  blank.map.encoding = msg::CellEncoding::kFloat32;
  blank.map.cells_u16.clear();
  blank.map.cells_f32.assign(blank.map.declared_cells(), 0.0F);
  blank.objects.clear();
  blank.predictions.objects.clear();
  FigureStyle style;
  style.pixels_per_cell = ppc;
  Raster panel = render_map_panel(blank, scene.step, style);
  draw_boxes(panel, scene.risk.map, ppc, scene.ground_truth, 1.0, kTruthBox);
  const double line = std::max(2.0, ppc * 0.6);
  for (std::size_t i = 0; i < scene.detections.size(); ++i) {
    draw_boxes(panel, scene.risk.map, ppc, scene.detections[i].boxes, line, agent_colour(i));
  }
  return panel;
}

Raster planning_panel(const Figure3Scene& scene, const FigureStyle& style) {
  RiskFigureScene s = scene.risk;
  s.predictions.objects.clear();
  Raster panel = render_map_panel(s, scene.step, style);
  const int ppc = std::max(style.pixels_per_cell, 1);
  const double width = std::max(2.0, ppc * 0.8);
  for (std::size_t i = 0; i < scene.plans.size(); ++i) {
    std::vector<PixelPoint> path;
    for (const PixelPoint& p : scene.plans[i].points_m)
      path.push_back(panel_pixel(scene.risk.map, ppc, p.x, p.y));
    if (path.empty()) continue;
    panel.stroke_polyline(path, width, plan_colour(i));
    for (const PixelPoint& p : path) panel.fill_circle(p, width * 1.1, plan_colour(i));
  }
  return panel;
}

}  // namespace

Rgb agent_colour(std::size_t index) { return kAgentColours[index % kAgentColours.size()]; }
Rgb plan_colour(std::size_t index) { return kPlanColours[index % kPlanColours.size()]; }

Figure3Layout figure3_layout(const Figure3Scene& scene, const FigureStyle& style) {
  const int ppc = std::max(style.pixels_per_cell, 1);
  Figure3Layout l;
  l.panel_width = static_cast<int>(scene.risk.map.cols) * ppc;
  l.panel_height = static_cast<int>(scene.risk.map.rows) * ppc;
  for (int k = 0; k < 3; ++k) l.panel_x[k] = kMargin + k * (l.panel_width + kMargin);
  l.colour_bar_x = kMargin + 3 * (l.panel_width + kMargin);
  l.width = l.colour_bar_x + 12 * kScale + 4 + text_width("0.000e-00", kScale) + kMargin;
  l.panel_y = kMargin + kLineHeight + kMargin + kLineHeight;  // title, gap, caption
  l.legend_y = l.panel_y + l.panel_height + kMargin;
  const std::size_t rows =
      std::max({legend_a(scene).size(), legend_b(scene, style).size(), legend_c(scene).size()});
  l.height = l.legend_y + static_cast<int>(rows) * kLineHeight + kMargin;
  return l;
}

Raster render_figure3(const Figure3Scene& scene, const FigureStyle& style) {
  const Figure3Layout l = figure3_layout(scene, style);
  const int ppc = std::max(style.pixels_per_cell, 1);
  Raster out(l.width, l.height, kBackground);
  const RiskFigureScene& r = scene.risk;
  draw_text(out, kMargin, kMargin,
            r.scenario + "   ego " + r.ego_id + "   at " + fixed1(r.time_s) + " s   predictor " +
                r.predictor,
            kText, kScale);
  const std::string at = "t + " + fixed1(step_time(scene)) + " s";
  const std::array<std::string, 3> captions = {
      "(a) detections by agent, ground truth", "(b) risk map at " + at + ", predictions",
      "(c) planned trajectories over the risk map at " + at};
  const int caption_y = l.panel_y - kLineHeight + kScale;
  for (int k = 0; k < 3; ++k)
    draw_text(out, l.panel_x[k], caption_y, captions[k], kDimText, kScale);

  out.blit(perception_panel(scene, ppc), l.panel_x[0], l.panel_y);
  out.blit(render_map_panel(r, scene.step, style), l.panel_x[1], l.panel_y);
  out.blit(planning_panel(scene, style), l.panel_x[2], l.panel_y);
  draw_colour_bar(out, l.colour_bar_x, l.panel_y, l.panel_height, figure_scale(r, style));

  draw_legend(out, l.panel_x[0], l.legend_y, legend_a(scene));
  draw_legend(out, l.panel_x[1], l.legend_y, legend_b(scene, style));
  draw_legend(out, l.panel_x[2], l.legend_y, legend_c(scene));
  return out;
}

}  // namespace cooperrisk::eval
