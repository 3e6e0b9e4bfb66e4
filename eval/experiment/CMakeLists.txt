# Experiments (cooperrisk_experiment): run configs (YAML) -> planning settings, the
# metrics.json row of a run, and a run rebuilt from its recording, so that `cooperrisk
# run`, `eval`, `sweep` and `demo` score runs with one code path.
find_package(nlohmann_json REQUIRED)
add_library(cooperrisk_experiment STATIC src/run_config.cpp src/run_metrics.cpp
                                         src/recorded_run.cpp src/sweep.cpp)
add_library(cooperrisk::experiment ALIAS cooperrisk_experiment)
target_include_directories(cooperrisk_experiment PUBLIC include)
target_link_libraries(cooperrisk_experiment
  PUBLIC cooperrisk_planning_run cooperrisk_recorder nlohmann_json::nlohmann_json
  PRIVATE cooperrisk_prediction_registry cooperrisk_core cooperrisk_warnings)
