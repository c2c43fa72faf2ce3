cmake_minimum_required(VERSION 3.16)
project(declutter VERSION 0.1.0 LANGUAGES C CXX)

# declutter: a C++17 testbed for table clearing by push and grasp (see README.md).
# Every module is one library; the rooms and their dependencies are those of DESIGN.md:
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

# Sanitizers (README "Sanitizers and fuzzing"): AddressSanitizer + UndefinedBehaviorSanitizer over
# everything built here; undefined behaviour stops the program (no recovery). The CI builds the suite
# this way in build-asan/ (tools/sanitize.sh) after the Release suite.
option(DECLUTTER_SANITIZE "Build with -fsanitize=address,undefined (halt on the first finding)" OFF)
if(DECLUTTER_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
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
find_package(PCL 1.10 REQUIRED COMPONENTS common io kdtree search sample_consensus segmentation surface filters features octree)
find_package(fcl REQUIRED)
find_package(urdfdom REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(Catch2 2 REQUIRED)

# declutter_module(NAME DIR DEPS...): one static library from every .cc file in DIR.
function(declutter_module name dir)
  file(GLOB _srcs CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/${dir}/*.cc")
  add_library(${name} STATIC ${_srcs})
  target_include_directories(${name} PUBLIC "${CMAKE_SOURCE_DIR}")
  target_link_libraries(${name} PUBLIC ${ARGN})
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
if(DECLUTTER_WITH_ROS)
  target_link_libraries(declutter PRIVATE declutter_ros)
endif()

enable_testing()
add_subdirectory(tests)
if(DECLUTTER_FUZZ)
  add_subdirectory(fuzz)
endif()
