cooperrisk_add_gtest(io_commonroad_test SOURCES commonroad_test.cpp
                     LIBRARIES cooperrisk_io LABELS unit)
cooperrisk_add_gtest(io_tracks_csv_test SOURCES tracks_csv_test.cpp
                     LIBRARIES cooperrisk_io LABELS unit)
cooperrisk_add_gtest(io_carla_transform_test SOURCES carla_transform_test.cpp
                     LIBRARIES cooperrisk_io_opv2v LABELS unit)
cooperrisk_add_gtest(io_opv2v_test SOURCES opv2v_test.cpp
                     LIBRARIES cooperrisk_io_opv2v LABELS unit)
# A copy of the sample scenario (BSD-3, see data/LICENSE-commonroad-io.txt) lives in the tree.
foreach(t io_commonroad_test io_tracks_csv_test)
  target_compile_definitions(${t} PRIVATE
    COOPERRISK_IO_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/deploy/data/commonroad")
endforeach()
