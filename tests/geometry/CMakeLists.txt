cooperrisk_add_gtest(geometry_polygon_test SOURCES polygon_test.cpp
                     LIBRARIES cooperrisk_geometry LABELS unit)
cooperrisk_add_gtest(geometry_bev_iou_test SOURCES bev_iou_test.cpp
                     LIBRARIES cooperrisk_geometry LABELS unit)
cooperrisk_add_gtest(geometry_transform_test SOURCES transform_test.cpp
                     LIBRARIES cooperrisk_geometry LABELS unit)
