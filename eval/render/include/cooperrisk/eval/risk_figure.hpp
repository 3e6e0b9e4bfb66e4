#pragma once
// The risk-map figure (the paper's Figure 3, middle column): for one ego at one time,
// one image per map step of the ego-frame risk map as a heatmap, with the lane map, the
// ego, the input objects' boxes and the predicted modes drawn over it, a title and a
// colour bar; and a contact sheet with every step side by side.
//
// Frame: the ego frame of the map (x forward = right on the image, y left = up), the
// grid of msg::RiskMap (cell (row, col) covers x in [origin_x + col * cell, + cell),
// likewise y; row 0 at the bottom of the image). The lane graph is in the world frame
// and is moved into the ego frame with `ego_pose`.
//
// What is drawn, bottom to top: cells coloured by ColourScale (one scale for every
// step, from the smallest to the largest cell of the whole stack, so the steps compare);
// occluders (grey), lane areas (a light veil), lane centre lines, crosswalks; each
// predicted mode's mean path from the object's current position (cyan, width and
// opacity growing with the mode weight), at the step's time its mean as a dot with the
// 1-sigma ellipse (interpolated between predicted steps; at t = 0 the current position);
// the objects' boxes (green "ground truth" or amber "fused", with a line to the front);
// the ego's box (white). Text: a title (scenario, ego, time, predictor), the step time,
// a colour bar with ticks and a legend, in the built-in 5 x 7 font.
//
// Threading: pure functions of their arguments.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "cooperrisk/eval/colormap.hpp"
#include "cooperrisk/eval/raster.hpp"
#include "cooperrisk/map/lane_graph.hpp"
#include "cooperrisk/msg/fused_objects.hpp"
#include "cooperrisk/msg/geometry.hpp"
#include "cooperrisk/msg/prediction_set.hpp"
#include "cooperrisk/msg/risk_map.hpp"

namespace cooperrisk::eval {

/// Where the objects drawn as boxes come from (the legend's wording and their colour).
enum class ObjectSource {
  kGroundTruth,  ///< the world's ground truth (prediction samples)
  kFused,        ///< the fusion server's v2x/fused_objects
};

/// The ego's box in its own frame: centred on the origin, heading 0.
struct EgoBox {
  double length_m = 4.5;
  double width_m = 1.8;
};

/// Everything one figure shows.
struct RiskFigureScene {
  std::string scenario;   ///< title: scenario name or file
  std::string ego_id;     ///< title
  double time_s = 0.0;    ///< world time of the prediction [s] (title)
  std::string predictor;  ///< title: registry name
  msg::RiskMap map;       ///< the stack, either cell encoding
  msg::Pose3 ego_pose;    ///< world pose of the ego frame
  /// World frame lane graph, or nullptr (no lane map drawn). Not owned.
  const map::LaneGraph* lanes = nullptr;
  /// The ego's box; nullopt when the frame is not a vehicle's (a scene frame).
  std::optional<EgoBox> ego;
  std::vector<msg::TrackedObject> objects;  ///< ego frame
  ObjectSource object_source = ObjectSource::kGroundTruth;
  msg::PredictionSet predictions;  ///< ego frame
};

struct FigureStyle {
  /// Image pixels per map cell edge, >= 1 (3: a 282 x 160 map becomes 846 x 480).
  int pixels_per_cell = 3;
  ScaleKind scale_kind = ScaleKind::kLog;
  /// Largest span of the log scale [decades]: its bottom is the smallest cell of the
  /// stack, but at most this far below the largest.
  int decades = 3;
  /// Steps per row of the contact sheet, >= 1.
  int sheet_columns = 4;
};

/// The colour scale of `scene` under `style`: log_scale_of(every cell of every step,
/// style.decades), of kind style.scale_kind (linear: 0 to the largest cell).
[[nodiscard]] ColourScale figure_scale(const RiskFigureScene& scene, const FigureStyle& style);

/// The map area of step `step` alone (cols x rows cells at pixels_per_cell), without
/// title, colour bar or legend. `step` < map.step_times_s.size().
[[nodiscard]] Raster render_map_panel(const RiskFigureScene& scene, std::size_t step,
                                      const FigureStyle& style);

/// The full figure of one step: title, map panel, colour bar and legend.
[[nodiscard]] Raster render_risk_step(const RiskFigureScene& scene, std::size_t step,
                                      const FigureStyle& style);

/// Every step's panel in a grid (sheet_columns per row, in step order), one title, one
/// colour bar and one legend.
[[nodiscard]] Raster render_contact_sheet(const RiskFigureScene& scene, const FigureStyle& style);

/// Pixel position of ego-frame point (x_m, y_m) in a map panel of `map` at
/// `pixels_per_cell` (the centre of cell (row, col) is at ((col + 0.5) s,
/// (rows - row - 0.5) s)).
[[nodiscard]] PixelPoint panel_pixel(const msg::RiskMap& map, int pixels_per_cell, double x_m,
                                     double y_m);

}  // namespace cooperrisk::eval
