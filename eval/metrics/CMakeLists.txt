# Evaluation metrics (pure C++): AP@0.5 of detections against ground truth; trajectory
# prediction metrics (minADE/minFDE, miss rate, EPA, TOR); planning metrics (open-loop CR,
# closed-loop collisions, progress, comfort).
add_library(cooperrisk_metrics STATIC src/average_precision.cpp src/prediction_metrics.cpp
            src/planning_metrics.cpp)
add_library(cooperrisk::metrics ALIAS cooperrisk_metrics)
target_include_directories(cooperrisk_metrics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(cooperrisk_metrics PUBLIC cxx_std_20)
target_link_libraries(cooperrisk_metrics PUBLIC cooperrisk_msg cooperrisk_map
                      PRIVATE cooperrisk_assignment cooperrisk_geometry cooperrisk_warnings)
