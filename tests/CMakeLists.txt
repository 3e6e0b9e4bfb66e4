include(GoogleTest)

# Adds a GoogleTest executable and registers its tests with ctest. With PREFIXED, every
# ctest name starts with the executable's name ("tracker_test.TrackerTest.BirthAfterNHits"),
# so `ctest -R tracker` selects exactly that executable's tests.
function(cooperrisk_add_gtest name)
  cmake_parse_arguments(arg "PREFIXED" "" "SOURCES;LIBRARIES;LABELS" ${ARGN})
  add_executable(${name} ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE ${arg_LIBRARIES} GTest::gtest GTest::gtest_main
                        cooperrisk_warnings)
  set(prefix "")
  if(arg_PREFIXED)
    set(prefix "${name}.")
  endif()
  gtest_discover_tests(${name} TEST_PREFIX "${prefix}" DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS "${arg_LABELS}")
endfunction()

# Wall-time system tests (the world on the system clock) in a build slower than the
# pipeline at 10 Hz: the world runs COOPERRISK_TEST_SLOWDOWN times slower and the test's
# wall-time limits, ctest's TIMEOUT included, are that much longer (tests/system/
# slowdown.py). 1 = as fast as the default build; the asan preset sets it.
set(COOPERRISK_TEST_SLOWDOWN 1 CACHE STRING
    "wall-time system tests: how many times slower this build runs (a whole number >= 1)")
if(NOT COOPERRISK_TEST_SLOWDOWN MATCHES "^[1-9][0-9]*$")
  message(FATAL_ERROR "COOPERRISK_TEST_SLOWDOWN=${COOPERRISK_TEST_SLOWDOWN}: expected a whole number >= 1")
endif()
function(cooperrisk_wall_time_test name timeout_s)
  math(EXPR scaled "${timeout_s} * ${COOPERRISK_TEST_SLOWDOWN}")
  set_tests_properties(${name} PROPERTIES TIMEOUT ${scaled}
                       ENVIRONMENT "COOPERRISK_TEST_SLOWDOWN=${COOPERRISK_TEST_SLOWDOWN}")
endfunction()

add_subdirectory(support)
add_subdirectory(core)
add_subdirectory(geometry)
add_subdirectory(map)
add_subdirectory(io)
add_subdirectory(sim)
add_subdirectory(agents)
add_subdirectory(fusion)
add_subdirectory(risk)
add_subdirectory(planner)
add_subdirectory(eval)

cooperrisk_add_gtest(msg_validate_test SOURCES msg/validate_test.cpp
                     LIBRARIES cooperrisk_msg LABELS unit)
cooperrisk_add_gtest(bus_inproc_test SOURCES bus/inproc_bus_test.cpp
                     LIBRARIES cooperrisk_bus LABELS unit)
cooperrisk_add_gtest(bus_conformance_test SOURCES bus/bus_conformance_test.cpp
                     LIBRARIES cooperrisk_bus_factory LABELS bus)
cooperrisk_add_gtest(bus_security_test SOURCES bus/bus_security_test.cpp
                     LIBRARIES cooperrisk_bus_factory LABELS bus)
target_compile_definitions(bus_security_test PRIVATE
                           COOPERRISK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
cooperrisk_add_gtest(bus_malformed_input_test SOURCES bus/bus_malformed_input_test.cpp
                     LIBRARIES cooperrisk_bus_factory cooperrisk_test_support LABELS bus)

# The two IDL generators agree on every type name (and with the field table).
add_test(NAME idl_generators_agree_on_type_names
  COMMAND ${CMAKE_COMMAND}
    -DIDL=${PROJECT_SOURCE_DIR}/idl/cooperrisk.idl
    -DFASTDDS_PUBSUB=${PROJECT_BINARY_DIR}/idl/fastdds/cooperriskPubSubTypes.cxx
    -DCYCLONE_C=${PROJECT_BINARY_DIR}/idl/cyclone/cooperrisk.c
    -DFIELD_TABLE=${PROJECT_SOURCE_DIR}/common/msg/include/cooperrisk/msg/field_table.hpp
    -P ${CMAKE_CURRENT_SOURCE_DIR}/idl/check_type_names.cmake)
set_tests_properties(idl_generators_agree_on_type_names PROPERTIES LABELS unit)

cooperrisk_add_gtest(tools_bus_bench_test SOURCES tools/bus_bench_test.cpp
                     LIBRARIES cooperrisk_tools LABELS unit)

# System tests: the real executable, real DDS processes on loopback.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME system_demo COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/system/check_demo.py
         $<TARGET_FILE:cooperrisk>)
add_test(NAME system_bench_bus_every_vendor_pair
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/system/check_bench_json.py
         $<TARGET_FILE:cooperrisk>)
