# The Python module `declutter` (pybind11; Debian's pybind11-dev and python3-numpy, installed by
# tools/setup.sh), built into build/python: `PYTHONPATH=build/python python3 examples/declutter_policy.py`.
# It is built for the first interpreter that has numpy: Debian's /usr/bin/python3 (where apt installs
# numpy and pytest), else the python3 on PATH.
set(DECLUTTER_PYTHON_MODULE_PYTHON "")
# The sanitizer build (tools/sanitize.sh) leaves the module out: Debian's uninstrumented interpreter
# cannot load an extension built with -fsanitize=address (the runtime must come first), and the
# declutter binaries the Python tests start carry their own. The module's C++ (the libraries,
# tools/sim_episode.cc, tools/episode_output.cc) runs under the sanitizers in the C++ suite.
if(DECLUTTER_SANITIZE)
  message(STATUS "declutter: DECLUTTER_SANITIZE: the Python module is not built")
  return()
endif()
find_program(_declutter_path_python3 python3)
foreach(_py /usr/bin/python3 "${_declutter_path_python3}")
  if(_py AND EXISTS "${_py}")
    execute_process(COMMAND "${_py}" -c "import numpy" RESULT_VARIABLE _rc OUTPUT_QUIET ERROR_QUIET)
    if(_rc EQUAL 0)
      set(DECLUTTER_PYTHON_MODULE_PYTHON "${_py}")
      break()
    endif()
  endif()
endforeach()
if(NOT DECLUTTER_PYTHON_MODULE_PYTHON)
  message(STATUS "declutter: no Python with numpy: the Python module is not built (tools/setup.sh installs python3-numpy)")
  return()
endif()
set(PYBIND11_FINDPYTHON ON)
set(Python_EXECUTABLE "${DECLUTTER_PYTHON_MODULE_PYTHON}")
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "declutter: pybind11 not found: the Python module is not built (tools/setup.sh installs pybind11-dev)")
  return()
endif()
message(STATUS "declutter: Python module for ${DECLUTTER_PYTHON_MODULE_PYTHON} (pybind11 ${pybind11_VERSION})")
# The module runs the CLI's episode set-up (tools/sim_episode.cc) and writes its files (tools/episode_output.cc).
# NO_EXTRAS: no link-time optimisation (serial LTO of the whole project took minutes per link).
pybind11_add_module(declutter_python MODULE NO_EXTRAS declutter_module.cc
                    ${CMAKE_SOURCE_DIR}/tools/sim_episode.cc ${CMAKE_SOURCE_DIR}/tools/episode_output.cc)
target_link_libraries(declutter_python PRIVATE declutter_sim declutter_control declutter_planning declutter_perception
                      declutter_pddl declutter_common)
# The project's static libraries are compiled position-independent (declutter_module in the top
# CMakeLists.txt), so they link into this shared object.
set_target_properties(declutter_python PROPERTIES OUTPUT_NAME declutter LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/python")
set(DECLUTTER_PYTHON_MODULE_PYTHON "${DECLUTTER_PYTHON_MODULE_PYTHON}" PARENT_SCOPE)
