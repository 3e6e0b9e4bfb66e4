# The agent node (agents/node). Included from tests/agents/CMakeLists.txt.
cooperrisk_add_gtest(agents_node_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/agent_node_test.cpp
                     LIBRARIES cooperrisk_agent_node cooperrisk_core LABELS unit)
target_compile_definitions(agents_node_test PRIVATE
  COOPERRISK_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")
