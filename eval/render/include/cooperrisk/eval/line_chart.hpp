#pragma once
// Line charts for the reports (the Figure-4 noise/delay study): one panel with a title,
// labelled axes with "nice" ticks, one polyline with dot markers per series, and a
// legend in rows under the title (never over the data); several panels side by side in one raster.
//
// Axis ranges: the x range spans every point; the y range spans every point padded by
// 5 % (a flat series gets +-0.5, or its own value +-10 %), or the fixed range given.
// Points with a non-finite coordinate are not drawn and break the line (a run that
// failed leaves a gap, never a fake 0).
//
// Threading: pure functions.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cooperrisk/eval/raster.hpp"

namespace cooperrisk::eval {

struct ChartSeries {
  std::string name;
  std::vector<std::pair<double, double>> points;  ///< (x, y), drawn in the order given
};

struct LineChart {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<ChartSeries> series;
  std::optional<std::pair<double, double>> y_range;  ///< fixed [min, max]
};

struct ChartStyle {
  int width = 420;  ///< one panel [px]
  int height = 320;
  int text_scale = 2;
};

/// The colour of series `index` (a qualitative palette, distinct on white).
[[nodiscard]] Rgb series_colour(std::size_t index);

/// Axis ticks: about `count` round values (1, 2 or 5 x 10^k steps) covering [lo, hi].
[[nodiscard]] std::vector<double> nice_ticks(double lo, double hi, int count = 5);

/// One panel.
[[nodiscard]] Raster render_line_chart(const LineChart& chart, const ChartStyle& style = {});

/// Panels left to right in one raster (white background).
[[nodiscard]] Raster render_line_charts(const std::vector<LineChart>& charts,
                                        const ChartStyle& style = {});

}  // namespace cooperrisk::eval
