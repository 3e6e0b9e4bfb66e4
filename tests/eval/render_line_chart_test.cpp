// Line charts (Figure 4): tick choice, series drawn where their data are, gaps for
// non-finite points.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "cooperrisk/eval/line_chart.hpp"

namespace cooperrisk::eval {
namespace {

TEST(NiceTicks, RoundStepsCoveringTheRange) {
  const auto expect_ticks = [](const std::vector<double>& got, const std::vector<double>& want) {
    ASSERT_EQ(got.size(), want.size());
    for (std::size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-12) << i;
  };
  expect_ticks(nice_ticks(0.0, 1.0, 5), {0.0, 0.2, 0.4, 0.6, 0.8, 1.0});
  expect_ticks(nice_ticks(0.0, 500.0, 5), {0, 100, 200, 300, 400, 500});
  expect_ticks(nice_ticks(-0.3, 0.3, 3), {-0.2, 0.0, 0.2});
  const std::vector<double> t = nice_ticks(0.13, 0.36, 5);  // step 0.05
  ASSERT_EQ(t.size(), 5U);
  EXPECT_NEAR(t.front(), 0.15, 1e-12);
  EXPECT_NEAR(t.back(), 0.35, 1e-12);
  EXPECT_TRUE(nice_ticks(1.0, 1.0).empty());
  EXPECT_TRUE(nice_ticks(0.0, std::numeric_limits<double>::infinity()).empty());
}

int pixels_of(const Raster& r, Rgb c, int x0, int x1) {
  int n = 0;
  for (int y = 0; y < r.height(); ++y)
    for (int x = x0; x < x1; ++x) n += r.at(x, y) == c ? 1 : 0;
  return n;
}

TEST(LineChart, DrawsEachSeriesAndBreaksLinesAtNonFinitePoints) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  LineChart chart{"EPA vs delay", "delay [ms]", "EPA", {}, std::nullopt};
  chart.series.push_back({"a", {{0.0, 0.5}, {100.0, 0.4}, {200.0, 0.3}}});
  chart.series.push_back({"b", {{0.0, 0.2}, {100.0, nan}, {200.0, 0.1}}});
  ChartStyle style;
  const Raster r = render_line_chart(chart, style);
  ASSERT_EQ(r.width(), style.width);
  ASSERT_EQ(r.height(), style.height);
  // Series a is drawn across the whole plot; series b only as its two end dots (plus its
  // legend entry): far fewer pixels, and none in the middle third of the plot.
  const int a_total = pixels_of(r, series_colour(0), 0, r.width());
  const int b_total = pixels_of(r, series_colour(1), 0, r.width());
  EXPECT_GT(a_total, 2 * b_total);
  const int third = r.width() / 3;
  // The legend row is above the plot: count only below it.
  int b_middle = 0;
  for (int y = r.height() / 3; y < r.height(); ++y)
    for (int x = third; x < 2 * third; ++x) b_middle += r.at(x, y) == series_colour(1) ? 1 : 0;
  EXPECT_EQ(b_middle, 0);
  EXPECT_GT(pixels_of(r, series_colour(0), third, 2 * third), 0);
}

TEST(LineChart, HigherValuesAreHigherOnTheImage) {
  LineChart chart{"t", "x", "y", {{"up", {{0.0, 0.0}, {1.0, 1.0}}}}, std::nullopt};
  const Raster r = render_line_chart(chart);
  // Mean row of the series' pixels in the left and right quarters of the plot.
  const auto mean_row = [&](int x0, int x1) {
    double sum = 0;
    int n = 0;
    for (int y = r.height() / 4; y < r.height(); ++y)
      for (int x = x0; x < x1; ++x)
        if (r.at(x, y) == series_colour(0)) sum += y, ++n;
    return n > 0 ? sum / n : std::nan("");
  };
  EXPECT_GT(mean_row(r.width() / 4, r.width() * 3 / 8),
            mean_row(r.width() * 5 / 8, r.width() * 3 / 4));
}

TEST(LineCharts, PanelsSideBySide) {
  LineChart chart{"t", "x", "y", {{"s", {{0.0, 1.0}, {1.0, 2.0}}}}, std::nullopt};
  const Raster r = render_line_charts({chart, chart, chart});
  EXPECT_EQ(r.width(), 3 * ChartStyle{}.width);
  EXPECT_EQ(r.height(), ChartStyle{}.height);
}

}  // namespace
}  // namespace cooperrisk::eval
