#pragma once
// A built-in 5 x 7 bitmap font (printable ASCII, 32-126) for figure labels such as
// "t = 1.5 s": no font files, no dependencies, the same pixels everywhere.
//
// Metrics at scale s: a glyph is 5 s wide and 7 s high, the pen advances 6 s per
// character (one column of spacing); lowercase descenders are lifted into the 7 rows.
// Characters outside 32-126 are drawn as a hollow box. Newlines are not interpreted.

#include <array>
#include <cstdint>
#include <string_view>

#include "cooperrisk/eval/raster.hpp"

namespace cooperrisk::eval {

inline constexpr int kGlyphWidth = 5;
inline constexpr int kGlyphHeight = 7;
inline constexpr int kGlyphAdvance = 6;

/// The rows of `c`'s glyph, top first; bit 4 is the leftmost column.
[[nodiscard]] std::array<std::uint8_t, kGlyphHeight> glyph_rows(char c);

/// Width of `text` in pixels at `scale` (without the trailing spacing column).
[[nodiscard]] int text_width(std::string_view text, int scale = 1);

/// Draws `text` with its top-left corner at (x, y); each font dot is a scale x scale
/// block of `colour`.
void draw_text(Raster& raster, int x, int y, std::string_view text, Rgb colour, int scale = 1);

}  // namespace cooperrisk::eval
