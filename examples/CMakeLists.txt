# The C++ examples (README "Library"): small programs that use sphereguard as a downstream project
# does. Build them against an installed sphereguard:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<install prefix> && cmake --build build-examples
# tests/consumer builds and runs them (with plain flags) against the package `make install` stages.
cmake_minimum_required(VERSION 3.25)
project(sphereguard_examples LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
if(NOT TARGET sphereguard::sphereguard)
  find_package(sphereguard REQUIRED)
endif()
# distance and collide for a configuration, forward kinematics included: the core layer alone
add_executable(distance_collide distance_collide.cpp)
target_link_libraries(distance_collide PRIVATE sphereguard::core)
# one pose solve, and a trajectory check: the scene (io) and the certified environment (job)
foreach(example solve_pose check_trajectory)
  add_executable(${example} ${example}.cpp)
  target_link_libraries(${example} PRIVATE sphereguard::sphereguard)
endforeach()
