# Tracker and assignment tests (fusion_server/tracking, common/assignment). Included
# from tests/fusion/CMakeLists.txt; paths are relative to this file.
#
# Every ctest name is prefixed with its executable (cooperrisk_add_gtest PREFIXED), so
# `ctest -R <executable>` selects exactly its tests.

find_package(Eigen3 REQUIRED NO_MODULE)

cooperrisk_add_gtest(assignment_test PREFIXED LABELS unit SOURCES ${CMAKE_CURRENT_LIST_DIR}/assignment_test.cpp
                          LIBRARIES cooperrisk_assignment)
cooperrisk_add_gtest(state_history_test PREFIXED LABELS unit
                          SOURCES ${CMAKE_CURRENT_LIST_DIR}/state_history_test.cpp
                          LIBRARIES cooperrisk_tracking)
# Eigen for the NEES (P^-1) in the filter test only.
cooperrisk_add_gtest(tracker_filter_test PREFIXED LABELS unit
                          SOURCES ${CMAKE_CURRENT_LIST_DIR}/tracker_filter_test.cpp
                          LIBRARIES cooperrisk_tracking Eigen3::Eigen)
cooperrisk_add_gtest(tracker_test PREFIXED LABELS unit SOURCES ${CMAKE_CURRENT_LIST_DIR}/tracker_test.cpp
                          LIBRARIES cooperrisk_tracking)

if(COOPERRISK_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(cooperrisk_tracking_bench ${PROJECT_SOURCE_DIR}/tests/bench/tracking_bench.cpp)
  target_link_libraries(cooperrisk_tracking_bench PRIVATE cooperrisk_tracking cooperrisk_assignment
                        benchmark::benchmark cooperrisk_warnings)
  # Smoke run in the suite; the numbers come from running it by hand (tracking README).
  add_test(NAME bench_tracking_smoke COMMAND cooperrisk_tracking_bench --benchmark_min_time=0.01)
  set_tests_properties(bench_tracking_smoke PROPERTIES LABELS unit)
endif()
