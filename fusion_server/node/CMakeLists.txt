# The fusion node (wiring of late fusion and tracking to the bus) and cooperrisk-fusion.
add_library(cooperrisk_fusion_node src/fusion_node.cpp)
target_include_directories(cooperrisk_fusion_node PUBLIC include)
target_link_libraries(cooperrisk_fusion_node
  PUBLIC cooperrisk_fusion cooperrisk_tracking cooperrisk_bus cooperrisk_map
  PRIVATE cooperrisk_geometry cooperrisk_world cooperrisk_warnings)

add_executable(cooperrisk-fusion main.cpp)
target_link_libraries(cooperrisk-fusion PRIVATE cooperrisk_node_cli cooperrisk_fusion_node cooperrisk_world cooperrisk_bus_factory
                      cooperrisk_core CLI11::CLI11 cooperrisk_warnings)
