# cooperrisk-train (docs/models.md): libtorch training of the learned predictors. Built
# only when libtorch is found (Debian: libtorch-dev ships TorchConfig.cmake); nothing
# else in the project links libtorch: the predictors run the exported weights in Eigen.
find_package(Torch QUIET)
if(NOT Torch_FOUND)
  message(STATUS "libtorch not found: cooperrisk-train and the libtorch parity tests are skipped")
  return()
endif()

add_library(cooperrisk_train STATIC src/footprint_overlap.cpp src/lstm_task.cpp src/torch_models.cpp src/trainer.cpp
                                    src/training_data.cpp src/transformer_task.cpp)
target_include_directories(cooperrisk_train PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(cooperrisk_train
  PUBLIC ${TORCH_LIBRARIES} cooperrisk_prediction_learned
         cooperrisk_planning_run  # training data with the fusion server's tracks
  PRIVATE cooperrisk_prediction_data cooperrisk_world cooperrisk_core cooperrisk_warnings)
# libtorch's headers do not compile cleanly under -Wshadow/-Wpedantic: mark them system.
target_include_directories(cooperrisk_train SYSTEM PUBLIC ${TORCH_INCLUDE_DIRS})

add_executable(cooperrisk-train src/train_main.cpp)
target_link_libraries(cooperrisk-train PRIVATE cooperrisk_train CLI11::CLI11
                      nlohmann_json::nlohmann_json cooperrisk_warnings)
