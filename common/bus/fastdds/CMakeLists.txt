# The Fast DDS bus: Bus over eProsima Fast DDS 2.9. Fast DDS headers stay in src/.
add_library(cooperrisk_bus_fastdds STATIC
  src/conversion.cpp
  src/fastdds_bus.cpp
  src/native_bench.cpp
  src/participant_context.cpp
  src/participant_setup.cpp
  src/qos_mapping.cpp
  src/reader.cpp
  src/type_support.cpp
  src/writer.cpp)
add_library(cooperrisk::bus_fastdds ALIAS cooperrisk_bus_fastdds)
target_include_directories(cooperrisk_bus_fastdds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cooperrisk_bus_fastdds PUBLIC cooperrisk_bus
                      PRIVATE cooperrisk_idl_fastdds cooperrisk_warnings)
