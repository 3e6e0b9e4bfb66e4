# Replay world sources (sim/world/replay.cmake). Included from tests/sim/CMakeLists.txt;
# paths are relative to this file. The CommonRoad sample is the io tests' copy.
cooperrisk_add_gtest(sim_replay_source_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/replay_source_test.cpp
                     LIBRARIES cooperrisk_world_replay cooperrisk_core LABELS unit)
target_compile_definitions(sim_replay_source_test PRIVATE
  COOPERRISK_REPLAY_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/deploy/data/commonroad")
