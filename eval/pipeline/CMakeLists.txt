# The perception pipeline in one process (world, agents, fusion nodes on the in-process
# bus, lock-step) and its scoring: used by the fusion tests, the sweep and the demo.
add_library(cooperrisk_perception_pipeline STATIC src/perception_pipeline.cpp)
target_include_directories(cooperrisk_perception_pipeline PUBLIC include)
target_link_libraries(cooperrisk_perception_pipeline
  PUBLIC cooperrisk_agent_node cooperrisk_fusion_node cooperrisk_world cooperrisk_metrics
         cooperrisk_bus_factory
  PRIVATE cooperrisk_geometry cooperrisk_core cooperrisk_warnings)

# The pipeline with the risk service and planners (risk-aware and risk-blind variants):
# CR and closed-loop driving, for plan-eval and the demo; the prediction metrics of its
# fused view (fused_prediction_scores.hpp).
add_library(cooperrisk_planning_run STATIC src/planning_run.cpp src/fused_prediction_scores.cpp)
target_include_directories(cooperrisk_planning_run PUBLIC include)
target_link_libraries(cooperrisk_planning_run
  PUBLIC cooperrisk_perception_pipeline cooperrisk_planner_node cooperrisk_metrics
         cooperrisk_risk_node  # planning_node_configs(): RiskNodeConfig
         cooperrisk_prediction_data  # fused_samples(): PredictionSample
  PRIVATE cooperrisk_assignment cooperrisk_prediction_registry cooperrisk_planner_scenario
          cooperrisk_core cooperrisk_warnings)
