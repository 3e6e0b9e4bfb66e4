// Figure layout: title, panels, colour bar and legend around the map panels
// (figure_panel.cpp draws the panels).
#include "cooperrisk/eval/risk_figure.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string_view>

#include "cooperrisk/eval/bitmap_font.hpp"
#include "cooperrisk/risk/risk_map_builder.hpp"

namespace cooperrisk::eval {
namespace {

constexpr Rgb kBackground{24, 24, 28};
constexpr Rgb kText{235, 235, 235};
constexpr Rgb kDimText{170, 170, 180};
constexpr int kMargin = 8;
constexpr int kTitleScale = 2;

int label_scale(const FigureStyle& style) { return style.pixels_per_cell >= 3 ? 2 : 1; }
int line_height(int scale) { return (kGlyphHeight + 3) * scale; }

std::string fixed1(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f", v);
  return buffer;
}

std::string step_label(double t_s) { return "t = " + fixed1(t_s) + " s"; }

// Words of `text` in lines no wider than `width` pixels at `scale`.
std::vector<std::string> wrap(std::string_view text, int width, int scale) {
  std::vector<std::string> lines;
  std::string line;
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t end = std::min(text.find(' ', at), text.size());
    const std::string_view word = text.substr(at, end - at);
    const std::string candidate = line.empty() ? std::string(word) : line + " " + std::string(word);
    if (!line.empty() && text_width(candidate, scale) > width) {
      lines.push_back(line);
      line = std::string(word);
    } else {
      line = candidate;
    }
    at = end + 1;
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

struct TextBlock {
  std::vector<std::string> lines;
  int scale = 1;
  Rgb colour = kText;
  [[nodiscard]] int height() const { return static_cast<int>(lines.size()) * line_height(scale); }
};

int draw_block(Raster& r, int x, int y, const TextBlock& block) {
  for (const std::string& line : block.lines) {
    draw_text(r, x, y, line, block.colour, block.scale);
    y += line_height(block.scale);
  }
  return y;
}

TextBlock title_block(const RiskFigureScene& scene, std::string_view extra, int width) {
  const std::string title = scene.scenario + "   ego " + scene.ego_id + "   at " +
                            fixed1(scene.time_s) + " s   predictor " + scene.predictor +
                            (extra.empty() ? "" : "   " + std::string(extra));
  return {wrap(title, width, kTitleScale), kTitleScale, kText};
}

TextBlock legend_block(const RiskFigureScene& scene, const FigureStyle& style, int width) {
  const ColourScale scale = figure_scale(scene, style);
  std::size_t modes = 0;
  for (const auto& o : scene.predictions.objects) modes += o.modes.size();
  const bool fused = scene.object_source == ObjectSource::kFused;
  const std::string boxes = std::string(fused ? "amber" : "green") +
                            " boxes: " + std::to_string(scene.objects.size()) + " " +
                            (fused ? "fused" : "ground truth") + " objects.";
  const std::string text =
      (scene.ego ? "White box: the ego. " : "Scene frame (no ego vehicle). ") + boxes +
      " Cyan: " + std::to_string(modes) +
      " predicted modes (mean path; width and opacity by weight; dot and 1-sigma ellipse at "
      "t). Grey: lanes, crosswalks, occluders. Ego frame: x forward to the right, y left up; " +
      format_value(scene.map.cell_size_m) + " m cells. " + scale.description() + ".";
  return {wrap(text, width, label_scale(style)), label_scale(style), kDimText};
}

int colour_bar_width(const FigureStyle& style) {
  const int s = label_scale(style);
  return 12 * s + 4 + text_width("0.000e-00", s) + kMargin;
}

// A vertical bar of `height` px with its ticks, top-left at (x, y).
void draw_colour_bar(Raster& r, int x, int y, int height, const ColourScale& scale,
                     const FigureStyle& style) {
  const int s = label_scale(style);
  const int bar = 12 * s;
  for (int row = 0; row < height; ++row) {
    const double t = 1.0 - (row + 0.5) / height;
    r.fill_block(x, y + row, x + bar, y + row + 1, ramp_colour(t));
  }
  for (const ScaleTick& tick : scale.ticks()) {
    const int ty = y + static_cast<int>(std::lround((1.0 - tick.position) * (height - 1)));
    r.fill_block(x + bar, ty, x + bar + 3, ty + 1, kText);
    const int label_y = std::clamp(ty - kGlyphHeight * s / 2, y, y + height - kGlyphHeight * s);
    draw_text(r, x + bar + 4, label_y, tick.label, kText, s);
  }
}

void draw_step_label(Raster& panel, double t_s, int scale) {
  const std::string label = step_label(t_s);
  const int w = text_width(label, scale) + 6 * scale;
  panel.fill_block(0, 0, w, (kGlyphHeight + 4) * scale, {0, 0, 0}, 0.55);
  draw_text(panel, 3 * scale, 2 * scale, label, kText, scale);
}

}  // namespace

ColourScale figure_scale(const RiskFigureScene& scene, const FigureStyle& style) {
  const std::vector<double> cells = risk::decode_cells(scene.map);
  ColourScale scale = log_scale_of(cells, style.decades);
  scale.kind = style.scale_kind;
  return scale;
}

Raster render_risk_step(const RiskFigureScene& scene, std::size_t step, const FigureStyle& style) {
  Raster panel = render_map_panel(scene, step, style);
  if (step < scene.map.step_times_s.size()) {
    draw_step_label(panel, scene.map.step_times_s[step], label_scale(style));
  }
  const int width = kMargin + panel.width() + kMargin + colour_bar_width(style);
  const int text_w = width - 2 * kMargin;
  const std::string extra = step < scene.map.step_times_s.size()
                                ? "step " + step_label(scene.map.step_times_s[step])
                                : "";
  const TextBlock title = title_block(scene, extra, text_w);
  const TextBlock legend = legend_block(scene, style, text_w);
  const int panel_y = kMargin + title.height() + kMargin;
  const int height = panel_y + panel.height() + kMargin + legend.height() + kMargin;
  Raster out(width, height, kBackground);
  draw_block(out, kMargin, kMargin, title);
  out.blit(panel, kMargin, panel_y);
  draw_colour_bar(out, kMargin + panel.width() + kMargin, panel_y, panel.height(),
                  figure_scale(scene, style), style);
  draw_block(out, kMargin, panel_y + panel.height() + kMargin, legend);
  return out;
}

Raster render_contact_sheet(const RiskFigureScene& scene, const FigureStyle& style) {
  const std::size_t steps = scene.map.step_times_s.size();
  const int columns = static_cast<int>(
      std::clamp<std::size_t>(static_cast<std::size_t>(std::max(style.sheet_columns, 1)), 1,
                              std::max<std::size_t>(steps, 1)));
  const int rows = static_cast<int>((steps + columns - 1) / columns);
  const int ppc = std::max(style.pixels_per_cell, 1);
  const int panel_w = static_cast<int>(scene.map.cols) * ppc;
  const int panel_h = static_cast<int>(scene.map.rows) * ppc;
  const int width = kMargin + columns * (panel_w + kMargin) + colour_bar_width(style);
  const int text_w = width - 2 * kMargin;
  const TextBlock title = title_block(scene, "", text_w);
  const TextBlock legend = legend_block(scene, style, text_w);
  const int grid_y = kMargin + title.height() + kMargin;
  const int grid_h = rows * (panel_h + kMargin);
  Raster out(width, grid_y + grid_h + legend.height() + kMargin, kBackground);
  draw_block(out, kMargin, kMargin, title);
  for (std::size_t k = 0; k < steps; ++k) {
    Raster panel = render_map_panel(scene, k, style);
    draw_step_label(panel, scene.map.step_times_s[k], label_scale(style));
    const int col = static_cast<int>(k) % columns;
    const int row = static_cast<int>(k) / columns;
    out.blit(panel, kMargin + col * (panel_w + kMargin), grid_y + row * (panel_h + kMargin));
  }
  draw_colour_bar(out, kMargin + columns * (panel_w + kMargin), grid_y, grid_h - kMargin,
                  figure_scale(scene, style), style);
  draw_block(out, kMargin, grid_y + grid_h, legend);
  return out;
}

}  // namespace cooperrisk::eval
