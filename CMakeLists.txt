cmake_minimum_required(VERSION 3.25)
project(sphereguard VERSION 0.1.0 LANGUAGES CXX)

option(SPHEREGUARD_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(SPHEREGUARD_BUILD_BENCH "Build the Google Benchmark benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(SPHEREGUARD_BUILD_APP "Build the sphereguard command-line tool" ${PROJECT_IS_TOP_LEVEL})
option(SPHEREGUARD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SPHEREGUARD_FUZZ "Build the libFuzzer targets in fuzz/ (clang only)" OFF)
option(SPHEREGUARD_PYTHON "Build the Python module (pybind11, NumPy; not with the sanitizers)"
       ${PROJECT_IS_TOP_LEVEL})
option(SPHEREGUARD_BUILD_REPORT
       "Build sphereguard::report (the HTML report; needs node and npm at build time). The tool, the
       tests and the Python module need it; without it the core, io, job and abi libraries build"
       ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

include(GNUInstallDirs)
include(cmake/sphereguard_options.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(TBB REQUIRED)
find_package(urdfdom REQUIRED)  # URDF robots (Debian liburdfdom-dev: urdfdom::urdfdom_model)
find_package(assimp REQUIRED)  # STL/OBJ/PLY structure meshes (src/io/mesh_file.cpp)

if(NOT SPHEREGUARD_BUILD_REPORT)
  # The tool, tests, benchmarks, fuzzers and Python module use the report layer.
  foreach(option SPHEREGUARD_BUILD_APP SPHEREGUARD_BUILD_TESTS SPHEREGUARD_BUILD_BENCH
                 SPHEREGUARD_PYTHON SPHEREGUARD_FUZZ)
    set(${option} OFF)
  endforeach()
endif()

add_subdirectory(src)
if(SPHEREGUARD_BUILD_APP)
  find_package(CLI11 REQUIRED)
  add_subdirectory(apps/sphereguard)
  add_subdirectory(apps/sphereguard_bench)
endif()
if(SPHEREGUARD_PYTHON AND NOT SPHEREGUARD_SANITIZE AND NOT SPHEREGUARD_FUZZ)
  add_subdirectory(python)
endif()
if(SPHEREGUARD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SPHEREGUARD_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(SPHEREGUARD_FUZZ)
  add_subdirectory(fuzz)
endif()

include(cmake/sphereguard_install.cmake)
