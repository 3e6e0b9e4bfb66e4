# Risk-aware MPC (paper Eq. 11-20) and what its cost reads: the reference path, the
# received risk maps (RiskMapField) and the risk service's analytic field (AnalyticRisk).
# Pure C++: no bus, no YAML, no logging.
add_library(cooperrisk_planner STATIC)
add_library(cooperrisk::planner ALIAS cooperrisk_planner)
target_include_directories(cooperrisk_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(cooperrisk_planner PUBLIC cxx_std_20)
target_link_libraries(cooperrisk_planner PUBLIC cooperrisk_msg cooperrisk_map cooperrisk_risk
                      PRIVATE cooperrisk_warnings)
target_sources(cooperrisk_planner PRIVATE src/risk_map_field.cpp)
target_sources(cooperrisk_planner PRIVATE src/analytic_risk.cpp src/mpc.cpp src/reference_path.cpp
                       src/routes.cpp)
