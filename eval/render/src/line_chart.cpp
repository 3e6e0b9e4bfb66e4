#include "cooperrisk/eval/line_chart.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <tuple>

#include "cooperrisk/eval/bitmap_font.hpp"

namespace cooperrisk::eval {
namespace {

constexpr Rgb kWhite{255, 255, 255};
constexpr Rgb kInk{30, 30, 30};
constexpr Rgb kGrid{225, 225, 225};

std::string tick_text(double v, double step) {
  // Enough decimals to tell neighbouring ticks apart.
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", std::clamp(decimals, 0, 6), std::abs(v) < 1e-12 ? 0.0 : v);
  return b;
}

std::pair<double, double> padded(double lo, double hi) {
  if (!(lo < hi)) {
    const double half = lo == 0.0 ? 0.5 : 0.1 * std::abs(lo);
    return {lo - half, hi + half};
  }
  const double pad = 0.05 * (hi - lo);
  return {lo - pad, hi + pad};
}

}  // namespace

Rgb series_colour(std::size_t index) {
  static constexpr std::array<Rgb, 8> kPalette{{{31, 119, 180},
                                                {255, 127, 14},
                                                {44, 160, 44},
                                                {214, 39, 40},
                                                {148, 103, 189},
                                                {140, 86, 75},
                                                {227, 119, 194},
                                                {127, 127, 127}}};
  return kPalette[index % kPalette.size()];
}

std::vector<double> nice_ticks(double lo, double hi, int count) {
  std::vector<double> ticks;
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi) || count < 1) return ticks;
  const double raw = (hi - lo) / count;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * magnitude;
    if (step >= raw) break;
  }
  // k * step (not a running sum, which drifts), -0 shown as 0.
  for (auto k = static_cast<long long>(std::ceil(lo / step - 1e-9));
       static_cast<double>(k) * step <= hi + 1e-9 * step; ++k)
    ticks.push_back(k == 0 ? 0.0 : static_cast<double>(k) * step);
  return ticks;
}

Raster render_line_chart(const LineChart& chart, const ChartStyle& style) {
  const int s = style.text_scale;
  const int char_h = kGlyphHeight * s;
  Raster r(style.width, style.height, kWhite);
  const int left = 12 + 6 * kGlyphAdvance * s;  // room for tick labels
  const int top = 4 * char_h + 30;              // title, two legend rows, y label
  const int right = style.width - 28;
  const int bottom = style.height - 2 * char_h - 20;  // tick labels and x label
  draw_text(r, (style.width - text_width(chart.title, s)) / 2, 6, chart.title, kInk, s);
  draw_text(r, 8, top - char_h - 6, chart.y_label, kInk, s);
  draw_text(r, (left + right - text_width(chart.x_label, s)) / 2, style.height - char_h - 6,
            chart.x_label, kInk, s);

  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo;
  double y_lo = x_lo, y_hi = -x_lo;
  for (const ChartSeries& series : chart.series) {
    for (const auto& [x, y] : series.points) {
      if (!std::isfinite(x) || !std::isfinite(y)) continue;
      x_lo = std::min(x_lo, x);
      x_hi = std::max(x_hi, x);
      y_lo = std::min(y_lo, y);
      y_hi = std::max(y_hi, y);
    }
  }
  if (!std::isfinite(x_lo)) {  // nothing to draw: the frame and a note
    r.fill_block(left, top, right, top + 1, kInk);
    draw_text(r, left + 8, (top + bottom) / 2, "no data", kInk, s);
    return r;
  }
  if (!(x_lo < x_hi)) std::tie(x_lo, x_hi) = padded(x_lo, x_hi);
  std::tie(y_lo, y_hi) = chart.y_range ? *chart.y_range : padded(y_lo, y_hi);
  const auto px = [&](double x) { return left + (x - x_lo) / (x_hi - x_lo) * (right - left); };
  const auto py = [&](double y) { return bottom - (y - y_lo) / (y_hi - y_lo) * (bottom - top); };

  const std::vector<double> y_ticks = nice_ticks(y_lo, y_hi);
  const double y_step = y_ticks.size() > 1 ? y_ticks[1] - y_ticks[0] : 1.0;
  for (const double t : y_ticks) {
    const int y = static_cast<int>(std::lround(py(t)));
    r.fill_block(left, y, right, y + 1, kGrid);
    const std::string label = tick_text(t, y_step);
    draw_text(r, left - 6 - text_width(label, s), y - char_h / 2, label, kInk, s);
  }
  const std::vector<double> x_ticks = nice_ticks(x_lo, x_hi);
  const double x_step = x_ticks.size() > 1 ? x_ticks[1] - x_ticks[0] : 1.0;
  for (const double t : x_ticks) {
    const int x = static_cast<int>(std::lround(px(t)));
    r.fill_block(x, top, x + 1, bottom, kGrid);
    const std::string label = tick_text(t, x_step);
    draw_text(r, x - text_width(label, s) / 2, bottom + 6, label, kInk, s);
  }
  r.fill_block(left, bottom, right + 1, bottom + 2, kInk);  // axes
  r.fill_block(left - 1, top, left + 1, bottom + 2, kInk);

  for (std::size_t i = 0; i < chart.series.size(); ++i) {
    const Rgb colour = series_colour(i);
    std::vector<PixelPoint> run;
    const auto flush = [&] {
      if (run.size() > 1) r.stroke_polyline(run, 2.5, colour);
      run.clear();
    };
    for (const auto& [x, y] : chart.series[i].points) {
      if (!std::isfinite(x) || !std::isfinite(y)) {
        flush();
        continue;
      }
      run.push_back({px(x), py(y)});
      r.fill_circle(run.back(), 4.0, colour);
    }
    flush();
  }
  // Legend: one row under the title, entries left to right (wrapping), never over data.
  int x = left;
  int y = char_h + 12;
  for (std::size_t i = 0; i < chart.series.size(); ++i) {
    const int entry_w = 34 + text_width(chart.series[i].name, s) + 18;
    if (x + entry_w > right && x > left) {
      x = left;
      y += char_h + 4;
    }
    const PixelPoint line[] = {{x + 2.0, y + char_h / 2.0}, {x + 26.0, y + char_h / 2.0}};
    r.stroke_polyline(line, 2.5, series_colour(i));
    r.fill_circle({x + 14.0, y + char_h / 2.0}, 4.0, series_colour(i));
    draw_text(r, x + 32, y, chart.series[i].name, kInk, s);
    x += entry_w;
  }
  return r;
}

Raster render_line_charts(const std::vector<LineChart>& charts, const ChartStyle& style) {
  Raster out(style.width * static_cast<int>(charts.size()), style.height, kWhite);
  for (std::size_t i = 0; i < charts.size(); ++i)
    out.blit(render_line_chart(charts[i], style), static_cast<int>(i) * style.width, 0);
  return out;
}

}  // namespace cooperrisk::eval
