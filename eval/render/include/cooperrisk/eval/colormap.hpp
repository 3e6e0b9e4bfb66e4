#pragma once
// The heatmap colours: a dark-to-light ramp (deep indigo, purple, red, orange, pale
// yellow) defined by six control points of this project and interpolated linearly in
// sRGB. Its luminance rises monotonically, so brighter always means more risk and the
// figure reads the same in grey scale; the hue change separates nearby levels.
//
// ColourScale maps a risk value to a position in [0, 1] on that ramp: log scaling (the
// default: the field decays like 1/distance and sums over many modes, so a linear scale
// shows only the peaks) from `min_value` to `max_value`, or linear from 0 to
// `max_value`. Values below the bottom of the scale (and 0, NaN) map to 0, above the
// top to 1.

#include <string>
#include <vector>

#include "cooperrisk/eval/raster.hpp"

namespace cooperrisk::eval {

/// The ramp colour at position t in [0, 1] (clamped; NaN gives the t = 0 colour).
[[nodiscard]] Rgb ramp_colour(double t);

/// Relative luminance of an sRGB colour in [0, 1] (Rec. 709 weights on linearised
/// channels), for checks on the ramp.
[[nodiscard]] double relative_luminance(Rgb colour);

enum class ScaleKind { kLog, kLinear };

/// One labelled tick of a colour bar.
struct ScaleTick {
  double position = 0.0;  ///< on the ramp, [0, 1]
  std::string label;      ///< the value, e.g. "10" or "3.2e-2"
};

struct ColourScale {
  ScaleKind kind = ScaleKind::kLog;
  /// Log scale: the value at the bottom of the ramp (> 0; otherwise max_value / 1000).
  double min_value = 1e-3;
  /// The value at the top of the ramp (> 0; a non-positive max is treated as 1).
  double max_value = 1.0;

  /// The ramp position of `value`.
  [[nodiscard]] double position(double value) const;
  /// The colour of `value`: ramp_colour(position(value)).
  [[nodiscard]] Rgb colour(double value) const { return ramp_colour(position(value)); }
  /// Ticks for a colour bar, bottom first. Log: both ends and every 1, 2, 5 x 10^k
  /// inside (only the powers of ten when the range spans more than two decades) not
  /// crowding an end; linear: 0, 1/4 ... 4/4 of the maximum.
  [[nodiscard]] std::vector<ScaleTick> ticks() const;
  /// One line for the legend, e.g. "risk, log scale from 5.2 to 83.3".
  [[nodiscard]] std::string description() const;
};

/// The log scale over `values` (finite ones; NaN and inf ignored): max = the largest,
/// min = the smallest positive one but at most `decades` decades below the max. An
/// all-zero set gives [1e-3, 1].
[[nodiscard]] ColourScale log_scale_of(const std::vector<double>& values, int decades);

/// A value in 3 significant digits without trailing zeros ("338", "0.05", "1.2e+03").
[[nodiscard]] std::string format_value(double value);

}  // namespace cooperrisk::eval
