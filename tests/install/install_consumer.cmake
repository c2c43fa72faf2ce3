# CTest "install: ...": installs the built tree into a fresh temporary prefix, then configures, builds
# and runs tests/install/consumer against it with find_package(declutter).
#   cmake -DBINARY_DIR=<build> -DSOURCE_DIR=<repository> -DWORK_DIR=<scratch> -P install_consumer.cmake
foreach(v BINARY_DIR SOURCE_DIR WORK_DIR)
  if(NOT ${v})
    message(FATAL_ERROR "install_consumer.cmake: pass -D${v}=...")
  endif()
endforeach()
file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")
function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "${what}: ok")
  set(last_output "${out}" PARENT_SCOPE)
endfunction()
run("install into ${prefix}" "${CMAKE_COMMAND}" --install "${BINARY_DIR}" --prefix "${prefix}")
foreach(f lib/cmake/declutter/declutterConfig.cmake lib/cmake/declutter/declutterTargets.cmake
          include/declutter/perception/tabletop.h include/declutter/pddl/planner.h
          share/declutter/planning/domains/table_clearing.pddl share/declutter/models/gripper.json
          share/doc/declutter/LICENSE bin/declutter)
  if(NOT EXISTS "${prefix}/${f}")
    message(FATAL_ERROR "the install has no ${f}")
  endif()
endforeach()
# A sanitizer build (tools/sanitize.sh, -DCONSUMER_SANITIZE=ON) installs instrumented libraries: the
# consumer is built with the same compiler and links the sanitizers' runtime.
set(CONSUMER_ARGS "")
if(CONSUMER_SANITIZE)
  set(CONSUMER_ARGS "-DCMAKE_CXX_COMPILER=${CONSUMER_CXX}" "-DCMAKE_C_COMPILER=${CONSUMER_C}"
                    "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined")
endif()
run("configure the consumer" "${CMAKE_COMMAND}" -S "${SOURCE_DIR}/tests/install/consumer" -B "${WORK_DIR}/consumer"
    -DCMAKE_BUILD_TYPE=Release "-DCMAKE_PREFIX_PATH=${prefix}" ${CONSUMER_ARGS})
run("build the consumer" "${CMAKE_COMMAND}" --build "${WORK_DIR}/consumer")
run("run the consumer" "${WORK_DIR}/consumer/consumer")
message(STATUS "${last_output}")
file(REMOVE_RECURSE "${WORK_DIR}")
