cooperrisk_add_gtest(sim_idm_test SOURCES idm_test.cpp LIBRARIES cooperrisk_traffic LABELS unit)
cooperrisk_add_gtest(sim_traffic_sim_test SOURCES traffic_sim_test.cpp
                     LIBRARIES cooperrisk_scenario LABELS unit)
cooperrisk_add_gtest(sim_lidar_config_test SOURCES lidar_config_test.cpp
                     LIBRARIES cooperrisk_lidar cooperrisk_core LABELS unit)
cooperrisk_add_gtest(sim_lidar_ray_cast_test SOURCES lidar_ray_cast_test.cpp
                     LIBRARIES cooperrisk_lidar LABELS unit)
cooperrisk_add_gtest(sim_lidar_scan_test SOURCES lidar_scan_test.cpp
                     LIBRARIES cooperrisk_lidar LABELS unit)
cooperrisk_add_gtest(sim_lidar_visibility_test SOURCES lidar_visibility_test.cpp
                     LIBRARIES cooperrisk_lidar LABELS unit)

if(COOPERRISK_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(cooperrisk_lidar_bench ${PROJECT_SOURCE_DIR}/tests/bench/lidar_bench.cpp)
  target_link_libraries(cooperrisk_lidar_bench PRIVATE cooperrisk_lidar benchmark::benchmark
                        cooperrisk_warnings)
  # Smoke run in the suite (the numbers come from running it by hand; sim/lidar/README.md).
  add_test(NAME bench_lidar_smoke COMMAND cooperrisk_lidar_bench --benchmark_min_time=0.01)
  set_tests_properties(bench_lidar_smoke PROPERTIES LABELS unit)
endif()
cooperrisk_add_gtest(sim_layout_test SOURCES layout_test.cpp LIBRARIES cooperrisk_scenario LABELS unit)
cooperrisk_add_gtest(sim_world_test SOURCES world_test.cpp LIBRARIES cooperrisk_world LABELS unit)
target_compile_definitions(sim_world_test PRIVATE
  COOPERRISK_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")

if(COOPERRISK_BUILD_BENCHMARKS)
  add_executable(cooperrisk_sim_bench ${PROJECT_SOURCE_DIR}/tests/bench/sim_bench.cpp)
  target_link_libraries(cooperrisk_sim_bench PRIVATE cooperrisk_world benchmark::benchmark
                        cooperrisk_warnings)
  add_test(NAME bench_sim_smoke COMMAND cooperrisk_sim_bench --benchmark_min_time=0.01)
  set_tests_properties(bench_sim_smoke PROPERTIES LABELS unit)
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/replay.cmake)
