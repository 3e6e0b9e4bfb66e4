# The agent node (one CAV or roadside unit) and its process, cooperrisk-agent.
add_library(cooperrisk_agent_node STATIC src/agent_node.cpp)
target_include_directories(cooperrisk_agent_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cooperrisk_agent_node PUBLIC cooperrisk_perception cooperrisk_perception_adapters cooperrisk_agent_sensor cooperrisk_detector_model cooperrisk_link
                      cooperrisk_lidar cooperrisk_world cooperrisk_bus PRIVATE cooperrisk_geometry cooperrisk_warnings)

add_executable(cooperrisk-agent main.cpp)
target_link_libraries(cooperrisk-agent PRIVATE cooperrisk_node_cli cooperrisk_agent_node cooperrisk_bus_factory cooperrisk_core
                      CLI11::CLI11 cooperrisk_warnings)
