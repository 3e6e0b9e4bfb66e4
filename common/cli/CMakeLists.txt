# The process contract of the role executables (options, DDS profile, ready line,
# signals, exit codes): include/cooperrisk/cli/node_process.hpp.
add_library(cooperrisk_node_cli STATIC src/node_process.cpp)
add_library(cooperrisk::node_cli ALIAS cooperrisk_node_cli)
target_include_directories(cooperrisk_node_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(cooperrisk_node_cli PUBLIC cxx_std_20)
target_link_libraries(cooperrisk_node_cli PUBLIC cooperrisk_bus_factory cooperrisk_core CLI11::CLI11
                      PRIVATE cooperrisk_warnings)
