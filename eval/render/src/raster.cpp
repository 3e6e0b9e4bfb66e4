#include "cooperrisk/eval/raster.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace cooperrisk::eval {
namespace {

std::uint8_t mix(std::uint8_t dst, std::uint8_t src, double alpha) {
  const double v = (1.0 - alpha) * dst + alpha * src;
  return static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
}

// Squared distance from p to the segment ab.
double segment_distance_sq(double px, double py, PixelPoint a, PixelPoint b) {
  const double dx = b.x - a.x;
  const double dy = b.y - a.y;
  const double len_sq = dx * dx + dy * dy;
  double t = 0.0;
  if (len_sq > 0.0) t = std::clamp(((px - a.x) * dx + (py - a.y) * dy) / len_sq, 0.0, 1.0);
  const double ex = a.x + t * dx - px;
  const double ey = a.y + t * dy - py;
  return ex * ex + ey * ey;
}

}  // namespace

Raster::Raster(int width, int height, Rgb background)
    : width_(std::max(width, 0)), height_(std::max(height, 0)) {
  const auto n = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  pixels_.resize(n * 3);
  for (std::size_t i = 0; i < n; ++i) {
    pixels_[3 * i] = background.r;
    pixels_[3 * i + 1] = background.g;
    pixels_[3 * i + 2] = background.b;
  }
  coverage_.marks.assign(n, 0);
}

Rgb Raster::at(int x, int y) const {
  const std::size_t i = 3 * (static_cast<std::size_t>(y) * width_ + x);
  return {pixels_[i], pixels_[i + 1], pixels_[i + 2]};
}

void Raster::set(int x, int y, Rgb colour) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
  const std::size_t i = 3 * (static_cast<std::size_t>(y) * width_ + x);
  pixels_[i] = colour.r;
  pixels_[i + 1] = colour.g;
  pixels_[i + 2] = colour.b;
}

void Raster::blend(int x, int y, Rgb colour, double alpha) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
  alpha = std::clamp(alpha, 0.0, 1.0);
  const std::size_t i = 3 * (static_cast<std::size_t>(y) * width_ + x);
  pixels_[i] = mix(pixels_[i], colour.r, alpha);
  pixels_[i + 1] = mix(pixels_[i + 1], colour.g, alpha);
  pixels_[i + 2] = mix(pixels_[i + 2], colour.b, alpha);
}

void Raster::fill_block(int x0, int y0, int x1, int y1, Rgb colour, double alpha) {
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, width_);
  y1 = std::min(y1, height_);
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) blend(x, y, colour, alpha);
  }
}

void Raster::mark(int x, int y) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
  Coverage& c = coverage_;
  c.marks[static_cast<std::size_t>(y) * width_ + x] = 1;
  if (c.x0 >= c.x1) {
    c.x0 = x;
    c.y0 = y;
    c.x1 = x + 1;
    c.y1 = y + 1;
    return;
  }
  c.x0 = std::min(c.x0, x);
  c.y0 = std::min(c.y0, y);
  c.x1 = std::max(c.x1, x + 1);
  c.y1 = std::max(c.y1, y + 1);
}

void Raster::composite(Rgb colour, double alpha) {
  Coverage& c = coverage_;
  for (int y = c.y0; y < c.y1; ++y) {
    for (int x = c.x0; x < c.x1; ++x) {
      std::uint8_t& m = c.marks[static_cast<std::size_t>(y) * width_ + x];
      if (m == 0) continue;
      blend(x, y, colour, alpha);
      m = 0;
    }
  }
  c.x0 = c.y0 = c.x1 = c.y1 = 0;
}

void Raster::mark_segment(PixelPoint a, PixelPoint b, double half_width) {
  // Pixel centres (x + 0.5) within half_width of the segment; the box bounds the search.
  const int x_lo = static_cast<int>(std::floor(std::min(a.x, b.x) - half_width - 0.5));
  const int x_hi = static_cast<int>(std::ceil(std::max(a.x, b.x) + half_width - 0.5));
  const int y_lo = static_cast<int>(std::floor(std::min(a.y, b.y) - half_width - 0.5));
  const int y_hi = static_cast<int>(std::ceil(std::max(a.y, b.y) + half_width - 0.5));
  const double limit = half_width * half_width;
  for (int y = std::max(y_lo, 0); y <= std::min(y_hi, height_ - 1); ++y) {
    for (int x = std::max(x_lo, 0); x <= std::min(x_hi, width_ - 1); ++x) {
      if (segment_distance_sq(x + 0.5, y + 0.5, a, b) <= limit) mark(x, y);
    }
  }
}

