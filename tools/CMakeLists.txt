# The cooperrisk command-line front end: command implementations in a library
# (so tests can use them), a thin main.
add_library(cooperrisk_tools STATIC
  src/bench_command.cpp src/bus_bench.cpp src/config_command.cpp src/demo_command.cpp
  src/demo_scene.cpp
  src/echo.cpp src/subprocess.cpp src/watch_command.cpp)
target_include_directories(cooperrisk_tools PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(cooperrisk_tools PUBLIC cooperrisk_bus_factory CLI11::CLI11
                      nlohmann_json::nlohmann_json PRIVATE cooperrisk_warnings)

add_executable(cooperrisk cooperrisk/main.cpp)
target_link_libraries(cooperrisk PRIVATE cooperrisk_tools cooperrisk_warnings)
