# Planner tests (planner/): the MPC, its risk sources and the planner node.
cooperrisk_add_gtest(planner_risk_map_field_test PREFIXED SOURCES risk_map_field_test.cpp
                     LIBRARIES cooperrisk_planner LABELS unit)
cooperrisk_add_gtest(planner_mpc_test PREFIXED SOURCES mpc_test.cpp reference_path_test.cpp
                     routes_test.cpp
                     LIBRARIES cooperrisk_planner LABELS unit)
cooperrisk_add_gtest(planner_node_test PREFIXED SOURCES planner_node_test.cpp
                     LIBRARIES cooperrisk_planner_node cooperrisk_world LABELS unit)
