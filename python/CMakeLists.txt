# The `sphereguard` Python package (pybind11, NumPy arrays in and out): docs/python.md. The compiled
# extension sphereguard._sphereguard lands in <build>/python/sphereguard/ next to the package's
# __init__.py, its type stubs (__init__.pyi) and the PEP 561 marker py.typed, so that
# PYTHONPATH=<build>/python imports the same package that `make install` and `pip install .` install.
# Debian's interpreter (/usr/bin/python3) sees Debian's python3-numpy; a pyenv python3 on PATH
# does not, so it is preferred unless Python_EXECUTABLE is given.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter for the module")
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python COMPONENTS Interpreter Development.Module REQUIRED)
find_package(pybind11 CONFIG REQUIRED)

# NO_EXTRAS: no link-time optimisation (its serial link took longer than the rest of the module;
# the hot code is in the libraries, compiled with -O3 already) and no strip.
pybind11_add_module(sphereguard_python MODULE NO_EXTRAS
  src/module.cpp
  src/arrays.cpp
  src/bind_records.cpp
  src/bind_spherize.cpp
  src/bind_index.cpp
  src/bind_robot.cpp
  src/bind_job.cpp
  src/bind_pose.cpp)
target_link_libraries(sphereguard_python PRIVATE sphereguard sphereguard_flags)
# pybind11's headers are large and inline: parsed once (the header) and compiled twice (two unity
# sources of four files, on two cores), not eight times.
target_precompile_headers(sphereguard_python PRIVATE <pybind11/pybind11.h> <pybind11/numpy.h>
                          <pybind11/stl.h> <Eigen/Core> <nlohmann/json.hpp>)
set_target_properties(sphereguard_python PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 4
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_compile_definitions(sphereguard_python PRIVATE SPHEREGUARD_VERSION="${PROJECT_VERSION}")
set(SPHEREGUARD_PYTHON_PACKAGE ${PROJECT_BINARY_DIR}/python/sphereguard)
set_target_properties(sphereguard_python PROPERTIES OUTPUT_NAME _sphereguard
                      LIBRARY_OUTPUT_DIRECTORY ${SPHEREGUARD_PYTHON_PACKAGE})
set(SPHEREGUARD_PYTHON_FILES sphereguard/__init__.py sphereguard/__init__.pyi sphereguard/py.typed)
foreach(file IN LISTS SPHEREGUARD_PYTHON_FILES)
  configure_file(${file} ${PROJECT_BINARY_DIR}/python/${file} COPYONLY)
endforeach()

# `make install` target: lib/python<major>.<minor>/<dist-packages|site-packages> under the prefix,
# as the interpreter's own purelib path names it. With Debian's python3 that is
# lib/python3.11/dist-packages, on sys.path for prefix /usr/local and for /usr (docs/python.md).
execute_process(
  COMMAND ${Python_EXECUTABLE} -c
          "import sysconfig; print('dist-packages' if 'dist-packages' in sysconfig.get_path('purelib') else 'site-packages')"
  OUTPUT_VARIABLE sphereguard_site_dir OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
# An old cache's default, lib/python3/dist-packages, is searched only for prefix /usr: replace it.
if(SPHEREGUARD_PYTHON_INSTALL_DIR STREQUAL "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages")
  unset(SPHEREGUARD_PYTHON_INSTALL_DIR CACHE)
endif()
set(SPHEREGUARD_PYTHON_INSTALL_DIR
    "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/${sphereguard_site_dir}"
    CACHE STRING "Where `make install` puts the sphereguard package (relative to the prefix)")
install(TARGETS sphereguard_python LIBRARY DESTINATION ${SPHEREGUARD_PYTHON_INSTALL_DIR}/sphereguard)
install(FILES ${SPHEREGUARD_PYTHON_FILES}
        DESTINATION ${SPHEREGUARD_PYTHON_INSTALL_DIR}/sphereguard)
