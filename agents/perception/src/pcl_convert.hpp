#pragma once
// Copies between the detector's PointCloud and PCL clouds (private: PCL never leaves src/).

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "cooperrisk/agents/point_cloud.hpp"

namespace cooperrisk::agents::detail {

inline pcl::PointCloud<pcl::PointXYZ>::Ptr to_pcl_xyz(const PointCloud& points) {
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    (*cloud)[i].x = points[i].x;
    (*cloud)[i].y = points[i].y;
    (*cloud)[i].z = points[i].z;
  }
  cloud->width = static_cast<std::uint32_t>(points.size());
  cloud->height = 1;
  cloud->is_dense = true;
  return cloud;
}

inline pcl::PointCloud<pcl::PointXYZI>::Ptr to_pcl_xyzi(const PointCloud& points) {
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZI>>();
  cloud->resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    (*cloud)[i].x = points[i].x;
    (*cloud)[i].y = points[i].y;
    (*cloud)[i].z = points[i].z;
    (*cloud)[i].intensity = points[i].intensity;
  }
  cloud->width = static_cast<std::uint32_t>(points.size());
  cloud->height = 1;
  cloud->is_dense = true;
  return cloud;
}

}  // namespace cooperrisk::agents::detail
