# cooperrisk_world_replay: WorldSources replaying recorded traffic (CommonRoad scenarios,
# tracks CSV scenes, OPV2V / V2X-Real / V2XPnP datasets). Pure library: no bus, no logging.
# Included from sim/world/CMakeLists.txt; paths are relative to this file so it works from
# any including scope. Links cooperrisk_io_opv2v, hence PCL at link time (see common/io).
add_library(cooperrisk_world_replay STATIC
  ${CMAKE_CURRENT_LIST_DIR}/src/replay_track_source.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/replay_commonroad.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/replay_tracks_csv.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/replay_opv2v.cpp)
add_library(cooperrisk::world_replay ALIAS cooperrisk_world_replay)
target_include_directories(cooperrisk_world_replay PUBLIC ${CMAKE_CURRENT_LIST_DIR}/include)
target_compile_features(cooperrisk_world_replay PUBLIC cxx_std_20)
target_link_libraries(cooperrisk_world_replay PUBLIC cooperrisk_io cooperrisk_io_opv2v
                      cooperrisk_map cooperrisk_msg PRIVATE cooperrisk_warnings)
