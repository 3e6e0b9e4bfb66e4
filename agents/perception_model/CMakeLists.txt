# Detector error model: statistical stand-in for the LiDAR detector in sweeps (pure C++).
add_library(cooperrisk_detector_model STATIC
  src/detector_model.cpp
  src/detector_model_config.cpp)
add_library(cooperrisk::detector_model ALIAS cooperrisk_detector_model)
target_include_directories(cooperrisk_detector_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# msg for the Detection and Box3 structs (header-only use).
target_link_libraries(cooperrisk_detector_model PUBLIC cooperrisk_msg PRIVATE cooperrisk_random cooperrisk_warnings)

# The estimators of the calibration procedure (README): fits the model's parameters to
# a real detector's matches. Used by the calibration program and tests only.
add_library(cooperrisk_detector_model_fit STATIC src/detector_model_fit.cpp)
add_library(cooperrisk::detector_model_fit ALIAS cooperrisk_detector_model_fit)
target_link_libraries(cooperrisk_detector_model_fit PUBLIC cooperrisk_detector_model
                      PRIVATE cooperrisk_warnings)
