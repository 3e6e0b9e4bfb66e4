# Core utilities: clock (header-only so far).
add_library(cooperrisk_core INTERFACE)
add_library(cooperrisk::core ALIAS cooperrisk_core)
target_include_directories(cooperrisk_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
