cooperrisk_add_gtest(sim_idm_test SOURCES idm_test.cpp LIBRARIES cooperrisk_traffic LABELS unit)
