cmake_minimum_required(VERSION 3.16)
project(declutter VERSION 0.1.0 LANGUAGES C CXX)

# declutter: a C++17 testbed for table clearing by push and grasp (see README.md).
# Every module is one library; the rooms and their dependencies are those of docs/architecture.md:
#   common <- pddl <- planning;  common <- perception <- planning <- control;  common <- perception <- sim;
#   tools <- all
# sim implements the header-only control/backend.h interface without linking the control library.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  # Paths under the source tree are hashed relative to it, so clones and worktrees share the cache.
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CMAKE_COMMAND};-E;env;CCACHE_BASEDIR=${CMAKE_SOURCE_DIR};${CCACHE_PROGRAM}")
endif()

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# Executables record only the shared libraries they call (issue 16: a command loads what it uses).
add_link_options(-Wl,--as-needed)

# Sanitizers (README "Sanitizers and fuzzing"): AddressSanitizer + UndefinedBehaviorSanitizer over
# everything built here; undefined behaviour stops the program (no recovery). The CI builds the suite
# this way in build-asan/ (tools/sanitize.sh) after the Release suite.
option(DECLUTTER_SANITIZE "Build with -fsanitize=address,undefined (halt on the first finding)" OFF)
if(DECLUTTER_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # Debug information names paths relative to the source tree, so that ccache (CCACHE_BASEDIR above)
  # shares the objects of this -g build between clones and worktrees: without a prefix map it hashes
  # the working directory of every compilation that emits debug information.
  add_compile_options("-fdebug-prefix-map=${CMAKE_SOURCE_DIR}=.")
endif()
# libFuzzer harnesses (fuzz/): needs clang; every library gets libFuzzer's coverage instrumentation.
option(DECLUTTER_FUZZ "Build the libFuzzer harnesses in fuzz/ (clang only)" OFF)
if(DECLUTTER_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "DECLUTTER_FUZZ needs clang (configure with -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(PNG REQUIRED)
find_package(mujoco REQUIRED)
set(DECLUTTER_PCL_COMPONENTS common io kdtree search sample_consensus segmentation surface filters features octree)
find_package(PCL 1.10 REQUIRED COMPONENTS ${DECLUTTER_PCL_COMPONENTS})
find_package(fcl REQUIRED)
find_package(urdfdom REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
# Episode images: cairo (raster and SVG surfaces; text in DejaVu Sans through fontconfig).
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(Catch2 2 REQUIRED)

include(GNUInstallDirs)
# Installed headers keep their room folder under include/declutter (#include "perception/tabletop.h").
set(DECLUTTER_INSTALL_INCLUDEDIR "${CMAKE_INSTALL_INCLUDEDIR}/declutter")

# declutter_module(NAME DIR DEPS...): one static library from every .cc file in DIR, exported and
# installed as declutter::<DIR> (declutter_perception -> declutter::perception) with DIR's headers.
function(declutter_module name dir)
  file(GLOB _srcs CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/${dir}/*.cc")
  add_library(${name} STATIC ${_srcs})
  target_include_directories(${name} PUBLIC "$<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}>"
                                            "$<INSTALL_INTERFACE:${DECLUTTER_INSTALL_INCLUDEDIR}>")
  target_link_libraries(${name} PUBLIC ${ARGN})
  # Position-independent (-fPIC), so that the Python module (python/) can link the libraries into a
  # shared object.
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  declutter_install_library(${name} ${dir})
endfunction()

# declutter_install_library(NAME DIR): installs library NAME and DIR's headers, exported as
# declutter::<last part of DIR>.
function(declutter_install_library name dir)
  get_filename_component(_short "${dir}" NAME)
  set_target_properties(${name} PROPERTIES EXPORT_NAME ${_short})
  add_library(declutter::${_short} ALIAS ${name})
  install(TARGETS ${name} EXPORT declutterTargets
          ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}" LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}")
  file(GLOB _headers "${CMAKE_SOURCE_DIR}/${dir}/*.h")
  install(FILES ${_headers} DESTINATION "${DECLUTTER_INSTALL_INCLUDEDIR}/${dir}")
endfunction()

add_subdirectory(common)
add_subdirectory(pddl)
add_subdirectory(perception)
add_subdirectory(planning)
add_subdirectory(control)
# RosBackend over ROS 1 (optional): control/ros/CMakeLists.txt defines the option DECLUTTER_WITH_ROS
# (ON by default when roscpp and the message packages are found) and, when ON, the library declutter_ros.
add_subdirectory(control/ros)
add_subdirectory(sim)
add_subdirectory(tools)
# The Python module (python/CMakeLists.txt: built when pybind11 and a Python with numpy are found).
add_subdirectory(python)
if(DECLUTTER_WITH_ROS)
  target_link_libraries(declutter-ros PRIVATE declutter_ros)
endif()

# Install: the libraries and headers (above), the CLI, the data it reads, and the CMake package
# (find_package(declutter) -> declutter::common, ::pddl, ::perception, ::planning, ::control, ::sim
# and, where built, ::ros), whose config finds the dependencies again.
install(TARGETS declutter RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
install(DIRECTORY models scenes DESTINATION "${CMAKE_INSTALL_DATADIR}/declutter")
install(DIRECTORY planning/domains DESTINATION "${CMAKE_INSTALL_DATADIR}/declutter/planning")
install(FILES LICENSE DESTINATION "${CMAKE_INSTALL_DATADIR}/doc/declutter")
include(CMakePackageConfigHelpers)
set(_cmake_dir "${CMAKE_INSTALL_LIBDIR}/cmake/declutter")
install(EXPORT declutterTargets NAMESPACE declutter:: DESTINATION "${_cmake_dir}")
configure_package_config_file(cmake/declutterConfig.cmake.in "${CMAKE_BINARY_DIR}/declutterConfig.cmake"
                              INSTALL_DESTINATION "${_cmake_dir}" PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file("${CMAKE_BINARY_DIR}/declutterConfigVersion.cmake"
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_BINARY_DIR}/declutterConfig.cmake" "${CMAKE_BINARY_DIR}/declutterConfigVersion.cmake"
        DESTINATION "${_cmake_dir}")

enable_testing()
add_subdirectory(tests)
if(DECLUTTER_FUZZ)
  add_subdirectory(fuzz)
endif()
