# Risk field (paper Eq. 4-9), its Gaussian expectation, the planner's query API and the
# risk maps (Eq. 10). Pure C++: no bus, no YAML, no logging.
add_library(cooperrisk_risk STATIC
  src/inverse_distance.cpp
  src/map_kernel.cpp
  src/map_modes.cpp
  src/mode_tracks.cpp
  src/risk_config.cpp
  src/risk_field.cpp
  src/risk_map_builder.cpp
  src/risk_query.cpp
  src/worker_pool.cpp)
add_library(cooperrisk::risk ALIAS cooperrisk_risk)
target_include_directories(cooperrisk_risk PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cooperrisk_risk PUBLIC cooperrisk_msg PRIVATE Threads::Threads
                      cooperrisk_warnings)
# The map's inner loops only (float cells): -O3 vectorizes them (the -O2 of
# RelWithDebInfo does not), without errno a vector sqrt needs no scalar fallback, and
# unsafe + finite math without traps is what GCC needs before it writes 1/sqrt as
# rsqrt + one Newton step (a few float ulps; with -funsafe-math-optimizations alone it
# keeps sqrt + divide, 2x slower). The inputs are finite by construction (eps > 0).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(
    src/map_kernel.cpp PROPERTIES COMPILE_OPTIONS
    "-O3;-fno-math-errno;-funsafe-math-optimizations;-ffinite-math-only;-fno-trapping-math")
endif()
