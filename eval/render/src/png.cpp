#include "cooperrisk/eval/png.hpp"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <fstream>
#include <string_view>

namespace cooperrisk::eval {
namespace {

constexpr std::array<std::uint32_t, 256> make_crc_table() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t n = 0; n < 256; ++n) {
    std::uint32_t c = n;
    for (int k = 0; k < 8; ++k) c = (c & 1U) != 0 ? 0xEDB88320U ^ (c >> 1) : c >> 1;
    table[n] = c;
  }
  return table;
}
constexpr std::array<std::uint32_t, 256> kCrcTable = make_crc_table();

void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  out.push_back(static_cast<std::uint8_t>(v >> 24));
  out.push_back(static_cast<std::uint8_t>(v >> 16));
  out.push_back(static_cast<std::uint8_t>(v >> 8));
  out.push_back(static_cast<std::uint8_t>(v));
}

void put_chunk(std::vector<std::uint8_t>& out, std::string_view type,
               std::span<const std::uint8_t> data) {
  put_u32(out, static_cast<std::uint32_t>(data.size()));
  const std::size_t type_at = out.size();
  out.insert(out.end(), type.begin(), type.end());
  out.insert(out.end(), data.begin(), data.end());
  put_u32(out, crc32(std::span(out).subspan(type_at)));
}

int paeth(int a, int b, int c) {
  const int p = a + b - c;
  const int pa = std::abs(p - a);
  const int pb = std::abs(p - b);
  const int pc = std::abs(p - c);
  if (pa <= pb && pa <= pc) return a;
  return pb <= pc ? b : c;
}

// One row filtered with `type` (PNG filter 0-4) into `out` (without the type byte).
void filter_row(int type, std::span<const std::uint8_t> row, std::span<const std::uint8_t> prior,
                std::span<std::uint8_t> out) {
  constexpr std::size_t kBpp = 3;
  for (std::size_t i = 0; i < row.size(); ++i) {
    const int a = i >= kBpp ? row[i - kBpp] : 0;
    const int b = prior.empty() ? 0 : prior[i];
    const int c = (i >= kBpp && !prior.empty()) ? prior[i - kBpp] : 0;
    int predicted = 0;
    switch (type) {
      case 1:
        predicted = a;
        break;
      case 2:
        predicted = b;
        break;
      case 3:
        predicted = (a + b) / 2;
        break;
      case 4:
        predicted = paeth(a, b, c);
        break;
      default:
        break;
    }
    out[i] = static_cast<std::uint8_t>(row[i] - predicted);
  }
}

// The scanlines with their filter-type bytes, the input of the zlib stream.
std::vector<std::uint8_t> filtered_scanlines(const Raster& raster, bool adaptive) {
  const std::size_t stride = static_cast<std::size_t>(raster.width()) * 3;
  const std::span<const std::uint8_t> pixels = raster.bytes();
  std::vector<std::uint8_t> out;
  out.reserve((stride + 1) * static_cast<std::size_t>(raster.height()));
  std::vector<std::uint8_t> candidate(stride);
  std::vector<std::uint8_t> best(stride);
  for (int y = 0; y < raster.height(); ++y) {
    const auto row = pixels.subspan(static_cast<std::size_t>(y) * stride, stride);
    const auto prior = y == 0 ? std::span<const std::uint8_t>{}
                              : pixels.subspan(static_cast<std::size_t>(y - 1) * stride, stride);
    int best_type = 0;
    filter_row(0, row, prior, best);
    if (adaptive) {
      long best_cost = -1;
      for (int type = 0; type <= 4; ++type) {
        filter_row(type, row, prior, candidate);
        long cost = 0;
        for (const std::uint8_t v : candidate) cost += v < 128 ? v : 256 - v;
        if (best_cost < 0 || cost < best_cost) {
          best_cost = cost;
          best_type = type;
          best.swap(candidate);
        }
      }
    }
    out.push_back(static_cast<std::uint8_t>(best_type));
    out.insert(out.end(), best.begin(), best.end());
  }
  return out;
}

