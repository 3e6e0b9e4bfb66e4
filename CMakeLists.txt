cmake_minimum_required(VERSION 3.25)
# C is required: PCL's VTK imports an MPI target that needs the C language, and
# Cyclone's idlc generates C.
project(cooperrisk VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# GNU gold links the project's executables 2.2x faster than ld.bfd (a 127 MB test binary
# with debug info: 2.6 s against 5.7 s; docs/decisions/0001-layout-and-build.md). It
# comes with binutils, like ld.bfd.
option(COOPERRISK_GOLD_LINKER "Link with GNU gold where the compiler is GCC" ON)
if(COOPERRISK_GOLD_LINKER AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  include(CheckLinkerFlag)
  check_linker_flag(CXX "-fuse-ld=gold" COOPERRISK_HAVE_GOLD)
  if(COOPERRISK_HAVE_GOLD)
    add_link_options(-fuse-ld=gold)
  endif()
endif()

option(COOPERRISK_BUILD_TESTS "Build the test suite" ON)
option(COOPERRISK_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(COOPERRISK_FUZZ "Build the libFuzzer targets (clang; the fuzz preset)" OFF)

find_package(Threads REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(CycloneDDS REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

find_program(FASTDDSGEN fastddsgen REQUIRED)
find_program(IDLC idlc REQUIRED)

add_library(cooperrisk_warnings INTERFACE)
target_compile_options(cooperrisk_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor>)

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(sim)
add_subdirectory(agents)
add_subdirectory(fusion_server)
add_subdirectory(risk_service)
add_subdirectory(planner)
add_subdirectory(eval)
add_subdirectory(tools)

if(COOPERRISK_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(COOPERRISK_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
