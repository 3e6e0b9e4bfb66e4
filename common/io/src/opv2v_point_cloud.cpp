// .bin point clouds (KITTI-style float32 rows) and the extension dispatch.
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "opv2v_detail.hpp"

namespace cooperrisk::io {
namespace detail {

// The files are little-endian float32; every supported target is little-endian too.
static_assert(std::endian::native == std::endian::little, "the .bin reader assumes little-endian");

ReadResult<Opv2vPointCloud> read_bin_point_cloud(const std::string& path,
                                                 const std::string& source) {
  constexpr std::uintmax_t kRowBytes = 4 * sizeof(float);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return {std::nullopt,
            source + ": cannot open file '" + path + "' (missing or not a regular file)"};
  }
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) return {std::nullopt, source + ": cannot read file '" + path + "': " + ec.message()};
  if (size % kRowBytes != 0) {
    return {std::nullopt, source + ": truncated point cloud (" + std::to_string(size) +
                              " bytes is not a multiple of 16, the size of one float32 " +
                              "x,y,z,intensity row)"};
  }
  std::vector<char> bytes(static_cast<std::size_t>(size));
  std::ifstream in(path, std::ios::binary);
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!in || static_cast<std::uintmax_t>(in.gcount()) != size) {
    return {std::nullopt, source + ": cannot read file '" + path + "'"};
  }
  Opv2vPointCloud cloud;
  const std::size_t rows = bytes.size() / kRowBytes;
  cloud.points.reserve(rows);
  for (std::size_t r = 0; r < rows; ++r) {
    std::array<float, 4> v{};
    std::memcpy(v.data(), bytes.data() + r * kRowBytes, kRowBytes);
    if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]) ||
        !std::isfinite(v[3])) {
      ++cloud.dropped_points;
      continue;
    }
    cloud.points.push_back({v[0], v[1], v[2], v[3]});
  }
  return {std::move(cloud), {}};
}

}  // namespace detail

ReadResult<Opv2vPointCloud> read_opv2v_point_cloud(const std::string& path,
                                                   const std::string& display_name) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".pcd") return detail::read_pcd_point_cloud(path, display_name);
  if (ext == ".bin") return detail::read_bin_point_cloud(path, display_name);
  return {std::nullopt,
          display_name + ": unknown point cloud format '" + ext + "' (expected .pcd or .bin)"};
}

}  // namespace cooperrisk::io
