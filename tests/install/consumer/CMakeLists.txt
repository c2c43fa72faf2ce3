# A project outside declutter that uses its installed package (tests/install/install_consumer.cmake
# builds it against a temporary install prefix).
cmake_minimum_required(VERSION 3.16)
# C as well as C++: Debian's PCL brings VTK, whose MPI target needs the C language.
project(declutter_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(declutter 0.1 REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE declutter::perception declutter::pddl)
