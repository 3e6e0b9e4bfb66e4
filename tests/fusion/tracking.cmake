# Tracker and assignment tests (fusion_server/tracking, common/assignment). Included
# from tests/fusion/CMakeLists.txt; paths are relative to this file.
cooperrisk_add_gtest(assignment_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/assignment_test.cpp
                     LIBRARIES cooperrisk_assignment LABELS unit)
