// The risk figure on a hand-built 10 x 8 map (1 m cells, ppc 4): the hot cell, the ego,
// a fused object's box, a mode's dot and 1-sigma ellipse and a lane moved into the ego
// frame land on the expected pixels; the figure sizes follow the layout.
#include <gtest/gtest.h>

#include <numbers>

#include "cooperrisk/eval/risk_figure.hpp"

namespace cooperrisk::eval {
namespace {

constexpr int kPpc = 4;

RiskFigureScene small_scene() {
  RiskFigureScene s;
  s.scenario = "test";
  s.ego_id = "cav1";
  s.time_s = 8.0;
  s.predictor = "cv";
  msg::RiskMap& m = s.map;
  m.origin_x_m = -5.0;
  m.origin_y_m = -4.0;
  m.cell_size_m = 1.0;
  m.cols = 10;
  m.rows = 8;
  m.step_times_s = {0.0, 1.0};
  m.cells_f32.assign(2 * 8 * 10, 0.0F);
  m.cells_f32[2 * 10 + 3] = 50.0F;  // step 0, row 2, col 3
  return s;
}

void add_object_and_mode(RiskFigureScene& s) {
  msg::TrackedObject o;
  o.track_id = 1;
  o.box.x_m = -3.0;
  o.box.y_m = 2.0;
  o.box.length_m = 2.0;
  o.box.width_m = 1.0;
  s.objects.push_back(o);
  s.object_source = ObjectSource::kFused;
  msg::ObjectPrediction p;
  p.track_id = 1;
  msg::PredictedMode mode;
  mode.weight = 1.0;
  mode.steps.push_back({0.5, -2.0, 2.0, 1.0, 1.0, 0.0, 0.0, 2.0});
  mode.steps.push_back({1.0, -1.0, 2.0, 1.5, 1.5, 0.0, 0.0, 2.0});
  p.modes.push_back(mode);
  s.predictions.objects.push_back(p);
}

FigureStyle style() {
  FigureStyle st;
  st.pixels_per_cell = kPpc;
  return st;
}

bool cyan_like(Rgb c) { return c.r < 150 && c.g > 180 && c.b > 200; }

TEST(RiskFigureTest, PanelPixelGeometry) {
  const RiskFigureScene s = small_scene();
  const PixelPoint corner = panel_pixel(s.map, kPpc, -5.0, -4.0);
  EXPECT_DOUBLE_EQ(corner.x, 0.0);
  EXPECT_DOUBLE_EQ(corner.y, 32.0);  // the grid's lower-left is the image's bottom-left
  const PixelPoint centre = panel_pixel(s.map, kPpc, -5.0 + 3.5, -4.0 + 2.5);  // cell (2, 3)
  EXPECT_DOUBLE_EQ(centre.x, 14.0);
  EXPECT_DOUBLE_EQ(centre.y, 22.0);
}

TEST(RiskFigureTest, HeatmapCellsAndEmptyScene) {
  RiskFigureScene s = small_scene();
  const Raster panel = render_map_panel(s, 0, style());
  ASSERT_EQ(panel.width(), 40);
  ASSERT_EQ(panel.height(), 32);
  const ColourScale scale = figure_scale(s, style());
  EXPECT_DOUBLE_EQ(scale.max_value, 50.0);
  for (int y = 20; y < 24; ++y) {
    for (int x = 12; x < 16; ++x) EXPECT_EQ(panel.at(x, y), ramp_colour(1.0)) << x << "," << y;
  }
  EXPECT_EQ(panel.at(11, 21), ramp_colour(0.0));
  EXPECT_EQ(panel.at(13, 19), ramp_colour(0.0));
  // Step 1 is all zero on the same scale.
  const Raster later = render_map_panel(s, 1, style());
  EXPECT_EQ(later.at(13, 21), ramp_colour(0.0));
  // uint16 cells decode to the same picture.
  s.map.encoding = msg::CellEncoding::kUint16;
  s.map.scale = 50.0 / 65535.0;
  s.map.cells_u16.assign(s.map.cells_f32.size(), 0);
  s.map.cells_u16[2 * 10 + 3] = 65535;
  s.map.cells_f32.clear();
  EXPECT_EQ(render_map_panel(s, 0, style()).at(13, 21), ramp_colour(1.0));
}

TEST(RiskFigureTest, EgoObjectAndModesAreDrawnWhereTheyAre) {
  RiskFigureScene s = small_scene();
  s.ego = EgoBox{3.0, 2.0};  // pixels x in [14, 26], y in [12, 20]
  add_object_and_mode(s);    // box x in [4, 12], y in [6, 10]
  const Raster step0 = render_map_panel(s, 0, style());
  const Rgb inside_ego = step0.at(18, 13);
  EXPECT_GT(inside_ego.r, 200);
  EXPECT_GT(inside_ego.g, 200);
  EXPECT_EQ(step0.at(4, 8), (Rgb{255, 205, 60}));  // the fused box's left edge
  EXPECT_EQ(step0.at(8, 4), ramp_colour(0.0));     // outside everything
  const Raster step1 = render_map_panel(s, 1, style());
  // t = 1 s: the mean (-1, 2) -> pixel (16, 8) with a dot, 1.5 m (6 px) ellipse.
  EXPECT_TRUE(cyan_like(step1.at(16, 8)));
  EXPECT_EQ(step1.at(16, 4), ramp_colour(0.0));  // between the dot and the ellipse
  bool ellipse_top = false;
  for (int x = 14; x <= 18; ++x) {
    for (int y = 1; y <= 3; ++y) ellipse_top = ellipse_top || cyan_like(step1.at(x, y));
  }
  EXPECT_TRUE(ellipse_top);
  // At t = 0 the dot sits on the object's current position, not at the mean of t = 1 s.
  EXPECT_FALSE(cyan_like(step0.at(16, 4)));
  EXPECT_FALSE(cyan_like(step0.at(16, 2)));
}

TEST(RiskFigureTest, LaneMapIsMovedIntoTheEgoFrame) {
  RiskFigureScene s = small_scene();
  // Ego at world (10, 0) heading north: a lane going north through x = 10 runs along
  // the ego's x axis (image row 16).
  s.ego_pose.x_m = 10.0;
  s.ego_pose.yaw_rad = std::numbers::pi / 2;
  map::LaneSpec lane;
  lane.id = 1;
  lane.centre = {{10.0, -20.0}, {10.0, 20.0}};
  lane.width_m = 1.0;
  auto graph = map::LaneGraph::create({lane});
  ASSERT_TRUE(graph.ok()) << graph.error;
  s.lanes = &*graph.graph;
  const Raster panel = render_map_panel(s, 1, style());
  const Rgb on_lane = panel.at(36, 16);
  const Rgb off_lane = panel.at(36, 2);
  EXPECT_EQ(off_lane, ramp_colour(0.0));
  EXPECT_GT(on_lane.r, off_lane.r + 40);
}

TEST(RiskFigureTest, StepFigureAndContactSheetLayout) {
  RiskFigureScene s = small_scene();
  s.ego = EgoBox{};
  add_object_and_mode(s);
  const Raster step = render_risk_step(s, 0, style());
  EXPECT_GT(step.width(), 40 + 16);
  EXPECT_GT(step.height(), 32 + 16);
  EXPECT_EQ(step.at(0, 0), (Rgb{24, 24, 28}));  // background margin
  FigureStyle st = style();
  st.sheet_columns = 4;  // only two steps: two columns
  const Raster sheet = render_contact_sheet(s, st);
  EXPECT_EQ(sheet.width() - step.width(), 40 + 8);
  // Seven steps at 4 per row: two rows.
  RiskFigureScene seven = small_scene();
  seven.map.step_times_s = {0, 0.5, 1, 1.5, 2, 2.5, 3};
  seven.map.cells_f32.assign(7 * 80, 1.0F);
  const Raster tall = render_contact_sheet(seven, st);
  EXPECT_EQ(tall.width(), step.width() + 3 * (40 + 8));
}

}  // namespace
}  // namespace cooperrisk::eval
