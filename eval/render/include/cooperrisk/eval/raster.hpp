#pragma once
// An 8-bit RGB raster with the few drawing primitives the risk figures need: filled and
// outlined polygons (rotated rectangles), polylines with a width, filled circles, and
// alpha blending.
//
// Coordinates: pixels, x to the right, y DOWN, as doubles. Pixel (x, y) covers
// [x, x + 1) x [y, y + 1); its centre is (x + 0.5, y + 0.5). A primitive covers a pixel
// when the pixel's centre lies inside the shape (no anti-aliasing: the figures are
// heatmaps with a few overlays, and exact coverage keeps the pixel tests exact). Every
// primitive blends each covered pixel exactly once, so a translucent polyline is not
// darker where its segments join.
//
// Blending: out = (1 - alpha) * dst + alpha * colour per channel, alpha in [0, 1]
// (clamped), rounded to nearest. Parts of a shape outside the raster are clipped.
// Threading: a Raster is a plain value; draw from one thread at a time.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace cooperrisk::eval {

struct Rgb {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;
  bool operator==(const Rgb&) const = default;
};

/// A point in pixel coordinates (x right, y down).
struct PixelPoint {
  double x = 0.0;
  double y = 0.0;
};

class Raster {
 public:
  /// A width x height raster filled with `background`. Zero sizes give an empty raster.
  Raster(int width, int height, Rgb background = {});

  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }
  /// Row-major RGB bytes, 3 per pixel, top row first.
  [[nodiscard]] std::span<const std::uint8_t> bytes() const { return pixels_; }

  /// The pixel at (x, y); both must be inside the raster.
  [[nodiscard]] Rgb at(int x, int y) const;
  /// Sets the pixel at (x, y) (ignored outside the raster).
  void set(int x, int y, Rgb colour);
  /// Blends `colour` into the pixel at (x, y) (ignored outside the raster).
  void blend(int x, int y, Rgb colour, double alpha);

  /// Blends the axis-aligned block [x0, x1) x [y0, y1) of whole pixels.
  void fill_block(int x0, int y0, int x1, int y1, Rgb colour, double alpha = 1.0);
  /// A simple or self-intersecting polygon, implicitly closed, even-odd rule.
  void fill_polygon(std::span<const PixelPoint> vertices, Rgb colour, double alpha = 1.0);
  /// A rectangle of `length` along `angle_rad` and `width` across it, centred on
  /// `centre`. `angle_rad` is counter-clockwise as seen on the image: the long axis
  /// points along (cos a, -sin a) in pixels, so the yaw of a y-up frame drawn with y
  /// down passes through unchanged.
  void fill_rotated_rect(PixelPoint centre, double length, double width, double angle_rad,
                         Rgb colour, double alpha = 1.0);
  /// The same rectangle's outline: its closed boundary stroked `line_width` wide.
  void stroke_rotated_rect(PixelPoint centre, double length, double width, double angle_rad,
                           double line_width, Rgb colour, double alpha = 1.0);
  /// Every pixel within line_width / 2 of the polyline (round joins and caps). One point
  /// gives a dot; `closed` adds the segment from the last point back to the first.
  void stroke_polyline(std::span<const PixelPoint> points, double line_width, Rgb colour,
                       double alpha = 1.0, bool closed = false);
  /// Every pixel whose centre is within `radius` of `centre`.
  void fill_circle(PixelPoint centre, double radius, Rgb colour, double alpha = 1.0);
  /// Copies `source` with its top-left corner at (x, y) (clipped).
  void blit(const Raster& source, int x, int y);

 private:
  // Coverage of the primitive being drawn: one byte per pixel plus the bounding box of
  // the marked pixels, so composite() touches each covered pixel once and only the box.
  struct Coverage {
    std::vector<std::uint8_t> marks;
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // [x0, x1) x [y0, y1), empty when x0 >= x1
  };
  void mark(int x, int y);
  void mark_segment(PixelPoint a, PixelPoint b, double half_width);
  void composite(Rgb colour, double alpha);

  int width_ = 0;
  int height_ = 0;
  std::vector<std::uint8_t> pixels_;
  Coverage coverage_;
};

/// The four corners of a rotated rectangle (see Raster::fill_rotated_rect), in order.
[[nodiscard]] std::vector<PixelPoint> rotated_rect_corners(PixelPoint centre, double length,
                                                           double width, double angle_rad);

}  // namespace cooperrisk::eval
