# Fusion server tests; each part registers its own tests in its .cmake file.
include(${CMAKE_CURRENT_SOURCE_DIR}/fusion.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/tracking.cmake)

# The fusion node and the whole perception pipeline in one process (fusion_server/node).
cooperrisk_add_gtest(fusion_pipeline_test SOURCES fusion_pipeline_test.cpp
                     LIBRARIES cooperrisk_perception_pipeline cooperrisk_geometry LABELS unit)
target_compile_definitions(fusion_pipeline_test PRIVATE
  COOPERRISK_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")
cooperrisk_add_gtest(fusion_node_test SOURCES fusion_node_test.cpp
                     LIBRARIES cooperrisk_fusion_node cooperrisk_world cooperrisk_core LABELS unit)

if(COOPERRISK_BUILD_BENCHMARKS)
  # The delay / pose-noise sweep (numbers in docs/performance.md); a one-point smoke run.
  add_executable(cooperrisk_fusion_sweep ${PROJECT_SOURCE_DIR}/tests/bench/fusion_sweep.cpp)
  target_link_libraries(cooperrisk_fusion_sweep PRIVATE cooperrisk_perception_pipeline
                        cooperrisk_warnings)
  target_compile_definitions(cooperrisk_fusion_sweep PRIVATE
    COOPERRISK_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")
  add_test(NAME bench_fusion_sweep_smoke
           COMMAND cooperrisk_fusion_sweep --duration 2.5 --points 1)
  set_tests_properties(bench_fusion_sweep_smoke PROPERTIES LABELS unit)
endif()
