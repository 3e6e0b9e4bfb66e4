# The world: scenario files, world sources (generated traffic, replays) and the world node.
add_library(cooperrisk_world STATIC
  src/generated_world.cpp
  src/kinematic_bicycle.cpp
  src/scenario_site.cpp
  src/world_factory.cpp
  src/world_node.cpp)
add_library(cooperrisk::world ALIAS cooperrisk_world)
target_include_directories(cooperrisk_world PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(cooperrisk_world PUBLIC cxx_std_20)
target_link_libraries(cooperrisk_world PUBLIC cooperrisk_scenario cooperrisk_world_replay cooperrisk_bus
                      PRIVATE cooperrisk_random cooperrisk_warnings)

add_executable(cooperrisk-world main.cpp)
target_link_libraries(cooperrisk-world PRIVATE cooperrisk_node_cli cooperrisk_world cooperrisk_bus_factory cooperrisk_core
                      CLI11::CLI11 cooperrisk_warnings)

include(replay.cmake)
