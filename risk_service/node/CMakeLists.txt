# The risk node (wiring of prediction and risk maps to the bus) and cooperrisk-risk.
# The node library takes a built Predictor and lane graph: main.cpp creates the predictor
# from its YAML (the registry) and loads the scenario's world. The node links the world
# library only for the lock-step report (sim::report_tick).
add_library(cooperrisk_risk_node STATIC src/risk_node.cpp)
target_include_directories(cooperrisk_risk_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cooperrisk_risk_node
  PUBLIC cooperrisk_prediction cooperrisk_risk cooperrisk_bus
  PRIVATE cooperrisk_world cooperrisk_warnings)

add_executable(cooperrisk-risk main.cpp)
target_link_libraries(cooperrisk-risk PRIVATE cooperrisk_node_cli cooperrisk_risk_node cooperrisk_prediction_registry
                      cooperrisk_world cooperrisk_bus_factory cooperrisk_core CLI11::CLI11
                      nlohmann_json::nlohmann_json
                      cooperrisk_warnings)
