#pragma once
// A PNG encoder for Raster: 8-bit RGB (colour type 2), no interlace, one IDAT chunk.
//
// The zlib stream (RFC 1950) holds either zlib's deflate at `compression_level` 1-9, or,
// at level 0, stored deflate blocks (RFC 1951 BTYPE 00) written here with the
// Adler-32 computed here (no compression; any PNG reader inflates it). Rows are
// filtered (PNG filter types 0-4) with the usual heuristic when `adaptive_filter` is
// set: per row the type whose output has the smallest sum of |signed bytes|; else every
// row uses type 0 (none). Chunk CRCs are computed here (CRC-32, ISO 3309 / PNG spec).
//
// Threading: pure functions.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "cooperrisk/eval/raster.hpp"

namespace cooperrisk::eval {

struct PngOptions {
  /// 0 = stored blocks (no compression), 1-9 = zlib deflate levels (6: zlib's default
  /// trade-off; heatmaps shrink about 10x). Clamped to [0, 9].
  int compression_level = 6;
  /// Choose a PNG filter per row (better compression) instead of none.
  bool adaptive_filter = true;
};

/// CRC-32 of `bytes` continuing from `crc` (0 to start): crc32("IEND") = 0xAE426082.
[[nodiscard]] std::uint32_t crc32(std::span<const std::uint8_t> bytes, std::uint32_t crc = 0);
/// Adler-32 of `bytes` (RFC 1950): adler32("Wikipedia") = 0x11E60398.
[[nodiscard]] std::uint32_t adler32(std::span<const std::uint8_t> bytes);

/// The PNG file of `raster`. An empty raster (0 x 0) has no valid PNG: the result is
/// empty.
[[nodiscard]] std::vector<std::uint8_t> encode_png(const Raster& raster,
                                                   const PngOptions& options = {});

/// encode_png() written to `path` (replaced if it exists). The error names the file,
/// or nullopt on success.
[[nodiscard]] std::optional<std::string> write_png(const std::filesystem::path& path,
                                                   const Raster& raster,
                                                   const PngOptions& options = {});

}  // namespace cooperrisk::eval
