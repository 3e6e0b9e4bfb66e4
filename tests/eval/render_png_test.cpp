// The PNG encoder: CRC-32 and Adler-32 against known values and zlib, and round trips —
// stored blocks read back by the minimal decoder below, deflate by zlib's inflate —
// checking the signature, every chunk's CRC, IHDR and every pixel.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <string_view>

#include "cooperrisk/eval/png.hpp"

namespace cooperrisk::eval {
namespace {

std::span<const std::uint8_t> as_bytes(std::string_view s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

std::uint32_t read_u32(const std::vector<std::uint8_t>& b, std::size_t at) {
  return (std::uint32_t{b[at]} << 24) | (std::uint32_t{b[at + 1]} << 16) |
         (std::uint32_t{b[at + 2]} << 8) | b[at + 3];
}

struct Decoded {
  std::uint32_t width = 0, height = 0;
  std::vector<std::uint8_t> header;  // IHDR data
  std::vector<std::uint8_t> zlib;    // concatenated IDAT data
  std::vector<std::string> chunk_types;
};

// Splits a PNG into chunks, checking the signature and every CRC.
Decoded read_chunks(const std::vector<std::uint8_t>& png) {
  Decoded d;
  const std::uint8_t signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  EXPECT_GE(png.size(), 8U);
  EXPECT_EQ(std::memcmp(png.data(), signature, 8), 0);
  std::size_t at = 8;
  while (at + 12 <= png.size()) {
    const std::uint32_t length = read_u32(png, at);
    const std::string type(png.begin() + static_cast<std::ptrdiff_t>(at + 4),
                           png.begin() + static_cast<std::ptrdiff_t>(at + 8));
    const auto body = std::span(png).subspan(at + 4, 4 + length);
    EXPECT_EQ(read_u32(png, at + 8 + length),
              ::crc32(0L, body.data(), static_cast<uInt>(body.size())))
        << type;
    const auto data = body.subspan(4);
    if (type == "IHDR") d.header.assign(data.begin(), data.end());
    if (type == "IDAT") d.zlib.insert(d.zlib.end(), data.begin(), data.end());
    d.chunk_types.push_back(type);
    at += 12 + length;
  }
  EXPECT_EQ(at, png.size());
  EXPECT_EQ(d.header.size(), 13U);
  if (d.header.size() == 13) {
    d.width = read_u32(d.header, 0);
    d.height = read_u32(d.header, 4);
  }
  return d;
}

// RFC 1950 with stored deflate blocks only: header, blocks (LEN and ~LEN), Adler-32.
std::vector<std::uint8_t> inflate_stored(const std::vector<std::uint8_t>& z) {
  std::vector<std::uint8_t> out;
  EXPECT_GE(z.size(), 6U);
  EXPECT_EQ(z[0] & 0x0F, 8);                // deflate
  EXPECT_EQ(((z[0] << 8) | z[1]) % 31, 0);  // FCHECK
  std::size_t at = 2;
  bool last = false;
  while (!last && at + 5 <= z.size()) {
    last = (z[at] & 1) != 0;
    EXPECT_EQ(z[at] >> 1 & 3, 0) << "not a stored block";
    const unsigned len = z[at + 1] | (z[at + 2] << 8);
    const unsigned nlen = z[at + 3] | (z[at + 4] << 8);
    EXPECT_EQ(len ^ 0xFFFFU, nlen);
    at += 5;
    out.insert(out.end(), z.begin() + static_cast<std::ptrdiff_t>(at),
               z.begin() + static_cast<std::ptrdiff_t>(at + len));
    at += len;
  }
  EXPECT_TRUE(last);
  EXPECT_EQ(at + 4, z.size());
  EXPECT_EQ(read_u32(z, at), ::adler32(1L, out.data(), static_cast<uInt>(out.size())));
  return out;
}

std::vector<std::uint8_t> inflate_zlib(const std::vector<std::uint8_t>& z, std::size_t size) {
  std::vector<std::uint8_t> out(size + 1);
  uLongf n = out.size();
  EXPECT_EQ(uncompress(out.data(), &n, z.data(), static_cast<uLong>(z.size())), Z_OK);
  out.resize(n);
  return out;
}

// Undoes the PNG filters (types 0-4), 3 bytes per pixel.
std::vector<std::uint8_t> unfilter(const std::vector<std::uint8_t>& data, std::uint32_t width,
                                   std::uint32_t height) {
  const std::size_t stride = std::size_t{width} * 3;
  EXPECT_EQ(data.size(), (stride + 1) * height);
  std::vector<std::uint8_t> out(stride * height);
  for (std::size_t y = 0; y < height; ++y) {
    const int type = data[y * (stride + 1)];
    EXPECT_LE(type, 4);
    for (std::size_t i = 0; i < stride; ++i) {
      const int a = i >= 3 ? out[y * stride + i - 3] : 0;
      const int b = y > 0 ? out[(y - 1) * stride + i] : 0;
      const int c = (i >= 3 && y > 0) ? out[(y - 1) * stride + i - 3] : 0;
      int pred = 0;
      if (type == 1) pred = a;
      if (type == 2) pred = b;
      if (type == 3) pred = (a + b) / 2;
      if (type == 4) {
        const int p = a + b - c;
        const int pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
        pred = (pa <= pb && pa <= pc) ? a : (pb <= pc ? b : c);
      }
      out[y * stride + i] = static_cast<std::uint8_t>(data[y * (stride + 1) + 1 + i] + pred);
    }
  }
  return out;
}

// Random noise in one half, smooth gradients in the other: every filter type gets chosen.
Raster test_image(int width, int height, unsigned seed) {
  Raster r(width, height);
  std::mt19937 rng(seed);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      if (y % 2 == 0) {
        r.set(x, y,
              {static_cast<std::uint8_t>(rng()), static_cast<std::uint8_t>(rng()),
               static_cast<std::uint8_t>(rng())});
      } else {
        r.set(x, y,
              {static_cast<std::uint8_t>(x * 3), static_cast<std::uint8_t>(y * 5),
               static_cast<std::uint8_t>(x + y)});
      }
    }
  }
  return r;
}

void expect_round_trip(const Raster& image, const PngOptions& options) {
  const std::vector<std::uint8_t> png = encode_png(image, options);
  const Decoded d = read_chunks(png);
  EXPECT_EQ(d.chunk_types, (std::vector<std::string>{"IHDR", "IDAT", "IEND"}));
  ASSERT_EQ(d.width, static_cast<std::uint32_t>(image.width()));
  ASSERT_EQ(d.height, static_cast<std::uint32_t>(image.height()));
  EXPECT_EQ(d.header[8], 8);   // bit depth
  EXPECT_EQ(d.header[9], 2);   // RGB
  EXPECT_EQ(d.header[12], 0);  // no interlace
  const std::size_t raw = (std::size_t{d.width} * 3 + 1) * d.height;
  const std::vector<std::uint8_t> scanlines =
      options.compression_level == 0 ? inflate_stored(d.zlib) : inflate_zlib(d.zlib, raw);
  const std::vector<std::uint8_t> pixels = unfilter(scanlines, d.width, d.height);
  ASSERT_EQ(pixels.size(), image.bytes().size());
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      const std::size_t i = 3 * (static_cast<std::size_t>(y) * image.width() + x);
      ASSERT_EQ((Rgb{pixels[i], pixels[i + 1], pixels[i + 2]}), image.at(x, y)) << x << "," << y;
    }
  }
}

