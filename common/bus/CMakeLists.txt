# The bus interface and the in-process bus.
add_library(cooperrisk_bus STATIC src/dds_config.cpp src/inproc_bus.cpp src/qos.cpp)
add_library(cooperrisk::bus ALIAS cooperrisk_bus)
target_include_directories(cooperrisk_bus PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cooperrisk_bus PUBLIC cooperrisk_msg cooperrisk_core Threads::Threads
                      PRIVATE cooperrisk_warnings)

# Vendor adapters: vendor headers stay inside these two folders.
add_subdirectory(fastdds)
add_subdirectory(cyclone)

# make_bus(): the only place that links every bus.
add_library(cooperrisk_bus_factory STATIC src/bus_factory.cpp)
add_library(cooperrisk::bus_factory ALIAS cooperrisk_bus_factory)
target_link_libraries(cooperrisk_bus_factory PUBLIC cooperrisk_bus cooperrisk_bus_fastdds
                      cooperrisk_bus_cyclone PRIVATE cooperrisk_warnings)
