# Planner tests (planner/): the MPC, its risk sources and the planner node.
cooperrisk_add_gtest(planner_risk_map_field_test PREFIXED SOURCES risk_map_field_test.cpp
                     LIBRARIES cooperrisk_planner LABELS unit)
cooperrisk_add_gtest(planner_mpc_test PREFIXED SOURCES mpc_test.cpp reference_path_test.cpp
                     routes_test.cpp
                     LIBRARIES cooperrisk_planner cooperrisk_test_lane_graphs LABELS unit)
cooperrisk_add_gtest(planner_node_test PREFIXED SOURCES planner_node_test.cpp
                     LIBRARIES cooperrisk_planner_node cooperrisk_world LABELS unit)

if(COOPERRISK_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(cooperrisk_planner_bench ${PROJECT_SOURCE_DIR}/tests/bench/planner_bench.cpp)
  target_link_libraries(cooperrisk_planner_bench PRIVATE cooperrisk_planner benchmark::benchmark
                        cooperrisk_warnings)
  # Smoke run in the suite; the numbers come from running it by hand (docs/performance.md).
  add_test(NAME bench_planner_smoke COMMAND cooperrisk_planner_bench --benchmark_min_time=0.01)
  set_tests_properties(bench_planner_smoke PROPERTIES LABELS unit)
endif()
