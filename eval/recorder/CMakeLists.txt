# Recordings (cooperrisk_recorder): every topic into a SQLite database with one table
# per message type and typed columns generated from the field table, read back in
# receive order; Recorder and Replayer connect them to a Bus. Used by
# `cooperrisk record` and `cooperrisk replay`. Schema: README.md.
find_package(SQLite3 REQUIRED)
add_library(cooperrisk_recorder STATIC
  src/recorder.cpp
  src/recording_reader.cpp
  src/recording_writer.cpp
  src/replayer.cpp
  src/schema.cpp)
add_library(cooperrisk::recorder ALIAS cooperrisk_recorder)
target_include_directories(cooperrisk_recorder PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(cooperrisk_recorder PUBLIC cxx_std_20)
target_link_libraries(cooperrisk_recorder PUBLIC cooperrisk_msg cooperrisk_bus cooperrisk_core
                      PRIVATE SQLite::SQLite3 cooperrisk_warnings)
