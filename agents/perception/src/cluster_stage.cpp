// Voxel grid, Euclidean clustering and the mapping of clusters back to their points.
#include <pcl/PointIndices.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>

#include "cooperrisk/agents/detector_stages.hpp"
#include "pcl_convert.hpp"

namespace cooperrisk::agents {
namespace {

// The cell PCL's VoxelGrid puts a point in: floor(coordinate * (1 / leaf)) in float, as
// in VoxelGrid::applyFilter (its offset by the grid minimum does not change the cell).
// Packed into 21 bits per axis, which covers +-2^20 cells (+-100 km at 0.1 m).
std::int64_t cell_key(const PointXYZI& p, float inverse_leaf) {
  const auto cell = [&](float x) {
    return static_cast<std::int64_t>(std::floor(x * inverse_leaf)) + (std::int64_t{1} << 20);
  };
  return (cell(p.x) << 42) | (cell(p.y) << 21) | cell(p.z);
}

}  // namespace

PointCloud voxel_downsample(const PointCloud& points, double leaf_m) {
  if (points.empty()) return {};
  const auto input = detail::to_pcl_xyzi(points);
  pcl::VoxelGrid<pcl::PointXYZI> grid;
  const auto leaf = static_cast<float>(leaf_m);
  grid.setLeafSize(leaf, leaf, leaf);
  grid.setInputCloud(input);
  pcl::PointCloud<pcl::PointXYZI> output;
  grid.filter(output);
  PointCloud out;
  out.reserve(output.size());
  for (const auto& p : output) out.push_back({p.x, p.y, p.z, p.intensity});
  return out;
}

std::vector<ClusterIndices> euclidean_clusters(const PointCloud& points, double tolerance_m) {
  if (points.empty()) return {};
  const auto cloud = detail::to_pcl_xyz(points);
  auto tree = pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>(/*sorted=*/false);
  tree->setInputCloud(cloud);
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> extraction;
  extraction.setClusterTolerance(tolerance_m);
  extraction.setMinClusterSize(1);
  extraction.setMaxClusterSize(std::numeric_limits<pcl::uindex_t>::max());
  extraction.setSearchMethod(tree);
  extraction.setInputCloud(cloud);
  std::vector<pcl::PointIndices> found;
  extraction.extract(found);
  std::vector<ClusterIndices> out;
  out.reserve(found.size());
  for (const pcl::PointIndices& c : found) {
    ClusterIndices indices;
    indices.reserve(c.indices.size());
    for (const auto i : c.indices) indices.push_back(static_cast<std::uint32_t>(i));
    out.push_back(std::move(indices));
  }
  return out;
}

std::vector<PointCloud> gather_cluster_points(const std::vector<ClusterIndices>& clusters,
                                              const PointCloud& voxels, const PointCloud& obstacles,
                                              double leaf_m, std::uint32_t min_points) {
  std::vector<PointCloud> out(clusters.size());
  if (leaf_m <= 0.0) {
    for (std::size_t c = 0; c < clusters.size(); ++c) {
      for (const std::uint32_t i : clusters[c]) out[c].push_back(obstacles[i]);
    }
  } else {
    const float inverse_leaf = 1.0F / static_cast<float>(leaf_m);
    std::unordered_map<std::int64_t, std::uint32_t> cluster_of_cell;
    cluster_of_cell.reserve(voxels.size() * 2);
    for (std::size_t c = 0; c < clusters.size(); ++c) {
      for (const std::uint32_t i : clusters[c]) {
        cluster_of_cell.emplace(cell_key(voxels[i], inverse_leaf), static_cast<std::uint32_t>(c));
      }
    }
    // A centroid that rounding put in a neighbouring cell loses its points here; the
    // counts are then a little low, never wrong in sign.
    for (const PointXYZI& p : obstacles) {
      const auto it = cluster_of_cell.find(cell_key(p, inverse_leaf));
      if (it != cluster_of_cell.end()) out[it->second].push_back(p);
    }
  }
  std::erase_if(out, [&](const PointCloud& c) { return c.size() < min_points; });
  return out;
}

}  // namespace cooperrisk::agents
