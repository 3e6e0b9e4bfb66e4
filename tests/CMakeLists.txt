include(GoogleTest)

# Adds a GoogleTest executable and registers its tests with ctest.
function(cooperrisk_add_gtest name)
  cmake_parse_arguments(arg "" "" "SOURCES;LIBRARIES;LABELS" ${ARGN})
  add_executable(${name} ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE ${arg_LIBRARIES} GTest::gtest GTest::gtest_main
                        cooperrisk_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${arg_LABELS}")
endfunction()

add_subdirectory(support)
add_subdirectory(core)

cooperrisk_add_gtest(msg_validate_test SOURCES msg/validate_test.cpp
                     LIBRARIES cooperrisk_msg LABELS unit)
cooperrisk_add_gtest(bus_inproc_test SOURCES bus/inproc_bus_test.cpp
                     LIBRARIES cooperrisk_bus LABELS unit)
cooperrisk_add_gtest(bus_conformance_test SOURCES bus/bus_conformance_test.cpp
                     LIBRARIES cooperrisk_bus_factory LABELS bus)
cooperrisk_add_gtest(bus_malformed_input_test SOURCES bus/bus_malformed_input_test.cpp
                     LIBRARIES cooperrisk_bus_factory cooperrisk_test_support LABELS bus)
