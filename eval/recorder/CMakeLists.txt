# Recordings (cooperrisk_recorder): every topic into a SQLite database with one table
# per message type and typed columns generated from the field table, read back in
# receive order; Recorder and Replayer connect them to a Bus. Used by
# `cooperrisk record` and `cooperrisk replay`. Schema: README.md.
find_package(SQLite3 REQUIRED)
add_library(cooperrisk_recorder STATIC
  src/record_session.cpp
  src/recorder.cpp
  src/recording_reader.cpp
  src/recording_writer.cpp
  src/replayer.cpp
  src/schema.cpp)
add_library(cooperrisk::recorder ALIAS cooperrisk_recorder)
target_include_directories(cooperrisk_recorder PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(cooperrisk_recorder PUBLIC cxx_std_20)
target_link_libraries(cooperrisk_recorder PUBLIC cooperrisk_msg cooperrisk_bus cooperrisk_core
                      PRIVATE SQLite::SQLite3 nlohmann_json::nlohmann_json cooperrisk_warnings)

# The recorder role process (docs/deployment.md): a RecordSession from a config file.
add_executable(cooperrisk-recorder main.cpp)
target_link_libraries(cooperrisk-recorder PRIVATE cooperrisk_node_cli cooperrisk_recorder
                      cooperrisk_bus_factory cooperrisk_core CLI11::CLI11 cooperrisk_warnings)
target_compile_definitions(cooperrisk-recorder PRIVATE COOPERRISK_VERSION="${PROJECT_VERSION}")
