# LiDAR detector (agents/perception). Included from tests/agents/CMakeLists.txt.
cooperrisk_add_gtest(agents_box_fit_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/box_fit_test.cpp
                     LIBRARIES cooperrisk_perception LABELS unit)
cooperrisk_add_gtest(agents_lidar_detector_test
                     SOURCES ${CMAKE_CURRENT_LIST_DIR}/lidar_detector_test.cpp
                     LIBRARIES cooperrisk_perception_adapters cooperrisk_agent_sensor cooperrisk_lidar cooperrisk_world
                               cooperrisk_io_opv2v cooperrisk_core
                     LABELS unit)

if(COOPERRISK_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(cooperrisk_perception_bench ${PROJECT_SOURCE_DIR}/tests/bench/perception_bench.cpp)
  target_link_libraries(cooperrisk_perception_bench PRIVATE cooperrisk_perception_adapters cooperrisk_agent_sensor
                        cooperrisk_lidar cooperrisk_world cooperrisk_core benchmark::benchmark
                        cooperrisk_warnings)
  target_compile_definitions(cooperrisk_perception_bench PRIVATE
    COOPERRISK_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")
  # Smoke run in the suite (the numbers come from running it by hand; agents/perception/README.md).
  add_test(NAME bench_perception_smoke COMMAND cooperrisk_perception_bench --benchmark_min_time=0.01)
  set_tests_properties(bench_perception_smoke PROPERTIES LABELS unit)
endif()

# Calibration of the detector error model against the PCL detector
# (agents/perception_model/README.md, "Calibration"): the shared sampling and fitting
# code, the program that prints the fit, and (below) the AP test that scores both.
add_library(cooperrisk_detector_calibration_support STATIC
            ${CMAKE_CURRENT_LIST_DIR}/detector_calibration.cpp)
target_link_libraries(cooperrisk_detector_calibration_support
                      PUBLIC cooperrisk_detector_model_fit cooperrisk_perception
                             cooperrisk_metrics cooperrisk_geometry
                      PRIVATE cooperrisk_perception_adapters cooperrisk_agent_sensor cooperrisk_lidar
                              cooperrisk_world cooperrisk_core cooperrisk_warnings)
add_executable(cooperrisk_detector_calibration
               ${CMAKE_CURRENT_LIST_DIR}/detector_calibration_main.cpp)
target_link_libraries(cooperrisk_detector_calibration PRIVATE
                      cooperrisk_detector_calibration_support cooperrisk_warnings)
target_compile_definitions(cooperrisk_detector_calibration PRIVATE
  COOPERRISK_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")
# The estimators on synthetic data and the matching (fast, no scans).
cooperrisk_add_gtest(agents_detector_calibration_test
                     SOURCES ${CMAKE_CURRENT_LIST_DIR}/detector_calibration_test.cpp
                     LIBRARIES cooperrisk_detector_calibration_support LABELS unit)
# The AP measurement (< 20 s): every shipped generated scenario, every agent, 3 ticks,
# the PCL detector and the calibrated error model on the same scans.
cooperrisk_add_gtest(agents_perception_ap_test
                     SOURCES ${CMAKE_CURRENT_LIST_DIR}/perception_ap_test.cpp
                     LIBRARIES cooperrisk_detector_calibration_support LABELS unit)
target_compile_definitions(agents_perception_ap_test PRIVATE
  COOPERRISK_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")