// RFC 1950 stream of stored deflate blocks (at most 65535 bytes each).
std::vector<std::uint8_t> stored_zlib_stream(std::span<const std::uint8_t> data) {
  std::vector<std::uint8_t> out = {0x78, 0x01};  // deflate, 32 K window; FCHECK: 0x7801 % 31 == 0
  std::size_t at = 0;
  do {
    const std::size_t n = std::min<std::size_t>(65535, data.size() - at);
    const bool last = at + n == data.size();
    out.push_back(last ? 1 : 0);  // BFINAL, BTYPE = 00
    out.push_back(static_cast<std::uint8_t>(n & 0xFF));
    out.push_back(static_cast<std::uint8_t>(n >> 8));
    out.push_back(static_cast<std::uint8_t>(~n & 0xFF));
    out.push_back(static_cast<std::uint8_t>((~n >> 8) & 0xFF));
    out.insert(out.end(), data.begin() + static_cast<std::ptrdiff_t>(at),
               data.begin() + static_cast<std::ptrdiff_t>(at + n));
    at += n;
  } while (at < data.size());
  put_u32(out, adler32(data));
  return out;
}

std::vector<std::uint8_t> deflated_zlib_stream(std::span<const std::uint8_t> data, int level) {
  uLongf size = compressBound(static_cast<uLong>(data.size()));
  std::vector<std::uint8_t> out(size);
  if (compress2(out.data(), &size, data.data(), static_cast<uLong>(data.size()), level) != Z_OK) {
    return stored_zlib_stream(data);  // only on out-of-memory; stored is always valid
  }
  out.resize(size);
  return out;
}

}  // namespace

std::uint32_t crc32(std::span<const std::uint8_t> bytes, std::uint32_t crc) {
  crc = ~crc;
  for (const std::uint8_t b : bytes) crc = kCrcTable[(crc ^ b) & 0xFFU] ^ (crc >> 8);
  return ~crc;
}

std::uint32_t adler32(std::span<const std::uint8_t> bytes) {
  constexpr std::uint32_t kMod = 65521;
  // 5552 bytes is the longest run whose sums cannot overflow 32 bits before the modulo.
  constexpr std::size_t kBlock = 5552;
  std::uint32_t a = 1;
  std::uint32_t b = 0;
  for (std::size_t at = 0; at < bytes.size(); at += kBlock) {
    const std::size_t end = std::min(bytes.size(), at + kBlock);
    for (std::size_t i = at; i < end; ++i) {
      a += bytes[i];
      b += a;
    }
    a %= kMod;
    b %= kMod;
  }
  return (b << 16) | a;
}

std::vector<std::uint8_t> encode_png(const Raster& raster, const PngOptions& options) {
  if (raster.width() == 0 || raster.height() == 0) return {};
  std::vector<std::uint8_t> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  std::vector<std::uint8_t> header;
  put_u32(header, static_cast<std::uint32_t>(raster.width()));
  put_u32(header, static_cast<std::uint32_t>(raster.height()));
  header.insert(header.end(), {8, 2, 0, 0, 0});  // 8 bit, RGB, deflate, filters, no interlace
  put_chunk(out, "IHDR", header);
  const std::vector<std::uint8_t> scanlines = filtered_scanlines(raster, options.adaptive_filter);
  const int level = std::clamp(options.compression_level, 0, 9);
  const std::vector<std::uint8_t> stream =
      level == 0 ? stored_zlib_stream(scanlines) : deflated_zlib_stream(scanlines, level);
  put_chunk(out, "IDAT", stream);
  put_chunk(out, "IEND", {});
  return out;
}

std::optional<std::string> write_png(const std::filesystem::path& path, const Raster& raster,
                                     const PngOptions& options) {
  const std::vector<std::uint8_t> bytes = encode_png(raster, options);
  if (bytes.empty()) return path.string() + ": an empty raster has no PNG";
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) return path.string() + ": cannot open for writing";
  file.write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
  file.close();
  if (!file) return path.string() + ": write failed";
  return std::nullopt;
}

}  // namespace cooperrisk::eval
