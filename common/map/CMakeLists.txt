# Lane graph: lanes, crosswalks, static occluders and the queries on them (pure C++, no deps).
add_library(cooperrisk_map STATIC
  src/polyline.cpp
  src/lane_graph.cpp)
add_library(cooperrisk::map ALIAS cooperrisk_map)
target_include_directories(cooperrisk_map PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(cooperrisk_map PUBLIC cxx_std_20)
target_link_libraries(cooperrisk_map PRIVATE cooperrisk_warnings)
