# The declutter CLI: every tools/cmd_*.cc and tools/bench_*.cc registers itself (see tools/cli.h).
file(GLOB _cli_srcs CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/tools/*.cc")
add_executable(declutter ${_cli_srcs})
target_link_libraries(declutter PRIVATE declutter_sim declutter_control declutter_planning declutter_perception declutter_common)
# The binary lives at build/declutter so that the README's commands stay short.
set_target_properties(declutter PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}")
