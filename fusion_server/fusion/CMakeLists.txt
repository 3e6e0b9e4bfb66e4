# Late fusion library (cooperrisk_fusion): the input gate that vets what agents send,
# and the fusion of their newest frames for one ego (transforms, latency compensation,
# crops, rotated-BEV NMS). Pure C++: plain message structs in, plain structs out.
add_library(cooperrisk_fusion STATIC
  src/bev_nms.cpp
  src/fusion_config.cpp
  src/input_gate.cpp
  src/input_gate_config.cpp
  src/late_fusion.cpp
  src/plausibility.cpp)
add_library(cooperrisk::fusion ALIAS cooperrisk_fusion)
target_include_directories(cooperrisk_fusion PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(cooperrisk_fusion PUBLIC cxx_std_20)
# geometry: bev_iou and the box transforms; polygons in plausibility.hpp.
target_link_libraries(cooperrisk_fusion PUBLIC cooperrisk_msg cooperrisk_geometry
                      PRIVATE cooperrisk_warnings)