add_test(NAME system_bench_stages
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/system/check_bench_stages.py
         $<TARGET_FILE:cooperrisk> ${PROJECT_SOURCE_DIR}/deploy/models)
add_test(NAME system_config_cli
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/system/check_config_cli.py
         $<TARGET_FILE:cooperrisk>)
add_test(NAME system_world_lockstep
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/system/check_world_lockstep.py
         $<TARGET_FILE:cooperrisk-world> $<TARGET_FILE:cooperrisk> ${PROJECT_SOURCE_DIR}/deploy/scenarios)
add_test(NAME system_agents_lockstep
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/system/check_agents.py
         $<TARGET_FILE:cooperrisk-world> $<TARGET_FILE:cooperrisk-agent> ${PROJECT_SOURCE_DIR}/deploy)
add_test(NAME system_fusion_lockstep
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/system/check_fusion.py
         $<TARGET_FILE:cooperrisk-world> $<TARGET_FILE:cooperrisk-agent> $<TARGET_FILE:cooperrisk-fusion>
         ${PROJECT_SOURCE_DIR}/deploy)
add_test(NAME system_risk_lockstep
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/system/check_risk.py
         $<TARGET_FILE:cooperrisk-world> $<TARGET_FILE:cooperrisk-agent> $<TARGET_FILE:cooperrisk-fusion>
         $<TARGET_FILE:cooperrisk-risk> ${PROJECT_SOURCE_DIR}/deploy)
add_test(NAME system_planner_closed_loop
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/system/check_planner.py
         $<TARGET_FILE:cooperrisk-world> $<TARGET_FILE:cooperrisk-agent> $<TARGET_FILE:cooperrisk-fusion>
         $<TARGET_FILE:cooperrisk-risk> $<TARGET_FILE:cooperrisk-planner> ${PROJECT_SOURCE_DIR}/deploy)
add_test(NAME system_predict_eval
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/system/check_predict_eval.py
         $<TARGET_FILE:cooperrisk> ${PROJECT_SOURCE_DIR}/deploy)
add_test(NAME system_render
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/system/check_render.py
         $<TARGET_FILE:cooperrisk> ${PROJECT_SOURCE_DIR}/deploy)
add_test(NAME system_record_replay
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/system/check_record.py
         $<TARGET_FILE:cooperrisk-world> $<TARGET_FILE:cooperrisk> ${PROJECT_SOURCE_DIR}/deploy/scenarios)
set_tests_properties(system_demo system_bench_bus_every_vendor_pair system_bench_stages system_config_cli system_world_lockstep
                     system_agents_lockstep system_fusion_lockstep system_predict_eval
                     system_risk_lockstep system_planner_closed_loop system_render
                     system_record_replay
                     PROPERTIES LABELS system TIMEOUT 600)

# The role executables' process contract (options, ready line, signals, exit codes).
cooperrisk_add_gtest(cli_node_process_test PREFIXED SOURCES cli/node_process_test.cpp
                     LIBRARIES cooperrisk_node_cli LABELS unit)
add_test(NAME system_role_processes
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/system/check_roles.py
         $<TARGET_FILE:cooperrisk-agent> $<TARGET_FILE:cooperrisk-fusion> $<TARGET_FILE:cooperrisk-risk>
         $<TARGET_FILE:cooperrisk-planner> $<TARGET_FILE:cooperrisk-world> $<TARGET_FILE:cooperrisk-recorder>
         ${PROJECT_SOURCE_DIR}/deploy)
set_tests_properties(system_role_processes PROPERTIES LABELS system TIMEOUT 300)

# The shipped DDS profiles (deploy/dds) load strictly and map as REFERENCE.md §8 requires.
cooperrisk_add_gtest(deploy_dds_profiles_test PREFIXED SOURCES deploy/dds_profiles_test.cpp
                     LIBRARIES cooperrisk_bus_cyclone cooperrisk_core LABELS unit)
