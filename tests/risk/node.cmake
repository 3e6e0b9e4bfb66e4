# Risk node tests (risk_service/node). Included from tests/risk/CMakeLists.txt; paths are
# relative to this file. cooperrisk_risk_gtest (risk.cmake) prefixes every ctest name
# with the executable's ("risk_node_test.RiskNodeFixture.AReSentTickIsAnsweredAgain").
#
# The node on hand-built views, and the whole pipeline in one process through
# eval/pipeline (world, agents, fusion and risk in lock-step).
cooperrisk_risk_gtest(risk_node_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/risk_node_test.cpp
                      LIBRARIES cooperrisk_risk_node cooperrisk_perception_pipeline
                                cooperrisk_geometry cooperrisk_core)
target_compile_definitions(risk_node_test PRIVATE
  COOPERRISK_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")

if(COOPERRISK_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(cooperrisk_risk_node_bench ${PROJECT_SOURCE_DIR}/tests/bench/risk_node_bench.cpp)
  target_link_libraries(cooperrisk_risk_node_bench PRIVATE cooperrisk_risk_node cooperrisk_scenario
                        benchmark::benchmark cooperrisk_warnings)
  # Smoke run in the suite (one map-predictor view); the numbers come from running it by
  # hand (risk_service/node/README.md).
  add_test(NAME bench_risk_node_smoke COMMAND cooperrisk_risk_node_bench --benchmark_min_time=0.01
           --benchmark_filter=BM_RiskNodeView60Map/)
  set_tests_properties(bench_risk_node_smoke PROPERTIES LABELS unit)
endif()
