# Built-in scenarios: junction layouts and the microscopic traffic simulation (pure C++).
add_library(cooperrisk_scenario STATIC
  src/layout.cpp
  src/traffic_sim.cpp)
add_library(cooperrisk::scenario ALIAS cooperrisk_scenario)
target_include_directories(cooperrisk_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(cooperrisk_scenario PUBLIC cxx_std_20)
target_link_libraries(cooperrisk_scenario PUBLIC cooperrisk_map cooperrisk_traffic cooperrisk_msg
                      PRIVATE cooperrisk_warnings)
