# The cooperrisk command-line front end: command implementations in a library
# (so tests can use them), a thin main.
add_library(cooperrisk_tools STATIC
  src/bench_command.cpp src/bus_bench.cpp src/config_command.cpp src/demo_command.cpp
  src/demo_perception.cpp src/demo_planning.cpp src/demo_report.cpp src/demo_scene.cpp
  src/plan_eval_command.cpp src/predict_eval_command.cpp
  src/render_command.cpp src/stage_bench.cpp
  src/record_command.cpp src/replay_command.cpp
  src/run_command.cpp src/eval_command.cpp src/sweep_command.cpp src/train_command.cpp
  src/demo_world.cpp src/echo.cpp src/scene_svg.cpp src/subprocess.cpp src/watch_command.cpp)
target_include_directories(cooperrisk_tools PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src
                           PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
# The demo's embedded default scenario: the shipped file, compiled in.
set(default_scenario ${PROJECT_SOURCE_DIR}/deploy/scenarios/crossroad_signal.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${default_scenario})
file(READ ${default_scenario} DEFAULT_SCENARIO_YAML)
configure_file(src/default_scenario.hpp.in generated/default_scenario.hpp @ONLY)
target_link_libraries(cooperrisk_tools PUBLIC cooperrisk_bus_factory cooperrisk_world CLI11::CLI11
                      nlohmann_json::nlohmann_json PRIVATE cooperrisk_warnings)
target_link_libraries(cooperrisk_tools PRIVATE cooperrisk_prediction_registry cooperrisk_prediction_data cooperrisk_metrics)
# The demo's perception-to-risk stage.
target_link_libraries(cooperrisk_tools PRIVATE cooperrisk_perception_pipeline cooperrisk_risk_node
                      cooperrisk_prediction)
target_link_libraries(cooperrisk_tools PRIVATE cooperrisk_render cooperrisk_risk)
# plan-eval: the pipeline with planners.
target_link_libraries(cooperrisk_tools PRIVATE cooperrisk_planning_run)
# bench: the pipeline's stages on a fixed scene (stage_bench.cpp).
target_link_libraries(cooperrisk_tools PRIVATE cooperrisk_agent_sensor cooperrisk_fusion
                      cooperrisk_planner cooperrisk_planner_node cooperrisk_planner_scenario)
# record and replay (SQLite recordings); the version goes into run_metadata.
target_link_libraries(cooperrisk_tools PRIVATE cooperrisk_recorder cooperrisk_experiment)
set_property(SOURCE src/record_command.cpp src/run_command.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             COOPERRISK_VERSION="${PROJECT_VERSION}")

# launch: the deployment file model and the launcher's decisions (unit-tested), and the
# launcher itself.
add_library(cooperrisk_deployment STATIC src/deployment.cpp)
target_include_directories(cooperrisk_deployment PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(cooperrisk_deployment PUBLIC cooperrisk_bus_factory cooperrisk_core PRIVATE cooperrisk_warnings)
target_sources(cooperrisk_tools PRIVATE src/launch_command.cpp src/deploy_command.cpp)
target_link_libraries(cooperrisk_tools PRIVATE cooperrisk_deployment cooperrisk_node_cli)

add_executable(cooperrisk cooperrisk/main.cpp)
target_link_libraries(cooperrisk PRIVATE cooperrisk_tools cooperrisk_warnings)

# cooperrisk-train: only when libtorch is found (tools/train/CMakeLists.txt).
add_subdirectory(train)