TEST(PngTest, Crc32KnownValuesAndZlib) {
  EXPECT_EQ(crc32(as_bytes("IEND")), 0xAE426082U);
  EXPECT_EQ(crc32(as_bytes("123456789")), 0xCBF43926U);
  EXPECT_EQ(crc32({}), 0U);
  EXPECT_EQ(crc32(as_bytes("6789"), crc32(as_bytes("12345"))), 0xCBF43926U);  // continues
  std::mt19937 rng(3);
  std::vector<std::uint8_t> data(100003);
  for (auto& b : data) b = static_cast<std::uint8_t>(rng());
  EXPECT_EQ(crc32(data), ::crc32(0L, data.data(), static_cast<uInt>(data.size())));
}

TEST(PngTest, Adler32KnownValuesAndZlib) {
  EXPECT_EQ(adler32(as_bytes("Wikipedia")), 0x11E60398U);
  EXPECT_EQ(adler32({}), 1U);
  std::vector<std::uint8_t> ones(200000, 0xFF);  // worst case for the deferred modulo
  EXPECT_EQ(adler32(ones), ::adler32(1L, ones.data(), static_cast<uInt>(ones.size())));
}

TEST(PngTest, StoredBlocksRoundTrip) {
  expect_round_trip(test_image(7, 5, 1), {0, true});
  expect_round_trip(test_image(1, 1, 2), {0, false});
  // 200 x 120 -> 72 120 bytes of scanlines: two stored blocks.
  expect_round_trip(test_image(200, 120, 3), {0, true});
}

TEST(PngTest, DeflateRoundTrip) {
  expect_round_trip(test_image(7, 5, 4), {6, true});
  expect_round_trip(test_image(300, 40, 5), {9, true});
  expect_round_trip(test_image(64, 64, 6), {1, false});
  // A flat image compresses far below its raw size.
  const Raster flat(400, 300, {10, 6, 30});
  EXPECT_LT(encode_png(flat).size(), 2000U);
  expect_round_trip(flat, {});
}

TEST(PngTest, EmptyRasterAndFiles) {
  EXPECT_TRUE(encode_png(Raster(0, 0)).empty());
  const auto dir = std::filesystem::temp_directory_path() / "cooperrisk_render_png_test";
  std::filesystem::create_directories(dir);
  const Raster image = test_image(9, 4, 7);
  const auto path = dir / "image.png";
  EXPECT_EQ(write_png(path, image), std::nullopt);
  std::ifstream in(path, std::ios::binary);
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                        std::istreambuf_iterator<char>());
  EXPECT_EQ(bytes, encode_png(image));
  const auto error = write_png(dir / "missing" / "x.png", image);
  ASSERT_TRUE(error.has_value());
  EXPECT_NE(error->find("missing/x.png"), std::string::npos) << *error;
  EXPECT_NE(write_png(dir / "empty.png", Raster(0, 3)), std::nullopt);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cooperrisk::eval
