# V2X link model and detector error model (agents/link, agents/perception_model).
# Included from tests/agents/CMakeLists.txt; paths are relative to this file.
cooperrisk_add_gtest(agents_link_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/link_test.cpp
                     LIBRARIES cooperrisk_link cooperrisk_core LABELS unit)
# The LiDAR simulator only for the points-on-target test (the model does not link it).
cooperrisk_add_gtest(agents_detector_model_test
                     SOURCES ${CMAKE_CURRENT_LIST_DIR}/detector_model_test.cpp
                     LIBRARIES cooperrisk_detector_model cooperrisk_lidar cooperrisk_core
                     LABELS unit)
