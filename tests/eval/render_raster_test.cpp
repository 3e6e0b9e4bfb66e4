// Raster primitives, the bitmap font and the colour ramp: pixel checks on hand-built
// shapes and a randomized comparison of rotated rectangles with a point-in-box oracle.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "cooperrisk/eval/bitmap_font.hpp"
#include "cooperrisk/eval/colormap.hpp"
#include "cooperrisk/eval/raster.hpp"

namespace cooperrisk::eval {
namespace {

constexpr Rgb kBlack{0, 0, 0};
constexpr Rgb kWhite{255, 255, 255};

int count(const Raster& r, Rgb colour) {
  int n = 0;
  for (int y = 0; y < r.height(); ++y) {
    for (int x = 0; x < r.width(); ++x) n += r.at(x, y) == colour ? 1 : 0;
  }
  return n;
}

TEST(RasterTest, BackgroundSetAndBlend) {
  Raster r(4, 3, {1, 2, 3});
  EXPECT_EQ(r.bytes().size(), 36U);
  EXPECT_EQ(r.at(3, 2), (Rgb{1, 2, 3}));
  r.set(1, 1, kWhite);
  r.set(-1, 0, kWhite);  // ignored
  r.set(4, 0, kWhite);
  EXPECT_EQ(count(r, kWhite), 1);
  Raster b(1, 1, kBlack);
  b.blend(0, 0, kWhite, 0.5);
  EXPECT_EQ(b.at(0, 0), (Rgb{128, 128, 128}));  // 127.5 rounds up
  b.blend(0, 0, kBlack, 2.0);                   // alpha clamped to 1
  EXPECT_EQ(b.at(0, 0), kBlack);
  EXPECT_EQ(Raster(0, 5).bytes().size(), 0U);
}

TEST(RasterTest, AxisAlignedRectanglesCoverPixelCentres) {
  Raster r(12, 10, kBlack);
  // Centre (5, 5), 4 x 2: centres x + 0.5 in [3, 7), y + 0.5 in [4, 6).
  r.fill_rotated_rect({5.0, 5.0}, 4.0, 2.0, 0.0, kWhite);
  EXPECT_EQ(count(r, kWhite), 8);
  for (int x = 3; x <= 6; ++x) {
    EXPECT_EQ(r.at(x, 4), kWhite) << x;
    EXPECT_EQ(r.at(x, 5), kWhite) << x;
  }
  EXPECT_EQ(r.at(2, 4), kBlack);
  EXPECT_EQ(r.at(7, 4), kBlack);
  EXPECT_EQ(r.at(4, 3), kBlack);
  // A quarter turn counter-clockwise puts the long side along the image's y.
  Raster q(12, 10, kBlack);
  q.fill_rotated_rect({5.0, 5.0}, 4.0, 2.0, std::numbers::pi / 2, kWhite);
  EXPECT_EQ(count(q, kWhite), 8);
  EXPECT_EQ(q.at(4, 3), kWhite);
  EXPECT_EQ(q.at(5, 6), kWhite);
  EXPECT_EQ(q.at(3, 4), kBlack);
}

TEST(RasterTest, RotatedRectanglesMatchAPointInBoxOracle) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(5.0, 35.0);
  std::uniform_real_distribution<double> size(0.5, 20.0);
  std::uniform_real_distribution<double> angle(-4.0, 4.0);
  for (int trial = 0; trial < 200; ++trial) {
    const PixelPoint c{pos(rng), pos(rng)};
    const double length = size(rng);
    const double width = size(rng);
    const double a = angle(rng);
    Raster r(40, 40, kBlack);
    r.fill_rotated_rect(c, length, width, a, kWhite);
    for (int y = 0; y < 40; ++y) {
      for (int x = 0; x < 40; ++x) {
        const double dx = x + 0.5 - c.x;
        const double dy = y + 0.5 - c.y;
        const double u = dx * std::cos(a) - dy * std::sin(a);  // along (cos a, -sin a)
        const double v = -dx * std::sin(a) - dy * std::cos(a);
        const double margin_u = std::abs(std::abs(u) - length / 2);
        const double margin_v = std::abs(std::abs(v) - width / 2);
        if (margin_u < 1e-6 || margin_v < 1e-6) continue;  // on the boundary
        const bool inside = std::abs(u) < length / 2 && std::abs(v) < width / 2;
        ASSERT_EQ(r.at(x, y) == kWhite, inside)
            << "trial " << trial << " pixel (" << x << ", " << y << ") centre (" << c.x << ", "
            << c.y << ") length " << length << " width " << width << " angle " << a;
      }
    }
  }
}

TEST(RasterTest, OutlineLeavesTheInsideAlone) {
  Raster r(20, 20, kBlack);
  r.stroke_rotated_rect({10.0, 10.0}, 12.0, 8.0, 0.0, 1.0, kWhite);
  EXPECT_EQ(r.at(10, 10), kBlack);  // inside
  EXPECT_EQ(r.at(4, 10), kWhite);   // left edge x = 4: centre 4.5 within 0.5
  EXPECT_EQ(r.at(15, 10), kWhite);  // right edge x = 16: centre 15.5
  EXPECT_EQ(r.at(10, 6), kWhite);   // top edge y = 6
  EXPECT_EQ(r.at(10, 2), kBlack);
}

TEST(RasterTest, PolylineWidthCapsAndSingleBlend) {
  Raster r(12, 10, kBlack);
  const std::vector<PixelPoint> line = {{2.0, 5.5}, {8.0, 5.5}};
  r.stroke_polyline(line, 0.9, kWhite);
  EXPECT_EQ(count(r, kWhite), 6);  // centres 2.5 ... 7.5 on row 5
  for (int x = 2; x <= 7; ++x) EXPECT_EQ(r.at(x, 5), kWhite);
  // A translucent zig-zag whose segments overlap at the joints: every covered pixel is
  // blended once, so only one grey level appears.
  Raster z(30, 30, kBlack);
  const std::vector<PixelPoint> zig = {{3, 3}, {25, 10}, {3, 17}, {25, 24}};
  z.stroke_polyline(zig, 4.0, kWhite, 0.5);
  const int grey = count(z, {128, 128, 128});
  EXPECT_GT(grey, 100);
  EXPECT_EQ(grey + count(z, kBlack), 900);
  // One point is a dot; a closed triangle includes its last edge.
  Raster d(10, 10, kBlack);
  const std::vector<PixelPoint> dot = {{5.0, 5.0}};
  d.stroke_polyline(dot, 2.0, kWhite);
  EXPECT_EQ(count(d, kWhite), 4);
}

TEST(RasterTest, CircleAndPolygonAndClipping) {
  Raster r(20, 20, kBlack);
  r.fill_circle({10.0, 10.0}, 2.0, kWhite);
  EXPECT_EQ(r.at(9, 9), kWhite);    // centre distance 0.71
  EXPECT_EQ(r.at(11, 10), kWhite);  // 1.58
  EXPECT_EQ(r.at(12, 10), kBlack);  // 2.55
  int oracle = 0;
  for (int y = 0; y < 20; ++y) {
    for (int x = 0; x < 20; ++x) oracle += std::hypot(x + 0.5 - 10, y + 0.5 - 10) <= 2.0 ? 1 : 0;
  }
  EXPECT_EQ(count(r, kWhite), oracle);
  // A triangle with a horizontal edge, and a shape mostly outside the raster.
  Raster t(10, 10, kBlack);
  const std::vector<PixelPoint> tri = {{0, 0}, {10, 0}, {0, 10}};
  t.fill_polygon(tri, kWhite);
  EXPECT_EQ(t.at(0, 0), kWhite);
  EXPECT_EQ(t.at(8, 0), kWhite);  // centre (8.5, 0.5): x + y = 9 < 10
  EXPECT_EQ(t.at(9, 0), kBlack);  // centre (9.5, 0.5): 10 on the edge, right side open
  EXPECT_EQ(t.at(5, 5), kBlack);
  EXPECT_EQ(count(t, kWhite), 45);  // rows of 9, 8, ..., 1 pixels
  Raster c(10, 10, kBlack);
  c.fill_rotated_rect({-5.0, 5.0}, 12.0, 2.0, 0.0, kWhite);  // x in [-11, 1)
  EXPECT_EQ(count(c, kWhite), 2);
  c.fill_circle({1000.0, 1000.0}, 5.0, kWhite);
  EXPECT_EQ(count(c, kWhite), 2);
}

TEST(RasterTest, BlitCopiesAndClips) {
  Raster src(3, 2, kWhite);
  Raster dst(4, 4, kBlack);
  dst.blit(src, 2, 3);
  EXPECT_EQ(count(dst, kWhite), 2);
  EXPECT_EQ(dst.at(3, 3), kWhite);
}

TEST(BitmapFontTest, GlyphsAndMetrics) {
  EXPECT_EQ(text_width("", 1), 0);
  EXPECT_EQ(text_width("ab", 1), 11);
  EXPECT_EQ(text_width("t = 1.5 s", 2), (9 * 6 - 1) * 2);
  Raster r(12, 8, kBlack);
  draw_text(r, 0, 0, "1", kWhite);
  const auto rows = glyph_rows('1');
  for (int y = 0; y < kGlyphHeight; ++y) {
    for (int x = 0; x < kGlyphWidth; ++x) {
      const bool on = (rows[static_cast<std::size_t>(y)] >> (4 - x) & 1U) != 0;
      EXPECT_EQ(r.at(x, y) == kWhite, on) << x << "," << y;
    }
  }
  Raster s(12, 16, kBlack);
  draw_text(s, 0, 0, ".", kWhite, 2);
  EXPECT_EQ(count(s, kWhite), 16);                    // a 2 x 2 dot at scale 2
  EXPECT_EQ(glyph_rows('\x01'), glyph_rows('\x7f'));  // the missing-glyph box
  for (char c = ' '; c < '~'; ++c) {
    if (c != ' ') {
      EXPECT_NE(glyph_rows(c), glyph_rows(' ')) << c;
    }
  }
}

TEST(ColormapTest, RampEndsAndMonotoneLuminance) {
  EXPECT_EQ(ramp_colour(0.0), (Rgb{10, 6, 30}));
  EXPECT_EQ(ramp_colour(1.0), (Rgb{252, 240, 170}));
  EXPECT_EQ(ramp_colour(-3.0), ramp_colour(0.0));
  EXPECT_EQ(ramp_colour(7.0), ramp_colour(1.0));
  EXPECT_EQ(ramp_colour(std::nan("")), ramp_colour(0.0));
  double previous = -1.0;
  for (int k = 0; k <= 255; ++k) {
    const double l = relative_luminance(ramp_colour(k / 255.0));
    EXPECT_GT(l, previous) << k;
    previous = l;
  }
}

TEST(ColormapTest, LogAndLinearScales) {
  const ColourScale log{ScaleKind::kLog, 0.338, 338.0};
  EXPECT_DOUBLE_EQ(log.position(338.0), 1.0);
  EXPECT_NEAR(log.position(33.8), 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(log.position(0.338), 0.0, 1e-12);
  EXPECT_EQ(log.position(0.01), 0.0);
  EXPECT_EQ(log.position(0.0), 0.0);
  EXPECT_EQ(log.position(1e9), 1.0);
  const auto ticks = log.ticks();  // 3 decades: the ends and the powers of ten
  std::vector<std::string> labels;
  for (const auto& t : ticks) labels.push_back(t.label);
  EXPECT_EQ(labels, (std::vector<std::string>{"0.338", "1", "10", "100", "338"}));
  EXPECT_DOUBLE_EQ(ticks.front().position, 0.0);
  EXPECT_DOUBLE_EQ(ticks.back().position, 1.0);
  for (std::size_t i = 1; i < ticks.size(); ++i)
    EXPECT_GT(ticks[i].position, ticks[i - 1].position);
  EXPECT_EQ(log.description(), "risk, log scale from 0.338 to 338");
  // Less than two decades: 1-2-5 ticks.
  labels.clear();
  for (const auto& t : ColourScale{ScaleKind::kLog, 5.2, 83.3}.ticks()) labels.push_back(t.label);
  EXPECT_EQ(labels, (std::vector<std::string>{"5.2", "10", "20", "50", "83.3"}));
  const ColourScale linear{ScaleKind::kLinear, 0.0, 8.0};
  EXPECT_DOUBLE_EQ(linear.position(4.0), 0.5);
  EXPECT_EQ(linear.ticks().size(), 5U);
  EXPECT_EQ(linear.colour(8.0), ramp_colour(1.0));
}

TEST(ColormapTest, LogScaleOfValues) {
  const ColourScale a = log_scale_of({0.0, 5.0, 80.0, std::nan(""), -1.0}, 3);
  EXPECT_DOUBLE_EQ(a.min_value, 5.0);
  EXPECT_DOUBLE_EQ(a.max_value, 80.0);
  const ColourScale b = log_scale_of({1e-9, 100.0}, 3);  // at most 3 decades
  EXPECT_NEAR(b.min_value, 0.1, 1e-12);
  const ColourScale zero = log_scale_of({0.0, 0.0}, 3);  // an all-zero map
  EXPECT_DOUBLE_EQ(zero.max_value, 1.0);
  EXPECT_EQ(zero.position(0.0), 0.0);
  const ColourScale flat = log_scale_of({4.0, 4.0}, 3);
  EXPECT_DOUBLE_EQ(flat.min_value, 0.4);
  EXPECT_EQ(flat.position(4.0), 1.0);
}

}  // namespace
}  // namespace cooperrisk::eval
