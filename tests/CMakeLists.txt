# One Catch2 executable per module (tests/<module>/*_test.cc), every TEST_CASE registered with CTest.
include(Catch)
add_library(declutter_test_main OBJECT main.cc)
target_link_libraries(declutter_test_main PUBLIC Catch2::Catch2)

function(declutter_tests module)
  cmake_parse_arguments(T "" "LABEL" "" ${ARGN})
  file(GLOB _srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cc")
  if(NOT _srcs)
    return()
  endif()
  add_executable(test_${module} ${_srcs} $<TARGET_OBJECTS:declutter_test_main>)
  target_link_libraries(test_${module} PRIVATE Catch2::Catch2 ${T_UNPARSED_ARGUMENTS})
  target_compile_definitions(test_${module} PRIVATE DECLUTTER_BINARY_DIR="${CMAKE_BINARY_DIR}")
  set(_props TIMEOUT 900 SKIP_RETURN_CODE 77)
  if(T_LABEL)
    list(APPEND _props LABELS ${T_LABEL})
  endif()
  catch_discover_tests(test_${module} TEST_PREFIX "${module}: " PROPERTIES ${_props})
endfunction()

# The general planner's tests link it and common alone: it builds and tests without the table code.
declutter_tests(pddl declutter_pddl declutter_common)
# Every other test executable links every module: end-to-end checks (a rendered frame through perception,
# ground truth from the simulator into the predicates) cross module lines.
foreach(module common perception planning control sim tools)
  declutter_tests(${module} declutter_control declutter_sim declutter_planning declutter_perception declutter_common urdfdom::urdfdom_model)
endforeach()
# The regression suite runs the built CLI on scenes/regression (CTest label "regression").
declutter_tests(regression declutter_common LABEL regression)
foreach(t test_tools test_regression)
  if(TARGET ${t})
    add_dependencies(${t} declutter)
  endif()
endforeach()

# Batches as Slurm job arrays on a one-node cluster the test brings up itself (CTest label "slurm";
# exit 77 = skipped where the Slurm packages are missing).
declutter_tests(slurm declutter_common LABEL slurm)
if(TARGET test_slurm)
  add_dependencies(test_slurm declutter)
endif()

# RosBackend tests (tests/ros/): only when declutter_ros is built and a rosmaster exists (each test case
# starts its own master on a free loopback port).
if(DECLUTTER_WITH_ROS AND DECLUTTER_ROSMASTER)
  declutter_tests(ros declutter_ros declutter_control declutter_sim declutter_planning declutter_perception declutter_common urdfdom::urdfdom_model)
  target_compile_definitions(test_ros PRIVATE DECLUTTER_ROSMASTER="${DECLUTTER_ROSMASTER}")
  add_dependencies(test_ros declutter)
endif()

# The repository stands on its own: no reference outside it, every docs/ file named exists, pddl/
# includes only common/, no function of the product is longer than 100 lines (pytest; python3-pytest
# is installed by tools/setup.sh).
find_package(Python3 COMPONENTS Interpreter)
if(POLICY CMP0110)
  cmake_policy(SET CMP0110 NEW)  # test names with spaces, as Catch2's
endif()
# Prefer an interpreter that has pytest (a pyenv or venv python first on PATH may lack Debian's).
set(DECLUTTER_PYTHON "${Python3_EXECUTABLE}")
foreach(_py "${Python3_EXECUTABLE}" /usr/bin/python3)
  if(EXISTS "${_py}")
    execute_process(COMMAND "${_py}" -c "import pytest" RESULT_VARIABLE _rc OUTPUT_QUIET ERROR_QUIET)
    if(_rc EQUAL 0)
      set(DECLUTTER_PYTHON "${_py}")
      break()
    endif()
  endif()
endforeach()
if(DECLUTTER_PYTHON)
  add_test(NAME "repository: references, docs, the planner's includes and function lengths"
           COMMAND ${CMAKE_COMMAND} -E env PYTHONDONTWRITEBYTECODE=1 DECLUTTER_SOURCE_DIR=${CMAKE_SOURCE_DIR}
                   ${DECLUTTER_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/repository/test_repository.py)
  set_tests_properties("repository: references, docs, the planner's includes and function lengths" PROPERTIES TIMEOUT 120)
endif()

# The Python module (python/, issue 18): pytest with the module from the build tree, the CLI beside it,
# and the examples (tiny scenes). Only where the module is built.
if(TARGET declutter_python AND DECLUTTER_PYTHON_MODULE_PYTHON)
  execute_process(COMMAND "${DECLUTTER_PYTHON_MODULE_PYTHON}" -c "import pytest" RESULT_VARIABLE _rc OUTPUT_QUIET ERROR_QUIET)
  if(_rc EQUAL 0)
    add_test(NAME "python: the declutter module, the same episode as the CLI, the examples"
             COMMAND ${CMAKE_COMMAND} -E env PYTHONDONTWRITEBYTECODE=1 PYTHONPATH=${CMAKE_BINARY_DIR}/python
                     DECLUTTER_SOURCE_DIR=${CMAKE_SOURCE_DIR} DECLUTTER_BINARY_DIR=${CMAKE_BINARY_DIR}
                     ${DECLUTTER_PYTHON_MODULE_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties("python: the declutter module, the same episode as the CLI, the examples" PROPERTIES TIMEOUT 900)
  else()
    message(STATUS "declutter: ${DECLUTTER_PYTHON_MODULE_PYTHON} has no pytest: the Python module's tests are not registered")
  endif()
endif()

# The installed package works for another project: install into a temporary prefix, build and run
# tests/install/consumer against it (find_package(declutter), declutter::perception, declutter::pddl).
# In the sanitizer build the consumer uses the same compiler and links the sanitizers' runtime.
set(_declutter_consumer_sanitize OFF)
if(DECLUTTER_SANITIZE)
  set(_declutter_consumer_sanitize ON)
endif()
add_test(NAME "install: a consumer project builds against the installed tree"
         COMMAND ${CMAKE_COMMAND} -DBINARY_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
                 -DCONSUMER_SANITIZE=${_declutter_consumer_sanitize} -DCONSUMER_CXX=${CMAKE_CXX_COMPILER}
                 -DCONSUMER_C=${CMAKE_C_COMPILER}
                 -DWORK_DIR=${CMAKE_BINARY_DIR}/test_tmp_install -P ${CMAKE_CURRENT_SOURCE_DIR}/install/install_consumer.cmake)
set_tests_properties("install: a consumer project builds against the installed tree" PROPERTIES TIMEOUT 600)

# The sanitizer stage runs last in the Release suite (cmake/sanitizers_test.cmake.in, tools/sanitize.sh).
# There (build-asan/) every test runs except repeats of long end-to-end runs, left to this suite (README
# "What the sanitizer suite leaves to the Release suite"): the labels "regression" and "slurm" and the
# tests named "tools:batch: " and "ros:An episode" (tools/sanitize.sh, DECLUTTER_SANITIZE_EXCLUDE).
if(NOT DECLUTTER_SANITIZE AND NOT DECLUTTER_FUZZ)
  configure_file("${CMAKE_SOURCE_DIR}/cmake/sanitizers_test.cmake.in" "${CMAKE_CURRENT_BINARY_DIR}/sanitizers_test.cmake" @ONLY)
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${CMAKE_CURRENT_BINARY_DIR}/sanitizers_test.cmake")
endif()
