# The Bus over Cyclone DDS. The Cyclone headers and the idlc-generated C types are
# private: the public header (cyclone_bus.hpp) includes neither.
add_library(cooperrisk_bus_cyclone STATIC
  src/cyclone_bus.cpp
  src/domain.cpp
  src/domain_config.cpp
  src/entity.cpp
  src/participant.cpp
  src/qos_mapping.cpp
  src/reader.cpp
  src/scratch_arena.cpp
  src/type_support.cpp
  src/writer.cpp)
add_library(cooperrisk::bus_cyclone ALIAS cooperrisk_bus_cyclone)
target_include_directories(cooperrisk_bus_cyclone PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(cooperrisk_bus_cyclone PUBLIC cooperrisk_bus
                      PRIVATE cooperrisk_idl_cyclone cooperrisk_warnings)
set_target_properties(cooperrisk_bus_cyclone PROPERTIES POSITION_INDEPENDENT_CODE ON)

# DDS Security plugins: Debian installs them in a private directory beside libddsc,
# which is not on the loader's path; the domain XML names them by full path.
find_path(COOPERRISK_CYCLONE_SECURITY_DIR libdds_security_auth.so
          PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian
                /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE} /usr/local/lib /usr/lib
          NO_DEFAULT_PATH)
if(NOT COOPERRISK_CYCLONE_SECURITY_DIR)
  message(STATUS "Cyclone DDS security plugins not found: secured Cyclone buses will look "
                 "for them on the library path")
  set(COOPERRISK_CYCLONE_SECURITY_DIR "")
endif()
set_source_files_properties(src/domain_config.cpp PROPERTIES COMPILE_DEFINITIONS
  "COOPERRISK_CYCLONE_SECURITY_DIR=\"${COOPERRISK_CYCLONE_SECURITY_DIR}\"")
