# cooperrisk_io: CommonRoad 2020a XML reader (lanelets, dynamic obstacles), lanelet ->
# LaneGraph, and the tracks CSV reader/writer. tinyxml2 is a private dependency: it never
# appears in a public header.
find_library(TINYXML2_LIBRARY tinyxml2 REQUIRED)
find_path(TINYXML2_INCLUDE_DIR tinyxml2.h REQUIRED)

add_library(cooperrisk_io STATIC
  src/commonroad_reader.cpp
  src/commonroad_lane_graph.cpp
  src/text_file.cpp
  src/tracks_csv.cpp
  src/tracks_convert.cpp)
add_library(cooperrisk::io ALIAS cooperrisk_io)
target_include_directories(cooperrisk_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(cooperrisk_io SYSTEM PRIVATE ${TINYXML2_INCLUDE_DIR})
target_compile_features(cooperrisk_io PUBLIC cxx_std_20)
target_link_libraries(cooperrisk_io PUBLIC cooperrisk_map cooperrisk_msg
                      PRIVATE ${TINYXML2_LIBRARY} cooperrisk_warnings)

# cooperrisk_io_opv2v: OPV2V / V2X-Real / V2XPnP folders (YAML + PCD/BIN LiDAR) and the
# CARLA <-> right-handed transforms. A separate target because PCL's io library drags in
# VTK, Boost and OpenNI at link time; users of the CommonRoad/CSV readers do not pay for it.
# yaml-cpp and PCL are private: no public header includes them.
find_package(PCL 1.13 REQUIRED COMPONENTS common io)
add_library(cooperrisk_io_opv2v STATIC
  src/carla_transform.cpp
  src/opv2v_dataset.cpp
  src/opv2v_yaml.cpp
  src/opv2v_point_cloud.cpp
  src/opv2v_pcd.cpp
  src/pcd_header.cpp)
add_library(cooperrisk::io_opv2v ALIAS cooperrisk_io_opv2v)
target_include_directories(cooperrisk_io_opv2v PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(cooperrisk_io_opv2v PUBLIC cxx_std_20)
target_link_libraries(cooperrisk_io_opv2v PUBLIC cooperrisk_io cooperrisk_msg
                      PRIVATE yaml-cpp pcl_common pcl_io cooperrisk_warnings)
