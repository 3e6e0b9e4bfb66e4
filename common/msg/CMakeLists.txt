add_library(cooperrisk_msg STATIC src/validate.cpp)
add_library(cooperrisk::msg ALIAS cooperrisk_msg)
target_include_directories(cooperrisk_msg PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cooperrisk_msg PRIVATE cooperrisk_warnings)