void Raster::fill_polygon(std::span<const PixelPoint> vertices, Rgb colour, double alpha) {
  if (vertices.size() < 3 || width_ == 0 || height_ == 0) return;
  double y_min = vertices[0].y;
  double y_max = vertices[0].y;
  for (const PixelPoint& v : vertices) {
    y_min = std::min(y_min, v.y);
    y_max = std::max(y_max, v.y);
  }
  const int row_lo = std::max(0, static_cast<int>(std::floor(y_min - 0.5)));
  const int row_hi = std::min(height_ - 1, static_cast<int>(std::ceil(y_max - 0.5)));
  std::vector<double> crossings;
  for (int row = row_lo; row <= row_hi; ++row) {
    const double yc = row + 0.5;
    crossings.clear();
    for (std::size_t i = 0; i < vertices.size(); ++i) {
      const PixelPoint& a = vertices[i];
      const PixelPoint& b = vertices[(i + 1) % vertices.size()];
      // Half-open in y: a vertex on the scan line counts for exactly one of its edges.
      if ((a.y <= yc) == (b.y <= yc)) continue;
      crossings.push_back(a.x + (yc - a.y) / (b.y - a.y) * (b.x - a.x));
    }
    std::sort(crossings.begin(), crossings.end());
    for (std::size_t k = 0; k + 1 < crossings.size(); k += 2) {
      // Pixel centres x + 0.5 in [left, right).
      const int x0 = static_cast<int>(std::ceil(crossings[k] - 0.5));
      const int x1 = static_cast<int>(std::ceil(crossings[k + 1] - 0.5));
      for (int x = std::max(x0, 0); x < std::min(x1, width_); ++x) mark(x, row);
    }
  }
  composite(colour, alpha);
}

std::vector<PixelPoint> rotated_rect_corners(PixelPoint centre, double length, double width,
                                             double angle_rad) {
  // Long axis (cos a, -sin a): counter-clockwise on an image whose y points down; the
  // short axis is that turned by a further 90 degrees, (-sin a, -cos a).
  const double c = std::cos(angle_rad);
  const double s = std::sin(angle_rad);
  const double ux = c * length / 2.0;
  const double uy = -s * length / 2.0;
  const double vx = -s * width / 2.0;
  const double vy = -c * width / 2.0;
  return {{centre.x + ux + vx, centre.y + uy + vy},
          {centre.x - ux + vx, centre.y - uy + vy},
          {centre.x - ux - vx, centre.y - uy - vy},
          {centre.x + ux - vx, centre.y + uy - vy}};
}

void Raster::fill_rotated_rect(PixelPoint centre, double length, double width, double angle_rad,
                               Rgb colour, double alpha) {
  const std::vector<PixelPoint> corners = rotated_rect_corners(centre, length, width, angle_rad);
  fill_polygon(corners, colour, alpha);
}

void Raster::stroke_rotated_rect(PixelPoint centre, double length, double width, double angle_rad,
                                 double line_width, Rgb colour, double alpha) {
  const std::vector<PixelPoint> corners = rotated_rect_corners(centre, length, width, angle_rad);
  stroke_polyline(corners, line_width, colour, alpha, true);
}

void Raster::stroke_polyline(std::span<const PixelPoint> points, double line_width, Rgb colour,
                             double alpha, bool closed) {
  if (points.empty() || line_width <= 0.0) return;
  const double half = line_width / 2.0;
  if (points.size() == 1) {
    mark_segment(points[0], points[0], half);
  }
  for (std::size_t i = 0; i + 1 < points.size(); ++i) mark_segment(points[i], points[i + 1], half);
  if (closed && points.size() > 2) mark_segment(points.back(), points.front(), half);
  composite(colour, alpha);
}

void Raster::fill_circle(PixelPoint centre, double radius, Rgb colour, double alpha) {
  if (radius <= 0.0) return;
  mark_segment(centre, centre, radius);
  composite(colour, alpha);
}

void Raster::blit(const Raster& source, int x, int y) {
  for (int sy = 0; sy < source.height(); ++sy) {
    for (int sx = 0; sx < source.width(); ++sx) set(x + sx, y + sy, source.at(sx, sy));
  }
}

}  // namespace cooperrisk::eval
