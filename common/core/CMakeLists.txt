# Core utilities: clock (header-only), configuration loader, logging.
add_library(cooperrisk_core STATIC
  src/config_format.cpp
  src/config_node.cpp
  src/config_scalar.cpp
  src/logging.cpp)
add_library(cooperrisk::core ALIAS cooperrisk_core)
target_include_directories(cooperrisk_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# yaml-cpp stays private: only src/ includes it (the public headers use config::Node).
# spdlog is public because logging.hpp hands out spdlog::logger.
target_link_libraries(cooperrisk_core
  PUBLIC spdlog::spdlog
  PRIVATE yaml-cpp cooperrisk_warnings)

# Header-only portable random primitives, for pure libraries (no other dependency).
add_library(cooperrisk_random INTERFACE)
target_include_directories(cooperrisk_random INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
