# Prediction tests (risk_service/prediction). Included from tests/risk/CMakeLists.txt;
# paths are relative to this file.
#
# Like tests/fusion/tracking.cmake: the executable's name prefixes every ctest name
# ("prediction_map_test.MapPredictorTest.TurnModesAtJunction"), so that
# `ctest -R prediction` selects exactly these tests.
function(cooperrisk_prediction_gtest name)
  cmake_parse_arguments(arg "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${name} ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE ${arg_LIBRARIES} GTest::gtest GTest::gtest_main
                        cooperrisk_warnings)
  gtest_discover_tests(${name} TEST_PREFIX "${name}." DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS unit)
endfunction()

# The shipped scenarios run by the calibration (and the layouts of the junction tests).
cooperrisk_prediction_gtest(prediction_calibration_test
                            SOURCES ${CMAKE_CURRENT_LIST_DIR}/prediction_calibration_test.cpp
                            LIBRARIES cooperrisk_prediction cooperrisk_world cooperrisk_core)
target_compile_definitions(prediction_calibration_test PRIVATE
  COOPERRISK_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")

cooperrisk_prediction_gtest(prediction_uncertainty_test
                            SOURCES ${CMAKE_CURRENT_LIST_DIR}/prediction_uncertainty_test.cpp
                            LIBRARIES cooperrisk_prediction)
cooperrisk_prediction_gtest(prediction_map_test
                            SOURCES ${CMAKE_CURRENT_LIST_DIR}/prediction_map_test.cpp
                            LIBRARIES cooperrisk_prediction cooperrisk_scenario)
# Through the registry (cv and map by name).
cooperrisk_prediction_gtest(prediction_registry_test
                            SOURCES ${CMAKE_CURRENT_LIST_DIR}/prediction_registry_test.cpp
                            LIBRARIES cooperrisk_prediction_registry cooperrisk_core)
cooperrisk_prediction_gtest(prediction_properties_test
                            SOURCES ${CMAKE_CURRENT_LIST_DIR}/prediction_properties_test.cpp
                            LIBRARIES cooperrisk_prediction_registry cooperrisk_scenario
                                      cooperrisk_core)

if(COOPERRISK_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(cooperrisk_prediction_bench ${PROJECT_SOURCE_DIR}/tests/bench/prediction_bench.cpp)
  target_link_libraries(cooperrisk_prediction_bench PRIVATE cooperrisk_prediction cooperrisk_scenario
                        benchmark::benchmark cooperrisk_warnings)
  # Smoke run in the suite; the numbers come from running it by hand (prediction README).
  add_test(NAME bench_prediction_smoke COMMAND cooperrisk_prediction_bench --benchmark_min_time=0.01)
  set_tests_properties(bench_prediction_smoke PROPERTIES LABELS unit)
endif()
