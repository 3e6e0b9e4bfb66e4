cooperrisk_add_gtest(io_commonroad_test SOURCES commonroad_test.cpp
                     LIBRARIES cooperrisk_io LABELS unit)
# A copy of the sample scenario (BSD-3, see data/LICENSE-commonroad-io.txt) lives in the tree.
target_compile_definitions(io_commonroad_test PRIVATE
  COOPERRISK_IO_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