target_compile_definitions(deploy_dds_profiles_test PRIVATE
                           COOPERRISK_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy")
add_test(NAME deploy_dds_profiles_exchange
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/deploy/check_dds_profiles.py
         $<TARGET_FILE:cooperrisk-world> $<TARGET_FILE:cooperrisk-recorder> ${PROJECT_SOURCE_DIR}/deploy)
set_tests_properties(deploy_dds_profiles_exchange PROPERTIES LABELS system TIMEOUT 300)
add_test(NAME deploy_compose_and_dockerfile
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/deploy/check_compose.py
         ${PROJECT_SOURCE_DIR}/deploy $<TARGET_FILE:cooperrisk-agent> $<TARGET_FILE:cooperrisk-fusion>
         $<TARGET_FILE:cooperrisk-risk> $<TARGET_FILE:cooperrisk-planner> $<TARGET_FILE:cooperrisk-world>
         $<TARGET_FILE:cooperrisk-recorder>)
set_tests_properties(deploy_compose_and_dockerfile PROPERTIES LABELS system TIMEOUT 300)
add_test(NAME deploy_default_deployment_one_host
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/deploy/check_default_deployment.py
         ${PROJECT_SOURCE_DIR}/deploy $<TARGET_FILE:cooperrisk-agent> $<TARGET_FILE:cooperrisk-fusion>
         $<TARGET_FILE:cooperrisk-risk> $<TARGET_FILE:cooperrisk-planner> $<TARGET_FILE:cooperrisk-world>
         $<TARGET_FILE:cooperrisk-recorder>)
set_tests_properties(deploy_default_deployment_one_host PROPERTIES LABELS system TIMEOUT 300)

# A run config across processes (cooperrisk deploy + launch + eval) gives the metrics of
# the same run in one process, per vendor choice; the "secured" ones with DDS Security
# (authentication, access control, encryption; not across vendors: docs/security.md).
# Serial: discovery of 12 processes must finish within the world's settle time.
function(cooperrisk_add_deployed_run name vendors domain)
  add_test(NAME ${name}
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/system/check_deployed_run.py
           $<TARGET_FILE:cooperrisk> ${PROJECT_SOURCE_DIR}/deploy ${vendors} ${domain} ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS system TIMEOUT 600 RUN_SERIAL ON)
endfunction()
cooperrisk_add_deployed_run(system_deployed_run_cyclone cyclone 171)
cooperrisk_add_deployed_run(system_deployed_run_fastdds fastdds 172)
cooperrisk_add_deployed_run(system_deployed_run_mixed mixed 173)
cooperrisk_add_deployed_run(system_deployed_run_secured_cyclone cyclone 176 secured)
cooperrisk_add_deployed_run(system_deployed_run_secured_fastdds fastdds 177 secured)

# Soak: the default deployment in wall time with extra participants; memory flat, no loss
# on reliable streams, latency stable. 60 s here; 600 s with 88 peers on demand
# (docs/reliability.md, "Soak").
add_test(NAME system_soak_60s
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/system/check_soak.py
         $<TARGET_FILE:cooperrisk> ${PROJECT_SOURCE_DIR}/deploy 178 60 8)
set_tests_properties(system_soak_60s PROPERTIES LABELS system RUN_SERIAL ON)
cooperrisk_wall_time_test(system_soak_60s 400)

# The multi-host rig: the default experiment across network namespaces (skipped, exit 77,
# where namespaces cannot be created).
add_test(NAME deploy_netns_rig
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/deploy/check_netns_rig.py
         $<TARGET_FILE:cooperrisk> ${PROJECT_SOURCE_DIR}/deploy 174)
set_tests_properties(deploy_netns_rig PROPERTIES LABELS system TIMEOUT 900 SKIP_RETURN_CODE 77
                     RUN_SERIAL ON)
# Network fault on the rig: one agent's link cut mid-run and restored (wall time).
add_test(NAME deploy_netns_link_fault
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/deploy/check_netns_link_fault.py
         $<TARGET_FILE:cooperrisk> ${PROJECT_SOURCE_DIR}/deploy 175)
set_tests_properties(deploy_netns_link_fault PROPERTIES LABELS system SKIP_RETURN_CODE 77
                     RUN_SERIAL ON)
cooperrisk_wall_time_test(deploy_netns_link_fault 600)

# cooperrisk launch: the deployment file model (unit), and the launcher with the shipped
# deployments: a 10 s run, a roadside agent killed (never / on-failure), the risk service
# killed and restarted (planners fall back, then resume), a process never ready, a bad file.
cooperrisk_add_gtest(tools_deployment_test PREFIXED SOURCES tools/deployment_test.cpp
                     LIBRARIES cooperrisk_deployment LABELS unit)
foreach(mode default kill_rsu kill_risk not_ready)
  add_test(NAME system_launch_${mode}
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/system/check_launch.py
           $<TARGET_FILE:cooperrisk> $<TARGET_FILE:cooperrisk-planner> ${PROJECT_SOURCE_DIR}/deploy ${mode})
  set_tests_properties(system_launch_${mode} PROPERTIES LABELS system RUN_SERIAL ON)
  cooperrisk_wall_time_test(system_launch_${mode} 240)
endforeach()

if(COOPERRISK_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(cooperrisk_msg_bench bench/msg_bench.cpp)
  target_link_libraries(cooperrisk_msg_bench PRIVATE cooperrisk_msg benchmark::benchmark cooperrisk_warnings)
  # Smoke run in the suite (the numbers come from running it by hand; docs/performance.md).
  add_test(NAME bench_msg_smoke COMMAND cooperrisk_msg_bench --benchmark_min_time=0.01)
  set_tests_properties(bench_msg_smoke PROPERTIES LABELS unit)
endif()
