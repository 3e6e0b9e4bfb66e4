# Planar and rigid-body geometry shared by every stage: rotated-box BEV IoU (detector
# evaluation, fusion NMS, metrics), convex polygon clipping, pose transforms of boxes.
# Pure C++: depends only on the plain message types (msg::Box3, msg::Pose3).
add_library(cooperrisk_geometry STATIC
  src/bev_iou.cpp
  src/polygon.cpp
  src/transform.cpp)
add_library(cooperrisk::geometry ALIAS cooperrisk_geometry)
target_include_directories(cooperrisk_geometry PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(cooperrisk_geometry PUBLIC cxx_std_20)
target_link_libraries(cooperrisk_geometry PUBLIC cooperrisk_msg PRIVATE cooperrisk_warnings)
