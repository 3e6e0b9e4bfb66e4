# Multi-object tracker of the roadside fusion server (cooperrisk_tracking): per ego view,
# world frame; Kalman filters (cv / ctrv), gating, optimal association, track life
# cycle, state history for the predictor. Pure C++: no middleware, YAML or logging.
find_package(Eigen3 REQUIRED NO_MODULE)
add_library(cooperrisk_tracking STATIC
  src/motion_filter.cpp
  src/state_history.cpp
  src/tracker.cpp
  src/tracker_config.cpp)
add_library(cooperrisk::tracking ALIAS cooperrisk_tracking)
target_include_directories(cooperrisk_tracking PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(cooperrisk_tracking PUBLIC cxx_std_20)
# Eigen stays private: the public headers use plain arrays.
target_link_libraries(cooperrisk_tracking
  PUBLIC cooperrisk_msg
  PRIVATE cooperrisk_assignment cooperrisk_geometry Eigen3::Eigen cooperrisk_warnings)
