# LiDAR object detector (pure C++ over PCL): ground removal, voxel grid, Euclidean
# clustering, oriented box fitting, class from size. PCL is private: no public header
# includes it.
find_package(PCL 1.13 REQUIRED COMPONENTS common filters segmentation search kdtree)

add_library(cooperrisk_perception STATIC
  src/box_fit.cpp
  src/cluster_stage.cpp
  src/ground_stage.cpp
  src/lidar_detector.cpp
  src/lidar_detector_config.cpp
  src/object_stage.cpp
  src/static_stage.cpp)
add_library(cooperrisk::perception ALIAS cooperrisk_perception)
target_include_directories(cooperrisk_perception PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(cooperrisk_perception PUBLIC cxx_std_20)
target_link_libraries(cooperrisk_perception
  PUBLIC cooperrisk_msg cooperrisk_geometry
  PRIVATE pcl_common pcl_filters pcl_segmentation pcl_search pcl_kdtree cooperrisk_warnings)

# Adapters from the simulator's scan and the dataset reader's cloud (separate so that the
# detector itself depends on neither).
add_library(cooperrisk_perception_adapters STATIC src/point_cloud_adapters.cpp)
add_library(cooperrisk::perception_adapters ALIAS cooperrisk_perception_adapters)
target_link_libraries(cooperrisk_perception_adapters
  PUBLIC cooperrisk_perception
  PRIVATE cooperrisk_lidar cooperrisk_io_opv2v cooperrisk_warnings)

# An agent's LiDAR view of a world (sensor preset, scene, scan, static regions, poses):
# shared by the agent node, the detector's tests and benchmarks, and `cooperrisk bench`.
add_library(cooperrisk_agent_sensor STATIC src/agent_sensor.cpp)
add_library(cooperrisk::agent_sensor ALIAS cooperrisk_agent_sensor)
target_link_libraries(cooperrisk_agent_sensor
  PUBLIC cooperrisk_perception cooperrisk_lidar cooperrisk_world
  PRIVATE cooperrisk_warnings)
