#pragma once
// The demo's panel in the style of the paper's Figure 3: for one ego at one time, three
// map panels side by side in the ego frame of the risk map (x forward = right, y left =
// up; the geometry of render_map_panel, risk_figure.hpp):
//
//  (a) perception: the lane map on a dark ground, the ground-truth boxes (thin grey) and
//      every agent's shared detections, each agent in its own colour (agent_colour);
//  (b) risk: the risk map at step `step` as a heatmap with the fused objects (amber) and
//      the predicted modes (cyan), and a colour bar to the right of panel (c);
//  (c) planning: the same heatmap with the fused objects and the planned trajectories
//      (plan_colour: the first plan cyan, the second magenta), a dot per planned state.
//
// Above the panels a title (the RiskFigureScene's), above each panel its caption, below
// each panel a legend of swatches and words (scale 2 of the built-in font).
// Threading: pure functions of their arguments.

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "cooperrisk/eval/risk_figure.hpp"

namespace cooperrisk::eval {

/// One agent's detections, ego frame.
struct AgentBoxes {
  std::string agent_id;
  std::vector<msg::Box3> boxes;
};

/// One planned trajectory (positions, ego frame) and its legend word.
struct PlannedPath {
  std::string label;
  std::vector<PixelPoint> points_m;  ///< (x_m, y_m) in the ego frame, not pixels
};

struct Figure3Scene {
  /// Map, ego pose and box, lanes, fused objects (ObjectSource), predictions, title.
  RiskFigureScene risk;
  /// The map step of panels (b) and (c), < risk.map.step_times_s.size().
  std::size_t step = 0;
  std::vector<msg::Box3> ground_truth;  ///< ego frame
  std::vector<AgentBoxes> detections;   ///< ego frame, colour by index
  std::vector<PlannedPath> plans;       ///< colour by index
};

/// Where the parts of the figure are (pixels of the whole image).
struct Figure3Layout {
  int width = 0;
  int height = 0;
  int panel_width = 0;
  int panel_height = 0;
  std::array<int, 3> panel_x{};  ///< left edge of panels (a), (b), (c)
  int panel_y = 0;               ///< top edge of every panel
  int legend_y = 0;              ///< top of the legends below the panels
  int colour_bar_x = 0;
};

/// Colour of the detections of agent number `index` (cycles after 6).
[[nodiscard]] Rgb agent_colour(std::size_t index);
/// Colour of plan number `index` (cycles after 4).
[[nodiscard]] Rgb plan_colour(std::size_t index);

[[nodiscard]] Figure3Layout figure3_layout(const Figure3Scene& scene, const FigureStyle& style);

/// The whole figure (layout above).
[[nodiscard]] Raster render_figure3(const Figure3Scene& scene, const FigureStyle& style);

}  // namespace cooperrisk::eval
