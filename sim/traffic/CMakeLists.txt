# Traffic models of the simulator: IDM car following and driver sampling (pure C++).
add_library(cooperrisk_traffic STATIC src/idm.cpp)
add_library(cooperrisk::traffic ALIAS cooperrisk_traffic)
target_include_directories(cooperrisk_traffic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cooperrisk_traffic PRIVATE cooperrisk_warnings)
