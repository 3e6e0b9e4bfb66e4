# The planner node (the MPC wired to the bus) and cooperrisk-planner. main.cpp loads the
# scenario (lane graph and the ego's route); the node links the world library only for
# the lock-step report (sim::report_tick).
add_library(cooperrisk_planner_node STATIC src/planner_node.cpp)
target_include_directories(cooperrisk_planner_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cooperrisk_planner_node PUBLIC cooperrisk_planner cooperrisk_bus
                      PRIVATE cooperrisk_world cooperrisk_warnings)

# The scenario's lane graph and the ego's route, for main.cpp and in-process runs.
add_library(cooperrisk_planner_scenario STATIC src/scenario_route.cpp)
target_include_directories(cooperrisk_planner_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cooperrisk_planner_scenario PUBLIC cooperrisk_map
                      PRIVATE cooperrisk_world cooperrisk_core cooperrisk_warnings)

add_executable(cooperrisk-planner main.cpp)
target_link_libraries(cooperrisk-planner PRIVATE cooperrisk_node_cli cooperrisk_planner_node cooperrisk_planner_scenario
                      cooperrisk_bus_factory cooperrisk_core CLI11::CLI11
                      nlohmann_json::nlohmann_json cooperrisk_warnings)
