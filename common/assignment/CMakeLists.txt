# Optimal rectangular linear assignment (cooperrisk_assignment): shortest augmenting
# path with dual potentials, O(n^2 m). Pure C++, no dependencies; used by the tracker
# (fusion_server/tracking) and the EPA metric (eval).
add_library(cooperrisk_assignment STATIC src/assignment.cpp)
add_library(cooperrisk::assignment ALIAS cooperrisk_assignment)
target_include_directories(cooperrisk_assignment PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(cooperrisk_assignment PUBLIC cxx_std_20)
target_link_libraries(cooperrisk_assignment PRIVATE cooperrisk_warnings)
