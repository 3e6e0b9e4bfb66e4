# Predictors (cooperrisk_prediction): pure algorithms behind predictor.hpp, configured by
# structs. The registry (cooperrisk_prediction_registry): app-layer glue that creates a
# predictor by name from its YAML settings (README.md, "Registry").
add_library(cooperrisk_prediction STATIC
  src/crosswalk_candidates.cpp
  src/cv_predictor.cpp
  src/input_check.cpp
  src/lane_candidates.cpp
  src/map_predictor.cpp
  src/motion_uncertainty.cpp
  src/object_state.cpp
  src/route.cpp
  src/scene_consistency.cpp
  src/speed_profile.cpp)
add_library(cooperrisk::prediction ALIAS cooperrisk_prediction)
target_include_directories(cooperrisk_prediction PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(cooperrisk_prediction PUBLIC cxx_std_20)
target_link_libraries(cooperrisk_prediction PUBLIC cooperrisk_map cooperrisk_msg
                      PRIVATE cooperrisk_geometry cooperrisk_warnings)

# The learned predictors' inference (lstm, cooperrisk, cooperrisk_marginal): Eigen only,
# weights from safetensors files (docs/models.md). The trainer (tools/train) shares the
# feature code and the file format; libtorch is never linked here.
find_package(Eigen3 REQUIRED NO_MODULE)
add_library(cooperrisk_prediction_learned STATIC
  src/learned/features.cpp
  src/learned/lstm_predictor.cpp
  src/learned/nn.cpp
  src/learned/safetensors.cpp
  src/learned/transformer_predictor.cpp)
add_library(cooperrisk::prediction_learned ALIAS cooperrisk_prediction_learned)
target_include_directories(cooperrisk_prediction_learned PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(cooperrisk_prediction_learned PUBLIC
  COOPERRISK_MODEL_DIR="${PROJECT_SOURCE_DIR}/deploy/models")
target_link_libraries(cooperrisk_prediction_learned
  PUBLIC cooperrisk_prediction Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json cooperrisk_warnings)

# Every file in src/registry/ holds one self-registering predictor (a static object that
# nothing references). The glob (re-checked at build time) makes adding a predictor a
# one-file change; WHOLE_ARCHIVE keeps the linker from dropping those objects.
file(GLOB registrations CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/registry/*.cpp)
add_library(cooperrisk_prediction_registry_objects STATIC src/registry.cpp ${registrations})
target_link_libraries(cooperrisk_prediction_registry_objects
                      PUBLIC cooperrisk_prediction cooperrisk_prediction_learned cooperrisk_core
                      PRIVATE cooperrisk_warnings)
# Link this one, never the _objects archive directly (CMake rejects a library linked both
# whole and normally).
add_library(cooperrisk_prediction_registry INTERFACE)
add_library(cooperrisk::prediction_registry ALIAS cooperrisk_prediction_registry)
target_link_libraries(cooperrisk_prediction_registry INTERFACE
                      "$<LINK_LIBRARY:WHOLE_ARCHIVE,cooperrisk_prediction_registry_objects>")
