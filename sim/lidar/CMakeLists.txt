# Spinning-LiDAR ray casting against boxes, extruded polygons and the ground (pure C++).
add_library(cooperrisk_lidar STATIC
  src/lidar.cpp
  src/lidar_config.cpp
  src/lidar_geometry.cpp
  src/lidar_ray_cast.cpp
  src/lidar_visibility.cpp)
add_library(cooperrisk::lidar ALIAS cooperrisk_lidar)
target_include_directories(cooperrisk_lidar PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# map only for the map::Occluder type in the scene.
target_link_libraries(cooperrisk_lidar PUBLIC cooperrisk_map PRIVATE cooperrisk_geometry cooperrisk_warnings)
