# The `sphereguard` Python module (pybind11, NumPy arrays in and out): docs/python.md.
# Debian's interpreter (/usr/bin/python3) sees Debian's python3-numpy; a pyenv python3 on PATH
# does not, so it is preferred unless Python_EXECUTABLE is given.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter for the module")
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python COMPONENTS Interpreter Development.Module REQUIRED)
find_package(pybind11 CONFIG REQUIRED)

pybind11_add_module(sphereguard_python MODULE
  src/module.cpp
  src/arrays.cpp
  src/bind_spherize.cpp
  src/bind_index.cpp
  src/bind_robot.cpp
  src/bind_job.cpp
  src/bind_pose.cpp)
target_link_libraries(sphereguard_python PRIVATE sphereguard sphereguard_flags)
target_compile_definitions(sphereguard_python PRIVATE SPHEREGUARD_VERSION="${PROJECT_VERSION}")
# The importable name is `sphereguard`; the file lands in <build>/python/.
set_target_properties(sphereguard_python PROPERTIES OUTPUT_NAME sphereguard
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)

set(SPHEREGUARD_PYTHON_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages"
    CACHE STRING "Where `make install` puts the Python module (relative to the prefix)")
install(TARGETS sphereguard_python LIBRARY DESTINATION ${SPHEREGUARD_PYTHON_INSTALL_DIR})
