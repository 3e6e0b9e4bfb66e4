# libFuzzer targets (clang; the `fuzz` preset): one per parser and decoder of hostile
# input. Build: cmake --preset fuzz && cmake --build --preset fuzz (target fuzz_all);
# run: build/fuzz/tests/fuzz/fuzz_<name> -runs=1000000 tests/fuzz/corpus/<name>;
# docs/reliability.md ("Fuzzing") has the runs; an input a fuzzer found becomes a case of
# the reader's own unit test.
add_custom_target(fuzz_all)
function(cooperrisk_add_fuzzer name)
  cmake_parse_arguments(F "" "" "LIBRARIES;INCLUDES" ${ARGN})
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${F_LIBRARIES})
  foreach(lib ${F_INCLUDES})
    target_include_directories(fuzz_${name} PRIVATE $<TARGET_PROPERTY:${lib},INTERFACE_INCLUDE_DIRECTORIES>)
  endforeach()
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzz_all fuzz_${name})
endfunction()

cooperrisk_add_fuzzer(commonroad LIBRARIES cooperrisk_io)
cooperrisk_add_fuzzer(tracks_csv LIBRARIES cooperrisk_io)
cooperrisk_add_fuzzer(opv2v LIBRARIES cooperrisk_io_opv2v)
cooperrisk_add_fuzzer(safetensors LIBRARIES cooperrisk_prediction_learned)
cooperrisk_add_fuzzer(wire_messages LIBRARIES cooperrisk_msg)
# The role configs are header-only templates over the strict loader: their headers, the
# loader's library.
cooperrisk_add_fuzzer(config_yaml LIBRARIES cooperrisk_core
  INCLUDES cooperrisk_agent_node cooperrisk_fusion_node cooperrisk_risk_node cooperrisk_planner_node
           cooperrisk_world cooperrisk_recorder cooperrisk_experiment cooperrisk_bus)
