# Helpers shared by the test suites (not part of any product library).
add_library(cooperrisk_test_support STATIC raw_fastdds_writer.cpp)
target_include_directories(cooperrisk_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cooperrisk_test_support PUBLIC cooperrisk_core
                      PRIVATE fastrtps fastcdr cooperrisk_warnings)

# Hand-built lane graphs for the route tests (header only).
add_library(cooperrisk_test_lane_graphs INTERFACE)
target_include_directories(cooperrisk_test_lane_graphs INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cooperrisk_test_lane_graphs INTERFACE cooperrisk_map)
