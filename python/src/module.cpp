// The compiled part of the `sphereguard` package (python/sphereguard/__init__.py re-exports it):
// spacing rule, spherize, index queries, robot spheres, pose solves, the job.
#include <string>

#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/simd/kernel_isa.hpp"

#ifndef SPHEREGUARD_VERSION
#define SPHEREGUARD_VERSION "unknown"
#endif

PYBIND11_MODULE(_sphereguard, m) {
  namespace sgp = sphereguard::python;
  m.doc() =
      "Sphere-based collision detection and clearance queries with a proven safety buffer "
      "(docs/python.md). Lengths in metres, angles in radians, points in the world frame.";
  m.attr("__version__") = SPHEREGUARD_VERSION;
  // Classes, functions and exceptions take their __module__ (and the signatures in docstrings their
  // type names) from the module's __name__ while they are bound: name them for the package users
  // import, sphereguard.X, then restore the extension's own name.
  const pybind11::object own_name = m.attr("__name__");
  m.attr("__name__") = "sphereguard";
  auto input_error =
      pybind11::register_exception<sphereguard::InputError>(m, "InputError", PyExc_ValueError);
  input_error.attr("__doc__") =
      "Bad input (a value, shape or file) found by the library's checks; a ValueError. The "
      "message names the field or file and line and what was expected.";
  auto io_error = pybind11::register_exception<sphereguard::IoError>(m, "IoError", PyExc_OSError);
  io_error.attr("__doc__") = "A file or directory could not be read or written; an OSError.";
  m.def(
      "kernel_isa", [] { return std::string(sphereguard::kernel_isa()); },
      "The instruction set of the query and kinematics kernels in this process: 'avx512', "
      "'avx2' or 'scalar' (the fastest the CPU runs, unless the environment variable "
      "SPHEREGUARD_ISA forces one; an unknown or unavailable value is an InputError).");
  sgp::bind_records(m);  // first: the other bindings' signatures name these classes
  sgp::bind_spherize(m);
  sgp::bind_index(m);
  sgp::bind_robot(m);
  sgp::bind_job(m);
  sgp::bind_pose(m);
  m.attr("__name__") = own_name;
}
