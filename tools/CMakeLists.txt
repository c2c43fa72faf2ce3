# The declutter CLI: build/declutter is a thin dispatcher (tools/main.cc, no library but common's
# paths) that runs the per-domain program holding a command, under build/libexec/. Each program is
# tools/program_main.cc + the tools/cmd_*.cc / bench_*.cc of its domain (they register themselves,
# tools/cli.h), linked with --as-needed (top-level CMakeLists.txt) so that it loads only the shared
# libraries its commands call: `declutter plan` never loads PCL, MuJoCo, OSMesa, VTK or ROS.
set(_t "${CMAKE_SOURCE_DIR}/tools")
set(_libexec "${CMAKE_BINARY_DIR}/libexec")

# declutter_program(NAME SOURCES... LIBS ...): build/libexec/declutter-NAME.
function(declutter_program name)
  cmake_parse_arguments(P "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(declutter-${name} "${_t}/program_main.cc" "${_t}/cli.cc" ${P_SOURCES})
  target_link_libraries(declutter-${name} PRIVATE ${P_LIBS})
  set_target_properties(declutter-${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${_libexec}")
endfunction()

set(_episode_support "${_t}/episode_output.cc" "${_t}/perception_run.cc" "${_t}/batch_summary.cc" "${_t}/batch_dir.cc"
                     "${_t}/planner_check.cc" "${_t}/sim_episode.cc" "${_t}/episode_faults.cc")

declutter_program(plan
  SOURCES "${_t}/cmd_plan.cc" "${_t}/bench_planner.cc" "${_t}/bench_startup.cc"
  LIBS declutter_planning declutter_pddl declutter_common)
declutter_program(scene
  SOURCES "${_t}/cmd_scene.cc" "${_t}/cmd_info.cc"
  LIBS declutter_sim declutter_common)
declutter_program(core
  SOURCES "${_t}/cmd_run.cc" "${_t}/cmd_batch.cc" "${_t}/cmd_config.cc" "${_t}/cmd_perceive.cc" "${_t}/cmd_predicates.cc" "${_t}/cmd_render.cc"
          "${_t}/cmd_report.cc" "${_t}/report.cc"
          "${_t}/bench_episodes.cc" "${_t}/bench_grasp_width.cc" "${_t}/bench_ik.cc" "${_t}/bench_motion.cc"
          "${_t}/bench_perception.cc" "${_t}/bench_predicates.cc" "${_t}/bench_render.cc" "${_t}/bench_sim.cc"
          "${_t}/bench_memory.cc" ${_episode_support}
  LIBS declutter_sim declutter_control declutter_planning declutter_pddl declutter_perception declutter_common)
# ROS 1 only here: `declutter sim-bridge`, `bench ros`, `run --backend ros` and `perceive` / `predicates --bag`
# (without ROS they exit 6).
declutter_program(ros
  SOURCES "${_t}/cmd_run.cc" "${_t}/cmd_sim_bridge.cc" "${_t}/bench_ros.cc" "${_t}/cmd_perceive.cc"
          "${_t}/cmd_predicates.cc" "${_t}/cmd_robot_description.cc" ${_episode_support}
  LIBS declutter_sim declutter_control declutter_planning declutter_pddl declutter_perception declutter_common)

add_executable(declutter "${_t}/main.cc")
target_link_libraries(declutter PRIVATE declutter_common)
# The binary lives at build/declutter so that the README's commands stay short; building it builds
# every program it dispatches to.
set_target_properties(declutter PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}")
add_dependencies(declutter declutter-plan declutter-scene declutter-core declutter-ros)
