cooperrisk_add_gtest(eval_average_precision_test SOURCES average_precision_test.cpp
                     LIBRARIES cooperrisk_metrics cooperrisk_core LABELS unit)
cooperrisk_add_gtest(eval_prediction_metrics_test SOURCES prediction_metrics_test.cpp
                     LIBRARIES cooperrisk_metrics LABELS unit)
cooperrisk_add_gtest(eval_planning_metrics_test SOURCES planning_metrics_test.cpp
                     LIBRARIES cooperrisk_metrics LABELS unit)
cooperrisk_add_gtest(eval_prediction_samples_test SOURCES prediction_samples_test.cpp
                     LIBRARIES cooperrisk_prediction_data cooperrisk_core LABELS unit)
target_compile_definitions(eval_prediction_samples_test PRIVATE
  COOPERRISK_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy")
find_package(ZLIB REQUIRED)  # the PNG test inflates with zlib
cooperrisk_add_gtest(eval_render_test
                     SOURCES render_raster_test.cpp render_png_test.cpp render_figure_test.cpp
                             render_figure3_test.cpp render_line_chart_test.cpp
                     LIBRARIES cooperrisk_render ZLIB::ZLIB LABELS unit PREFIXED)
find_package(SQLite3 REQUIRED)  # the recorder test queries recordings with plain SQL
cooperrisk_add_gtest(eval_recorder_test SOURCES recorder_test.cpp
                     LIBRARIES cooperrisk_recorder cooperrisk_bus SQLite::SQLite3 LABELS unit)
cooperrisk_add_gtest(eval_recorder_dds_test SOURCES recorder_dds_test.cpp
                     LIBRARIES cooperrisk_recorder cooperrisk_bus_factory LABELS bus)
cooperrisk_add_gtest(eval_fused_prediction_scores_test SOURCES fused_prediction_scores_test.cpp
                     LIBRARIES cooperrisk_planning_run LABELS unit)
cooperrisk_add_gtest(eval_experiment_test SOURCES experiment_test.cpp
                     LIBRARIES cooperrisk_experiment cooperrisk_core LABELS unit)
target_compile_definitions(eval_experiment_test PRIVATE
  COOPERRISK_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy")

# `cooperrisk run`, `eval` (the record -> replay -> eval round trip over DDS) and `sweep`.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME system_run_eval_round_trip
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tests/system/check_run_eval.py
         $<TARGET_FILE:cooperrisk> ${PROJECT_SOURCE_DIR}/deploy)
add_test(NAME system_sweep
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tests/system/check_sweep.py
         $<TARGET_FILE:cooperrisk> ${PROJECT_SOURCE_DIR}/deploy)
set_tests_properties(system_run_eval_round_trip system_sweep PROPERTIES LABELS system TIMEOUT 600)
# `cooperrisk train` runs cooperrisk-train when it is built, else names what is missing.
add_test(NAME system_train_front_end
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tests/system/check_train_cli.py
         $<TARGET_FILE:cooperrisk> $<TARGET_EXISTS:cooperrisk-train>)
set_tests_properties(system_train_front_end PROPERTIES LABELS system TIMEOUT 120)
cooperrisk_add_gtest(eval_planning_run_test SOURCES planning_run_test.cpp
                     LIBRARIES cooperrisk_planning_run cooperrisk_test_lane_graphs LABELS unit)
