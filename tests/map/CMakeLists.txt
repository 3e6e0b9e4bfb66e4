cooperrisk_add_gtest(map_polyline_test SOURCES polyline_test.cpp
                     LIBRARIES cooperrisk_map LABELS unit)
cooperrisk_add_gtest(map_lane_graph_test SOURCES lane_graph_test.cpp
                     LIBRARIES cooperrisk_map LABELS unit)
