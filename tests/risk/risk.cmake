# Risk field, expectation, query API and map tests (risk_service/risk). Included from
# tests/risk/CMakeLists.txt; paths are relative to this file.
#
# cooperrisk_add_gtest, plus the executable's name as a prefix of every ctest name
# ("risk_map_test.RiskMapTest.ZeroParticipantsGiveAZeroMap"), so that `ctest -R risk`
# selects exactly these tests.
function(cooperrisk_risk_gtest name)
  cmake_parse_arguments(arg "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${name} ${arg_SOURCES})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  target_link_libraries(${name} PRIVATE ${arg_LIBRARIES} GTest::gtest GTest::gtest_main
                        cooperrisk_warnings)
  gtest_discover_tests(${name} TEST_PREFIX "${name}." DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS unit)
endfunction()

cooperrisk_risk_gtest(risk_field_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/risk_field_test.cpp
                      LIBRARIES cooperrisk_risk)
# cooperrisk_random for the Monte Carlo oracle's normal draws.
cooperrisk_risk_gtest(risk_expectation_test
                      SOURCES ${CMAKE_CURRENT_LIST_DIR}/risk_expectation_test.cpp
                      LIBRARIES cooperrisk_risk cooperrisk_random)
cooperrisk_risk_gtest(risk_map_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/risk_map_test.cpp
                      LIBRARIES cooperrisk_risk cooperrisk_random)

if(COOPERRISK_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(cooperrisk_risk_bench ${PROJECT_SOURCE_DIR}/tests/bench/risk_bench.cpp)
  target_link_libraries(cooperrisk_risk_bench PRIVATE cooperrisk_risk benchmark::benchmark
                        cooperrisk_warnings)
  # Smoke run in the suite; the numbers come from running it by hand (risk README).
  # The straightforward baseline (≈ 20 s) runs only by hand.
  add_test(NAME bench_risk_smoke COMMAND cooperrisk_risk_bench --benchmark_min_time=0.01
           --benchmark_filter=-Straightforward)
  set_tests_properties(bench_risk_smoke PROPERTIES LABELS unit)
endif()
