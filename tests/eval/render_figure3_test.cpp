// The demo's three-panel figure on a hand-built 20 x 12 map (1 m cells, ppc 4): each
// agent's detections in its colour in panel (a), the plans in their colours in panel (c)
// where their points are, the hot cell in panel (b), the legends' swatches below the
// panels and the colour bar at the right; the layout adds up.
#include <gtest/gtest.h>

#include "cooperrisk/eval/figure3_panel.hpp"

namespace cooperrisk::eval {
namespace {

constexpr int kPpc = 4;

Figure3Scene small_scene() {
  Figure3Scene s;
  s.risk.scenario = "test";
  s.risk.ego_id = "cav1";
  s.risk.predictor = "map";
  s.risk.ego = EgoBox{};
  s.risk.object_source = ObjectSource::kFused;
  msg::RiskMap& m = s.risk.map;
  m.origin_x_m = -10.0;
  m.origin_y_m = -6.0;
  m.cell_size_m = 1.0;
  m.cols = 20;
  m.rows = 12;
  m.step_times_s = {0.0, 1.0};
  m.cells_f32.assign(2 * 12 * 20, 1.0F);
  m.cells_f32[12 * 20 + 3 * 20 + 15] = 80.0F;  // step 1, row 3, col 15: x 5.5, y -2.5
  s.step = 1;
  msg::Box3 b;
  b.x_m = -6.0;
  b.y_m = 3.0;
  b.length_m = 4.0;
  b.width_m = 2.0;
  s.ground_truth.push_back(b);
  s.detections.push_back({"cav1", {b}});
  b.x_m = 6.0;
  b.y_m = -3.0;
  s.detections.push_back({"rsu1", {b}});
  s.plans.push_back({"risk-aware", {{2.0, 0.0}, {5.0, 0.0}, {8.0, 0.0}}});
  s.plans.push_back({"risk-blind", {{2.0, 4.0}, {5.0, 4.0}, {8.0, 4.0}}});
  return s;
}

FigureStyle style() {
  FigureStyle st;
  st.pixels_per_cell = kPpc;
  return st;
}

// Pixel of ego-frame (x, y) in panel k of the figure.
Rgb at(const Raster& r, const Figure3Layout& l, const Figure3Scene& s, int k, double x, double y) {
  const PixelPoint p = panel_pixel(s.risk.map, kPpc, x, y);
  return r.at(l.panel_x[k] + static_cast<int>(p.x), l.panel_y + static_cast<int>(p.y));
}

int count_colour(const Raster& r, int x0, int y0, int x1, int y1, Rgb c) {
  int n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) n += r.at(x, y) == c ? 1 : 0;
  return n;
}

TEST(Figure3Test, LayoutAddsUp) {
  const Figure3Scene s = small_scene();
  const Figure3Layout l = figure3_layout(s, style());
  const Raster r = render_figure3(s, style());
  EXPECT_EQ(r.width(), l.width);
  EXPECT_EQ(r.height(), l.height);
  EXPECT_EQ(l.panel_width, 20 * kPpc);
  EXPECT_EQ(l.panel_height, 12 * kPpc);
  EXPECT_LT(l.panel_x[0] + l.panel_width, l.panel_x[1]);
  EXPECT_LT(l.panel_x[1] + l.panel_width, l.panel_x[2]);
  EXPECT_LT(l.panel_x[2] + l.panel_width, l.colour_bar_x);
  EXPECT_GE(l.legend_y, l.panel_y + l.panel_height);
  EXPECT_NE(agent_colour(0), agent_colour(1));
  EXPECT_NE(plan_colour(0), plan_colour(1));
}

TEST(Figure3Test, DetectionsInTheirAgentsColour) {
  const Figure3Scene s = small_scene();
  const Figure3Layout l = figure3_layout(s, style());
  const Raster r = render_figure3(s, style());
  // The left edges of the two detection boxes (x = centre - 2 m).
  EXPECT_EQ(at(r, l, s, 0, -8.0, 3.0), agent_colour(0));
  EXPECT_EQ(at(r, l, s, 0, 4.0, -3.0), agent_colour(1));
  // Inside a box: the dark ground, not the agent's colour.
  EXPECT_NE(at(r, l, s, 0, 6.0, -3.0), agent_colour(1));
  // No detection colours in panel (b) or (c).
  EXPECT_EQ(count_colour(r, l.panel_x[1], l.panel_y, l.panel_x[2] + l.panel_width,
                         l.panel_y + l.panel_height, agent_colour(1)),
            0);
}

TEST(Figure3Test, PlansWhereExpectedInPanelC) {
  const Figure3Scene s = small_scene();
  const Figure3Layout l = figure3_layout(s, style());
  const Raster r = render_figure3(s, style());
  for (const double x : {2.0, 3.5, 5.0, 8.0}) {
    EXPECT_EQ(at(r, l, s, 2, x, 0.0), plan_colour(0)) << x;
    EXPECT_EQ(at(r, l, s, 2, x, 4.0), plan_colour(1)) << x;
  }
  // Between the plans: the heatmap, neither plan's colour.
  EXPECT_NE(at(r, l, s, 2, 5.0, 2.0), plan_colour(0));
  EXPECT_NE(at(r, l, s, 2, 5.0, 2.0), plan_colour(1));
  // Past the last point (round caps end within the width).
  EXPECT_NE(at(r, l, s, 2, 9.5, 0.0), plan_colour(0));
  // Panel (b) has no plans.
  EXPECT_NE(at(r, l, s, 1, 3.5, 0.0), plan_colour(0));
}

TEST(Figure3Test, HeatmapOfTheChosenStep) {
  Figure3Scene s = small_scene();
  const Figure3Layout l = figure3_layout(s, style());
  const Raster r = render_figure3(s, style());
  const ColourScale scale = figure_scale(s.risk, style());
  EXPECT_EQ(at(r, l, s, 1, 5.5, -2.5), scale.colour(80.0));
  EXPECT_EQ(at(r, l, s, 1, -9.5, -5.5), scale.colour(1.0));
  // Panel (a) does not show the risk: the cell is the darkest ramp colour there.
  EXPECT_EQ(at(r, l, s, 0, 5.5, 5.5), ramp_colour(0.0));
  // Colour bar: the top of the ramp at its top, the bottom at its bottom.
  EXPECT_EQ(r.at(l.colour_bar_x + 2, l.panel_y), ramp_colour(1.0 - 0.5 / l.panel_height));
  EXPECT_EQ(r.at(l.colour_bar_x + 2, l.panel_y + l.panel_height - 1),
            ramp_colour(0.5 / l.panel_height));
}

TEST(Figure3Test, LegendsHaveEverySwatchAndText) {
  const Figure3Scene s = small_scene();
  const Figure3Layout l = figure3_layout(s, style());
  const Raster r = render_figure3(s, style());
  const auto legend = [&](int k, Rgb c) {
    return count_colour(r, l.panel_x[k], l.legend_y, l.panel_x[k] + l.panel_width, l.height, c);
  };
  EXPECT_GT(legend(0, agent_colour(0)), 10);
  EXPECT_GT(legend(0, agent_colour(1)), 10);
  EXPECT_GT(legend(2, plan_colour(0)), 10);
  EXPECT_GT(legend(2, plan_colour(1)), 10);
  EXPECT_EQ(legend(2, agent_colour(1)), 0);
  // Legend text (the light text colour) next to the swatches, and a title above.
  const Rgb text{235, 235, 235};
  EXPECT_GT(legend(0, text), 50);
  EXPECT_GT(legend(2, text), 50);
  EXPECT_GT(count_colour(r, 0, 0, l.width, l.panel_y, text), 50);
}

TEST(Figure3Test, Uint16MapAndNoPlans) {
  Figure3Scene s = small_scene();
  s.plans.clear();
  s.risk.map.encoding = msg::CellEncoding::kUint16;
  s.risk.map.scale = 0.01;
  s.risk.map.cells_u16.assign(s.risk.map.cells_f32.size(), 100);
  s.risk.map.cells_f32.clear();
  const Raster r = render_figure3(s, style());
  const Figure3Layout l = figure3_layout(s, style());
  EXPECT_EQ(r.width(), l.width);
  EXPECT_EQ(count_colour(r, l.panel_x[2], l.panel_y, l.panel_x[2] + l.panel_width,
                         l.panel_y + l.panel_height, plan_colour(0)),
            0);
}

}  // namespace
}  // namespace cooperrisk::eval
