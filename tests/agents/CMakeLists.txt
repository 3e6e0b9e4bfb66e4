include(${CMAKE_CURRENT_SOURCE_DIR}/perception.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/link.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/node.cmake)
