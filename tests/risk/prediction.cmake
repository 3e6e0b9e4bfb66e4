# Prediction tests (risk_service/prediction). Included from tests/risk/CMakeLists.txt;
# paths are relative to this file.
#
# Every ctest name is prefixed with its executable (cooperrisk_add_gtest PREFIXED), so
# `ctest -R <executable>` selects exactly its tests.

# The shipped scenarios run by the calibration (and the layouts of the junction tests).
cooperrisk_add_gtest(prediction_calibration_test PREFIXED LABELS unit
                            SOURCES ${CMAKE_CURRENT_LIST_DIR}/prediction_calibration_test.cpp
                            LIBRARIES cooperrisk_prediction cooperrisk_world cooperrisk_core)
target_compile_definitions(prediction_calibration_test PRIVATE
  COOPERRISK_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")

cooperrisk_add_gtest(prediction_uncertainty_test PREFIXED LABELS unit
                            SOURCES ${CMAKE_CURRENT_LIST_DIR}/prediction_uncertainty_test.cpp
                            LIBRARIES cooperrisk_prediction)
cooperrisk_add_gtest(prediction_map_test PREFIXED LABELS unit
                            SOURCES ${CMAKE_CURRENT_LIST_DIR}/prediction_map_test.cpp
                            LIBRARIES cooperrisk_prediction cooperrisk_scenario)
# Through the registry (cv and map by name).
cooperrisk_add_gtest(prediction_registry_test PREFIXED LABELS unit
                            SOURCES ${CMAKE_CURRENT_LIST_DIR}/prediction_registry_test.cpp
                            LIBRARIES cooperrisk_prediction_registry cooperrisk_core)
cooperrisk_add_gtest(prediction_properties_test PREFIXED LABELS unit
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

# Learned predictors (lstm, cooperrisk, cooperrisk_marginal): safetensors, features and
# the Eigen inference without libtorch.
cooperrisk_add_gtest(prediction_safetensors_test PREFIXED LABELS unit
                     SOURCES ${CMAKE_CURRENT_LIST_DIR}/prediction_safetensors_test.cpp
                     LIBRARIES cooperrisk_prediction_learned)
cooperrisk_add_gtest(prediction_learned_test PREFIXED LABELS unit
                     SOURCES ${CMAKE_CURRENT_LIST_DIR}/prediction_learned_test.cpp
                     LIBRARIES cooperrisk_prediction_registry cooperrisk_core)
# With libtorch (tools/train found it): Eigen == torch forward, and the smoke training
# (label "train", seconds). libtorch's imported targets are per directory, so
# they are looked up here again.
if(TARGET cooperrisk_train)
  find_package(Torch REQUIRED)
  cooperrisk_add_gtest(prediction_learned_parity_test PREFIXED LABELS unit
                       SOURCES ${CMAKE_CURRENT_LIST_DIR}/prediction_learned_parity_test.cpp
                       LIBRARIES cooperrisk_train)
  cooperrisk_add_gtest(prediction_train_smoke_test PREFIXED LABELS train
                       SOURCES ${CMAKE_CURRENT_LIST_DIR}/prediction_train_smoke_test.cpp
                               ${CMAKE_CURRENT_LIST_DIR}/prediction_train_overlap_test.cpp
                       LIBRARIES cooperrisk_train cooperrisk_prediction_registry cooperrisk_core
                                 cooperrisk_geometry cooperrisk_io)
  target_compile_definitions(prediction_train_smoke_test PRIVATE
    COOPERRISK_MODEL_SUITE_DIR="${PROJECT_SOURCE_DIR}/deploy/models")
endif()
# The shipped weights (deploy/models) through the registry.
cooperrisk_add_gtest(prediction_learned_shipped_test PREFIXED LABELS unit
                     SOURCES ${CMAKE_CURRENT_LIST_DIR}/prediction_learned_shipped_test.cpp
                     LIBRARIES cooperrisk_prediction_registry cooperrisk_core)
if(COOPERRISK_BUILD_BENCHMARKS)
  # The learned predictors on 60 objects (shipped weights); smoke run in the suite.
  add_executable(cooperrisk_learned_prediction_bench
                 ${PROJECT_SOURCE_DIR}/tests/bench/learned_prediction_bench.cpp)
  target_link_libraries(cooperrisk_learned_prediction_bench PRIVATE cooperrisk_prediction_learned
                        benchmark::benchmark cooperrisk_warnings)
  add_test(NAME bench_learned_prediction_smoke
           COMMAND cooperrisk_learned_prediction_bench --benchmark_min_time=0.01)
  set_tests_properties(bench_learned_prediction_smoke PROPERTIES LABELS unit)
endif()
