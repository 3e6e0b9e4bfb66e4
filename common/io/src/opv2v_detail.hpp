// Internal pieces of the OPV2V reader (not public): the YAML frame parser and the two
// point-cloud readers. Everything is in the file's own (kCarla) convention; conversion
// happens in load_opv2v_frame.
#pragma once
#include <string>
#include <string_view>
#include <vector>

#include "cooperrisk/io/opv2v.hpp"

namespace cooperrisk::io::detail {

/// Fills frame.lidar_pose, true_ego_pose and objects (kCarla, radians, m/s) from the YAML
/// text; `source` prefixes messages. Returns the error, empty on success.
[[nodiscard]] std::string parse_opv2v_yaml(std::string_view text, const std::string& source,
                                           SpeedUnit speed_unit, Opv2vFrame& frame);

/// float32 x,y,z,intensity rows; non-finite rows dropped and counted.
[[nodiscard]] ReadResult<Opv2vPointCloud> read_bin_point_cloud(const std::string& path,
                                                               const std::string& source);

/// What check_pcd_header found (ASCII header of a PCD file).
struct PcdHeader {
  std::vector<std::string> fields;
  std::size_t width{0};
  std::size_t height{1};
  std::size_t points{0};
  std::size_t point_bytes{0};
  std::string data;            ///< ascii, binary or binary_compressed
  std::size_t data_offset{0};  ///< first byte after the DATA line
};

/// Empty if the header of PCD file `path` is consistent (known keys, equal-length field
/// lists, WIDTH x HEIGHT = POINTS, a binary payload large enough); else the problem.
[[nodiscard]] std::string check_pcd_header(const std::string& path, PcdHeader& header);

/// PCD through PCL (its headers only in opv2v_pcd.cpp).
[[nodiscard]] ReadResult<Opv2vPointCloud> read_pcd_point_cloud(const std::string& path,
                                                               const std::string& source);

}  // namespace cooperrisk::io::detail
