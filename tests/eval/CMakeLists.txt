cooperrisk_add_gtest(eval_average_precision_test SOURCES average_precision_test.cpp
                     LIBRARIES cooperrisk_metrics cooperrisk_core LABELS unit)
