# libFuzzer harnesses (README "Sanitizers and fuzzing"), built with -DDECLUTTER_FUZZ=ON (clang), usually
# together with -DDECLUTTER_SANITIZE=ON in build-asan/ (tools/sanitize.sh). tools/fuzz.sh runs them;
# each is also a CTest test (label "fuzz") that replays its seeds and kept regression inputs
# (fuzz/regressions/<harness>/) and then fuzzes for a few seconds (5, the scene harness 20).
# DECLUTTER_FUZZ_CI_SECONDS_<name>: the CTest run's seconds where 5 are not enough to get past the
# seeds (the scene harness builds a MuJoCo world per valid scene: its 24 seeds alone take about 9 s).
set(DECLUTTER_FUZZ_CI_SECONDS_scene 20)
function(declutter_fuzzer name)
  add_executable(fuzz_${name} ${name}_fuzz.cc)
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN})
  set(seconds 5)
  if(DEFINED DECLUTTER_FUZZ_CI_SECONDS_${name})
    set(seconds ${DECLUTTER_FUZZ_CI_SECONDS_${name}})
  endif()
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/fuzz")
  add_test(NAME fuzz_${name}
           COMMAND bash "${CMAKE_SOURCE_DIR}/tools/fuzz.sh" ${name} ${seconds}
           WORKING_DIRECTORY "${CMAKE_SOURCE_DIR}")
  set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT 300
                       ENVIRONMENT "DECLUTTER_FUZZ_BUILD=${CMAKE_BINARY_DIR}")
endfunction()

declutter_fuzzer(scene declutter_sim declutter_common)
declutter_fuzzer(configs declutter_control declutter_sim declutter_planning declutter_pddl declutter_perception declutter_common)
declutter_fuzzer(pddl declutter_planning declutter_pddl declutter_common)
declutter_fuzzer(plan declutter_planning declutter_pddl declutter_common)
declutter_fuzzer(frame declutter_perception declutter_common)
if(DECLUTTER_WITH_ROS)
  target_link_libraries(fuzz_configs PRIVATE declutter_ros)
  declutter_fuzzer(ros_messages declutter_ros declutter_control declutter_perception declutter_common)
endif()
