// PCD point clouds through PCL (the only file that includes PCL). check_pcd_header
// (pcd_header.cpp) vets the file first, because PCL crashes on some malformed headers and
// reads unparsable ASCII values as 0. The cloud is then read into the untyped
// PCLPointCloud2 and the four fields are extracted here, so a missing field is an error
// instead of PCL's silent zero-fill, and any numeric field type works.
#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>

#include <array>
#include <cmath>
#include <cstring>
#include <exception>
#include <filesystem>
#include <optional>
#include <system_error>

#include "opv2v_detail.hpp"

namespace cooperrisk::io::detail {
namespace {

template <typename T>
float load_as_float(const std::uint8_t* p) {
  T v{};
  std::memcpy(&v, p, sizeof(T));
  return static_cast<float>(v);
}

// Size in bytes of a PCL field type; 0 if unsupported.
std::size_t type_size(std::uint8_t type) {
  using F = pcl::PCLPointField;
  switch (type) {
    case F::INT8:
    case F::UINT8:
      return 1;
    case F::INT16:
    case F::UINT16:
      return 2;
    case F::INT32:
    case F::UINT32:
    case F::FLOAT32:
      return 4;
    case F::FLOAT64:
      return 8;
    default:
      return 0;
  }
}

float load(std::uint8_t type, const std::uint8_t* p) {
  using F = pcl::PCLPointField;
  switch (type) {
    case F::INT8:
      return load_as_float<std::int8_t>(p);
    case F::UINT8:
      return load_as_float<std::uint8_t>(p);
    case F::INT16:
      return load_as_float<std::int16_t>(p);
    case F::UINT16:
      return load_as_float<std::uint16_t>(p);
    case F::INT32:
      return load_as_float<std::int32_t>(p);
    case F::UINT32:
      return load_as_float<std::uint32_t>(p);
    case F::FLOAT32:
      return load_as_float<float>(p);
    default:
      return load_as_float<double>(p);
  }
}

struct Field {
  std::size_t offset{0};
  std::uint8_t type{0};
};

std::string field_names(const pcl::PCLPointCloud2& cloud) {
  std::string s;
  for (const auto& f : cloud.fields) s += (s.empty() ? "" : " ") + f.name;
  return s.empty() ? "none" : s;
}

// Field `name` of the cloud, checked to lie inside a point; the error is in `problem`.
std::optional<Field> find_field(const pcl::PCLPointCloud2& cloud, const std::string& name,
                                std::string& problem) {
  for (const auto& f : cloud.fields) {
    if (f.name != name) continue;
    const std::size_t size = type_size(f.datatype);
    if (size == 0) {
      problem = "field '" + name + "' has unsupported type " + std::to_string(f.datatype);
    } else if (f.offset + size > cloud.point_step) {
      problem = "field '" + name + "' lies outside the point (offset " + std::to_string(f.offset) +
                ", point size " + std::to_string(cloud.point_step) + ")";
    } else {
      return Field{f.offset, f.datatype};
    }
    return std::nullopt;
  }
  problem = "missing field '" + name + "' (fields: " + field_names(cloud) + ")";
  return std::nullopt;
}

}  // namespace

ReadResult<Opv2vPointCloud> read_pcd_point_cloud(const std::string& path,
                                                 const std::string& source) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return {std::nullopt,
            source + ": cannot open file '" + path + "' (missing or not a regular file)"};
  }
  PcdHeader header;
  if (auto problem = check_pcd_header(path, header); !problem.empty()) {
    const bool truncated = problem.rfind("truncated", 0) == 0;
    return {std::nullopt, source + (truncated ? ": " : ": unreadable PCD file: ") + problem};
  }
  pcl::PCLPointCloud2 cloud;
  try {
    pcl::PCDReader reader;
    if (reader.read(path, cloud) < 0) {
      // PCL prints its reason on stderr only.
      return {std::nullopt, source + ": unreadable PCD file: PCL cannot read the " + header.data +
                                " point data (its reason is on stderr)"};
    }
  } catch (const std::exception& e) {
    return {std::nullopt, source + ": unreadable PCD file: " + e.what()};
  }
  std::string problem;
  std::array<Field, 4> fields{};
  const std::array<const char*, 4> names = {"x", "y", "z", "intensity"};
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto f = find_field(cloud, names[i], problem);
    if (!f) return {std::nullopt, source + ": " + problem};
    fields[i] = *f;
  }
  const std::size_t width = cloud.width;
  const std::size_t height = cloud.height;
  if (static_cast<std::size_t>(cloud.point_step) * width > cloud.row_step ||
      static_cast<std::size_t>(cloud.row_step) * height > cloud.data.size()) {
    return {std::nullopt, source + ": truncated point cloud (" + std::to_string(cloud.data.size()) +
                              " bytes of data for " + std::to_string(width * height) + " points)"};
  }
  Opv2vPointCloud out;
  out.points.reserve(width * height);
  for (std::size_t row = 0; row < height; ++row) {
    for (std::size_t col = 0; col < width; ++col) {
      const std::uint8_t* p = cloud.data.data() + row * cloud.row_step + col * cloud.point_step;
      std::array<float, 4> v{};
      for (std::size_t i = 0; i < 4; ++i) v[i] = load(fields[i].type, p + fields[i].offset);
      if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]) ||
          !std::isfinite(v[3])) {
        ++out.dropped_points;
        continue;
      }
      out.points.push_back({v[0], v[1], v[2], v[3]});
    }
  }
  return {std::move(out), {}};
}

}  // namespace cooperrisk::io::detail
