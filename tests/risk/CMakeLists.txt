# Risk service tests; each part registers its own tests in its .cmake file.
include(${CMAKE_CURRENT_SOURCE_DIR}/prediction.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/risk.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/node.cmake)
