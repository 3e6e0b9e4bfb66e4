# Late fusion tests (fusion_server/fusion). Included from tests/fusion/CMakeLists.txt;
# paths are relative to this file.
# core only for the YAML round trip of FusionConfig; geometry for the NMS oracle.
cooperrisk_add_gtest(fusion_late_fusion_test
                     SOURCES ${CMAKE_CURRENT_LIST_DIR}/late_fusion_test.cpp
                     LIBRARIES cooperrisk_fusion cooperrisk_geometry cooperrisk_core
                     LABELS unit)
cooperrisk_add_gtest(fusion_input_gate_test
                     SOURCES ${CMAKE_CURRENT_LIST_DIR}/input_gate_test.cpp
                     LIBRARIES cooperrisk_fusion LABELS unit)

if(COOPERRISK_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(cooperrisk_fusion_bench ${PROJECT_SOURCE_DIR}/tests/bench/fusion_bench.cpp)
  target_link_libraries(cooperrisk_fusion_bench PRIVATE cooperrisk_fusion cooperrisk_tracking
                        cooperrisk_geometry
                        benchmark::benchmark cooperrisk_warnings)
  # Smoke run in the suite (the numbers come from running it by hand; fusion_server/fusion/README.md).
  add_test(NAME bench_fusion_smoke COMMAND cooperrisk_fusion_bench --benchmark_min_time=0.01)
  set_tests_properties(bench_fusion_smoke PROPERTIES LABELS unit)
endif()
cooperrisk_add_gtest(fusion_plausibility_test
                     SOURCES ${CMAKE_CURRENT_LIST_DIR}/plausibility_test.cpp
                     LIBRARIES cooperrisk_fusion LABELS unit)
