#include "cooperrisk/eval/colormap.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <limits>

namespace cooperrisk::eval {
namespace {

struct ControlPoint {
  double t;
  double r, g, b;
};

// Chosen for this project: relative luminance 0.003, 0.047, 0.141, 0.293, 0.455, 0.859
// (rising in steps that look about even, as lightness goes like its cube root), hue
// turning from indigo through red to yellow.
constexpr std::array<ControlPoint, 6> kRamp = {{
    {0.0, 10, 6, 30},
    {0.2, 90, 30, 130},
    {0.4, 178, 62, 115},
    {0.6, 235, 110, 75},
    {0.8, 248, 160, 70},
    {1.0, 252, 240, 170},
}};

double linearise(std::uint8_t channel) {
  const double c = channel / 255.0;
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

}  // namespace

Rgb ramp_colour(double t) {
  if (!(t > 0.0)) t = 0.0;  // NaN too
  t = std::min(t, 1.0);
  std::size_t i = 1;
  while (i + 1 < kRamp.size() && kRamp[i].t < t) ++i;
  const ControlPoint& a = kRamp[i - 1];
  const ControlPoint& b = kRamp[i];
  const double f = (t - a.t) / (b.t - a.t);
  const auto channel = [f](double lo, double hi) {
    return static_cast<std::uint8_t>(std::lround(lo + f * (hi - lo)));
  };
  return {channel(a.r, b.r), channel(a.g, b.g), channel(a.b, b.b)};
}

double relative_luminance(Rgb colour) {
  return 0.2126 * linearise(colour.r) + 0.7152 * linearise(colour.g) + 0.0722 * linearise(colour.b);
}

namespace {

double top_of(const ColourScale& s) { return s.max_value > 0.0 ? s.max_value : 1.0; }
double bottom_of(const ColourScale& s) {
  const double top = top_of(s);
  return s.min_value > 0.0 && s.min_value < top ? s.min_value : top / 1000.0;
}

}  // namespace

double ColourScale::position(double value) const {
  const double top = top_of(*this);
  if (!(value > 0.0)) return 0.0;
  if (kind == ScaleKind::kLinear) return std::min(value / top, 1.0);
  const double bottom = bottom_of(*this);
  return std::clamp(std::log10(value / bottom) / std::log10(top / bottom), 0.0, 1.0);
}

std::vector<ScaleTick> ColourScale::ticks() const {
  const double top = top_of(*this);
  std::vector<ScaleTick> out;
  if (kind == ScaleKind::kLinear) {
    for (int k = 0; k <= 4; ++k) out.push_back({k / 4.0, format_value(top * k / 4.0)});
    return out;
  }
  const double bottom = bottom_of(*this);
  const double span = std::log10(top / bottom);
  const std::vector<double> mantissas =
      span > 2.0 ? std::vector<double>{1.0} : std::vector<double>{1.0, 2.0, 5.0};
  out.push_back({0.0, format_value(bottom)});
  for (double e = std::floor(std::log10(bottom)); e <= std::ceil(std::log10(top)); e += 1.0) {
    for (const double m : mantissas) {
      const double p = position(m * std::pow(10.0, e));
      if (p > 0.08 && p < 0.92) out.push_back({p, format_value(m * std::pow(10.0, e))});
    }
  }
  out.push_back({1.0, format_value(top)});
  return out;
}

std::string ColourScale::description() const {
  const double top = top_of(*this);
  if (kind == ScaleKind::kLinear) return "risk, linear scale from 0 to " + format_value(top);
  return "risk, log scale from " + format_value(bottom_of(*this)) + " to " + format_value(top);
}

ColourScale log_scale_of(const std::vector<double>& values, int decades) {
  double top = 0.0;
  double smallest = std::numeric_limits<double>::infinity();
  for (const double v : values) {
    if (!std::isfinite(v) || v <= 0.0) continue;
    top = std::max(top, v);
    smallest = std::min(smallest, v);
  }
  if (top <= 0.0) return {ScaleKind::kLog, 1e-3, 1.0};
  const double floor = top * std::pow(10.0, -std::max(decades, 1));
  double bottom = std::max(smallest, floor);
  if (bottom >= top) bottom = top / 10.0;  // a flat map: one decade below it
  return {ScaleKind::kLog, bottom, top};
}

std::string format_value(double value) {
  std::array<char, 32> buffer{};
  std::snprintf(buffer.data(), buffer.size(), "%.3g", value);
  return buffer.data();
}

}  // namespace cooperrisk::eval
