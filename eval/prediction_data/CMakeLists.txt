# Prediction samples from ground truth (cooperrisk_prediction_data): a world run recorded
# whole, then ego views with 2 s of history and 3 s of future per object. Pure library: no
# bus, no YAML, no logging.
add_library(cooperrisk_prediction_data STATIC src/prediction_samples.cpp src/world_recording.cpp)
add_library(cooperrisk::prediction_data ALIAS cooperrisk_prediction_data)
target_include_directories(cooperrisk_prediction_data PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(cooperrisk_prediction_data PUBLIC cxx_std_20)
target_link_libraries(cooperrisk_prediction_data
  PUBLIC cooperrisk_metrics cooperrisk_world cooperrisk_msg
  PRIVATE cooperrisk_tracking cooperrisk_geometry cooperrisk_warnings)
