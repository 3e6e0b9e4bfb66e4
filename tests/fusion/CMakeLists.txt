# Fusion server tests; each part registers its own tests in its .cmake file.
include(${CMAKE_CURRENT_SOURCE_DIR}/fusion.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/tracking.cmake)
