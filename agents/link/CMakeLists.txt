# V2X link model of one agent: latency, loss and shared-pose noise (pure C++).
add_library(cooperrisk_link STATIC
  src/link_config.cpp
  src/v2x_link.cpp)
add_library(cooperrisk::link ALIAS cooperrisk_link)
target_include_directories(cooperrisk_link PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# msg for the message structs and msg::validate() on outgoing frames.
target_link_libraries(cooperrisk_link PUBLIC cooperrisk_msg PRIVATE cooperrisk_random cooperrisk_warnings)
